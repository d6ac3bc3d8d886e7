// An offscreen colour (RGBA8) + depth (32-bit float, for reversed-Z) framebuffer, and reading it back.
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
  Texture color_, depth_;
  Framebuffer fbo_;
};

// For an offscreen pass inside a frame (a LUT face, the shadow map, a panorama): binds `framebuffer` as the
// draw framebuffer with a width × height viewport, and restores the previous draw framebuffer and viewport
// when it goes out of scope.
class ScopedDrawTarget {
 public:
  ScopedDrawTarget(GLuint framebuffer, int width, int height);
  ~ScopedDrawTarget();
  ScopedDrawTarget(const ScopedDrawTarget&) = delete;
  ScopedDrawTarget& operator=(const ScopedDrawTarget&) = delete;

 private:
  GLint previous_ = 0;
  GLint viewport_[4] = {0, 0, 0, 0};
};

// Reads the currently bound read framebuffer (e.g. the window's) as RGB8, top row first.
std::vector<std::uint8_t> readFramebufferRgb(GLuint framebuffer, int width, int height);

}  // namespace krajina::gl
