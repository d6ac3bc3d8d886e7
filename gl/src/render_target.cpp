#include "krajina/gl/render_target.h"

#include <cstring>

namespace krajina::gl {

RenderTarget::RenderTarget(int width, int height)
    : width_(width), height_(height), color_(createTexture(GL_TEXTURE_2D)), fbo_(createFramebuffer()) {
  glTextureStorage2D(color_.id(), 1, GL_RGBA8, width, height);
  glNamedFramebufferTexture(fbo_.id(), GL_COLOR_ATTACHMENT0, color_.id(), 0);
}

void RenderTarget::bind() const {
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_.id());
  glViewport(0, 0, width_, height_);
}

std::vector<std::uint8_t> RenderTarget::readRgb() const {
  return readFramebufferRgb(fbo_.id(), width_, height_);
}

std::vector<std::uint8_t> readFramebufferRgb(GLuint framebuffer, int width, int height) {
  const std::size_t row = std::size_t(width) * 3;
  std::vector<std::uint8_t> pixels(row * std::size_t(height));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
  // GL's origin is the bottom-left: flip to top-first.
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < height / 2; ++y) {
    std::uint8_t* a = pixels.data() + std::size_t(y) * row;
    std::uint8_t* b = pixels.data() + std::size_t(height - 1 - y) * row;
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
  return pixels;
}

}  // namespace krajina::gl
