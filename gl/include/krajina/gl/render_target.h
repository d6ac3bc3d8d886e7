// An offscreen RGBA8 colour framebuffer — where the renderer resolves its HDR frame headless — and reading it
// back.
#pragma once

#include <cstdint>
#include <vector>

#include "krajina/gl/objects.h"

namespace krajina::gl {

class RenderTarget {
 public:
  RenderTarget(int width, int height);
  void bind() const;  // as the draw framebuffer, with a viewport of its size
  int width() const { return width_; }
  int height() const { return height_; }
  GLuint framebuffer() const { return fbo_.id(); }
  // Top row first, RGB8, tightly packed (what image writers expect).
  std::vector<std::uint8_t> readRgb() const;

 private:
  int width_, height_;
  Texture color_;
  Framebuffer fbo_;
};

// Reads the currently bound read framebuffer (e.g. the window's) as RGB8, top row first.
std::vector<std::uint8_t> readFramebufferRgb(GLuint framebuffer, int width, int height);

}  // namespace krajina::gl
