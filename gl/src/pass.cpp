#include "krajina/gl/pass.h"

namespace krajina::gl {

void runPass(const Pass& p) {
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, p.target.framebuffer);
  glViewport(0, 0, p.target.width, p.target.height);
  applyPipeline(p.state);
  if (p.clearColor || p.clearDepth) {
    GLbitfield mask = 0;
    if (p.clearColor) {
      glClearColor(p.clearColor->x, p.clearColor->y, p.clearColor->z, p.clearColor->w);
      mask |= GL_COLOR_BUFFER_BIT;
    }
    if (p.clearDepth) {
      glDepthMask(GL_TRUE);  // a clear obeys the depth mask
      glClearDepthf(*p.clearDepth);
      mask |= GL_DEPTH_BUFFER_BIT;
    }
    glClear(mask);
    glDepthMask(p.state.depthWrite ? GL_TRUE : GL_FALSE);
  }
  glUseProgram(p.program);
  for (const TextureInput& t : p.textures) glBindTextureUnit(t.unit, t.texture);
  for (const BufferInput& b : p.buffers) glBindBufferBase(b.target, b.index, b.buffer);
  p.draw();
  for (const BufferInput& b : p.buffers) glBindBufferBase(b.target, b.index, 0);
  for (const TextureInput& t : p.textures) glBindTextureUnit(t.unit, 0);
  glUseProgram(0);
}

void runOffscreenPass(const Pass& pass) {
  GLint previous = 0, viewport[4] = {0, 0, 0, 0};
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
  glGetIntegerv(GL_VIEWPORT, viewport);
  runPass(pass);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(previous));
  glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
}

}  // namespace krajina::gl
