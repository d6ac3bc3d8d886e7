#include "krajina/gl/hdr_frame.h"

#include <algorithm>

namespace krajina::gl {

void HdrFrame::ensureSize(int width, int height) {
  if (fbo_ && width == width_ && height == height_) return;
  width_ = width, height_ = height;
  color_ = createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(color_.id(), 1, GL_RGBA16F, width, height);
  setLinearClamp(color_.id());  // the resolve upscales a frame rendered at a smaller scale
  depth_ = createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(depth_.id(), 1, GL_DEPTH_COMPONENT32F, width, height);
  fbo_ = createFramebuffer();
  glNamedFramebufferTexture(fbo_.id(), GL_COLOR_ATTACHMENT0, color_.id(), 0);
  glNamedFramebufferTexture(fbo_.id(), GL_DEPTH_ATTACHMENT, depth_.id(), 0);
}

std::vector<float> HdrFrame::readLinearRgb() const {
  const std::size_t row = std::size_t(width_) * 3;
  std::vector<float> pixels(row * std::size_t(height_));
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTextureImage(color_.id(), 0, GL_RGB, GL_FLOAT, GLsizei(pixels.size() * sizeof(float)), pixels.data());
  // GL's rows run bottom-up: flip to top row first.
  for (int y = 0; y < height_ / 2; ++y)
    std::swap_ranges(pixels.begin() + std::ptrdiff_t(std::size_t(y) * row),
                     pixels.begin() + std::ptrdiff_t(std::size_t(y + 1) * row),
                     pixels.begin() + std::ptrdiff_t(std::size_t(height_ - 1 - y) * row));
  return pixels;
}

}  // namespace krajina::gl
