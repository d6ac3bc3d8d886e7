// A regular grid of heights in metres: the terrain every method and bake starts from.
//
// Coordinates (used everywhere in krajina): metres, Y up, x east, z south. Sample (0,0) sits at the world
// origin; sample (i, j) (column i, row j) sits at x = i·spacing, z = j·spacing. Row 0 is the northern edge.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "krajina/core/result.h"

namespace krajina {

class Heightfield {
 public:
  Heightfield() = default;
  // Precondition: width, height >= 2 and spacing > 0 (loaders check before they get here).
  Heightfield(int width, int height, float spacing_m, std::vector<float> heights_m);
  Heightfield(int width, int height, float spacing_m);  // all heights zero

  int width() const { return width_; }
  int height() const { return height_; }
  float spacing() const { return spacing_m_; }                      // metres per sample
  float extentX() const { return float(width_ - 1) * spacing_m_; }  // metres
  float extentZ() const { return float(height_ - 1) * spacing_m_; }
  bool empty() const { return heights_.empty(); }
  std::size_t sampleCount() const { return heights_.size(); }
  std::size_t bytes() const { return heights_.size() * sizeof(float); }

  float at(int i, int j) const { return heights_[std::size_t(j) * std::size_t(width_) + std::size_t(i)]; }
  float& at(int i, int j) { return heights_[std::size_t(j) * std::size_t(width_) + std::size_t(i)]; }
  // Clamped to the border.
  float atClamped(int i, int j) const;

  // World x/z in metres; outside the grid the border is extended (NaN coordinates read sample 0).
  float sampleNearest(float x_m, float z_m) const;
  float sampleBilinear(float x_m, float z_m) const;

  std::span<const float> heights() const { return heights_; }
  std::span<float> heights() { return heights_; }

  // Min and max height; call updateRange() after editing heights through at()/heights().
  float minHeight() const { return min_m_; }
  float maxHeight() const { return max_m_; }
  void updateRange();

  void setSpacing(float spacing_m) { spacing_m_ = spacing_m; }

 private:
  int width_ = 0;
  int height_ = 0;
  float spacing_m_ = 1.0f;
  float min_m_ = 0.0f;
  float max_m_ = 0.0f;
  std::vector<float> heights_;
};

// The range krajina's maths is built for: spacing in [1 mm, 100 km], every height finite and within ±1000 km
// (Earth's relief spans ±11 km; the margin allows any vertical exaggeration), so extents, camera placement
// and float positions stay finite. `source` names the terrain in the message.
Status checkPhysicalRange(const Heightfield& field, std::string_view source);

}  // namespace krajina
