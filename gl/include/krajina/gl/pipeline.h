// Pipeline state: each pass sets the whole state it needs from one struct (STYLE.md: no free-floating
// glEnable).
#pragma once

#include <epoxy/gl.h>

namespace krajina::gl {

struct PipelineState {
  bool depthTest = true;
  GLenum depthFunc = GL_GREATER;  // reversed-Z
  bool depthWrite = true;
  bool cullBackFaces = true;  // counter-clockwise front faces
  bool blend = false;         // premultiplied-alpha "over" when on
  bool wireframe = false;

  // A pass over the whole target (sky cube faces, panoramas): no depth test or write, both faces drawn.
  static PipelineState fullScreen() {
    PipelineState s;
    s.depthTest = false;
    s.depthWrite = false;
    s.cullBackFaces = false;
    return s;
  }
};

// Sets every field of `state` (not a delta), plus the clip convention krajina uses everywhere.
void applyPipeline(const PipelineState& state);

}  // namespace krajina::gl
