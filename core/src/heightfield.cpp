#include "krajina/core/heightfield.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <fmt/format.h>

namespace krajina {

Heightfield::Heightfield(int width, int height, float spacing_m, std::vector<float> heights_m)
    : width_(width), height_(height), spacing_m_(spacing_m), heights_(std::move(heights_m)) {
  assert(width >= 2 && height >= 2 && spacing_m > 0.0f);
  assert(heights_.size() == std::size_t(width) * std::size_t(height));
  updateRange();
}

Heightfield::Heightfield(int width, int height, float spacing_m)
    : Heightfield(width, height, spacing_m,
                  std::vector<float>(std::size_t(width) * std::size_t(height), 0.0f)) {}

float Heightfield::atClamped(int i, int j) const {
  return at(std::clamp(i, 0, width_ - 1), std::clamp(j, 0, height_ - 1));
}

namespace {
// Sample coordinate clamped to [0, hi]; NaN maps to 0 (std::clamp would pass it through to an int cast).
float clampCoord(float v, float hi) {
  return v >= 0.0f ? (v <= hi ? v : hi) : 0.0f;
}
}  // namespace

float Heightfield::sampleNearest(float x_m, float z_m) const {
  const int i = int(std::lround(clampCoord(x_m / spacing_m_, float(width_ - 1))));
  const int j = int(std::lround(clampCoord(z_m / spacing_m_, float(height_ - 1))));
  return at(i, j);
}

float Heightfield::sampleBilinear(float x_m, float z_m) const {
  const float u = clampCoord(x_m / spacing_m_, float(width_ - 1));
  const float v = clampCoord(z_m / spacing_m_, float(height_ - 1));
  const int i = std::min(int(u), width_ - 2);
  const int j = std::min(int(v), height_ - 2);
  const float fu = u - float(i);
  const float fv = v - float(j);
  const float h00 = at(i, j), h10 = at(i + 1, j), h01 = at(i, j + 1), h11 = at(i + 1, j + 1);
  return (h00 * (1 - fu) + h10 * fu) * (1 - fv) + (h01 * (1 - fu) + h11 * fu) * fv;
}

void Heightfield::updateRange() {
  if (heights_.empty()) {
    min_m_ = max_m_ = 0.0f;
    return;
  }
  const auto [lo, hi] = std::minmax_element(heights_.begin(), heights_.end());
  min_m_ = *lo;
  max_m_ = *hi;
}

Status checkPhysicalRange(const Heightfield& field, std::string_view source) {
  const float s = field.spacing();
  if (!(s >= 1e-3f && s <= 1e5f))
    return Error{fmt::format("{}: spacing {} m per sample is outside 0.001..100000 m", source, s)};
  for (std::size_t k = 0; k < field.sampleCount(); ++k) {
    const float h = field.heights()[k];
    if (!(std::abs(h) <= 1e6f))
      return Error{
          fmt::format("{}: sample ({}, {}): height {} m is not finite or beyond ±1000 km (check the "
                      "height scale or range)",
                      source, k % std::size_t(field.width()), k / std::size_t(field.width()), h)};
  }
  return Ok{};
}

}  // namespace krajina
