#include "krajina/gl/pipeline.h"

namespace krajina::gl {

void applyPipeline(const PipelineState& s) {
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  if (s.depthTest)
    glEnable(GL_DEPTH_TEST);
  else
    glDisable(GL_DEPTH_TEST);
  glDepthFunc(s.depthFunc);
  glDepthMask(s.depthWrite ? GL_TRUE : GL_FALSE);
  if (s.cullBackFaces)
    glEnable(GL_CULL_FACE);
  else
    glDisable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  switch (s.blend) {
    case Blend::Off:
      glDisable(GL_BLEND);
      break;
    case Blend::Add:
      glEnable(GL_BLEND);
      glBlendFunc(GL_ONE, GL_ONE);
      break;
    case Blend::Over:
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      break;
  }
  glPolygonMode(GL_FRONT_AND_BACK, s.wireframe ? GL_LINE : GL_FILL);
}

}  // namespace krajina::gl
