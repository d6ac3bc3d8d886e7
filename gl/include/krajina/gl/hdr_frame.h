// The frame every surface draws into: linear radiance (display units, shaders/sky_common.glsl) in an RGBA16F
// colour target with a 32-bit float depth target (reversed-Z), owned by the renderer. The resolve pass turns
// it into the displayed image. 8 bytes + 4 bytes per pixel (11 MB at 1280×720).
#pragma once

#include <vector>

#include "krajina/gl/objects.h"
#include "krajina/gl/pass.h"

namespace krajina::gl {

class HdrFrame {
 public:
  // Reallocates when the size changed (the contents are then undefined until the next frame).
  void ensureSize(int width, int height);
  PassTarget target() const { return {fbo_.id(), width_, height_}; }
  GLuint color() const { return color_.id(); }
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t gpuBytes() const { return std::size_t(width_) * std::size_t(height_) * 12; }
  // The linear colour, RGB float, top row first (what PFM and Radiance HDR writers expect).
  std::vector<float> readLinearRgb() const;

 private:
  int width_ = 0, height_ = 0;
  Texture color_, depth_;
  Framebuffer fbo_;
};

}  // namespace krajina::gl
