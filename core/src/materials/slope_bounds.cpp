#include "krajina/core/slope_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace krajina {
namespace {

// dx² + dz² of the central differences at (i, j), clamped at the border as the height texture is.
float gradient2(const Heightfield& f, int i, int j) {
  const int w = f.width(), h = f.height();
  const float dx = f.at(std::min(i + 1, w - 1), j) - f.at(std::max(i - 1, 0), j);
  const float dz = f.at(i, std::min(j + 1, h - 1)) - f.at(i, std::max(j - 1, 0));
  const float g2 = dx * dx + dz * dz;
  return g2 == g2 ? g2 : std::numeric_limits<float>::infinity();  // a NaN height: steep, not flat
}

float normalY(float gradient2, float spacing_m) {
  const float up = 2.0f * spacing_m;
  return up / std::sqrt(up * up + gradient2);
}

}  // namespace

float shadingNormalY(const Heightfield& field, int i, int j) {
  return normalY(gradient2(field, i, j), field.spacing());
}

SlopeBounds::SlopeBounds(const Heightfield& field)
    : width_(field.width()), height_(field.height()), spacing_m_(field.spacing()) {
  Level base;
  base.cellsX = (width_ + kCell - 1) / kCell;
  base.cellsZ = (height_ + kCell - 1) / kCell;
  base.maxGradient2.assign(std::size_t(base.cellsX) * std::size_t(base.cellsZ), 0.0f);
  for (int j = 0; j < height_; ++j) {
    float* row = base.maxGradient2.data() + std::size_t(j / kCell) * std::size_t(base.cellsX);
    for (int i = 0; i < width_; ++i) row[i / kCell] = std::max(row[i / kCell], gradient2(field, i, j));
  }
  levels_.push_back(std::move(base));
  while (levels_.back().cellsX > 1 || levels_.back().cellsZ > 1) {
    const Level& fine = levels_.back();
    Level coarse;
    coarse.cellsX = (fine.cellsX + 1) / 2;
    coarse.cellsZ = (fine.cellsZ + 1) / 2;
    coarse.maxGradient2.assign(std::size_t(coarse.cellsX) * std::size_t(coarse.cellsZ), 0.0f);
    for (int z = 0; z < fine.cellsZ; ++z)
      for (int x = 0; x < fine.cellsX; ++x) {
        float& c = coarse.maxGradient2[std::size_t(z / 2) * std::size_t(coarse.cellsX) + std::size_t(x / 2)];
        c = std::max(c, fine.maxGradient2[std::size_t(z) * std::size_t(fine.cellsX) + std::size_t(x)]);
      }
    levels_.push_back(std::move(coarse));
  }
}

float SlopeBounds::minNormalY(glm::vec2 lo_m, glm::vec2 hi_m) const {
  if (width_ <= 0 || height_ <= 0) return 1.0f;
  int i0 = 0, i1 = width_ - 1, j0 = 0, j1 = height_ - 1;  // not finite: all of it
  if (std::isfinite(lo_m.x) && std::isfinite(lo_m.y) && std::isfinite(hi_m.x) && std::isfinite(hi_m.y)) {
    // The samples whose normals blend into the rectangle, one more on each side for rounding.
    auto sample = [&](float m, int n, float widen) {
      const float s = widen < 0.0f ? std::floor(m / spacing_m_) : std::ceil(m / spacing_m_);
      return int(std::clamp(s + widen, 0.0f, float(n - 1)));
    };
    i0 = sample(std::min(lo_m.x, hi_m.x), width_, -1.0f);
    i1 = sample(std::max(lo_m.x, hi_m.x), width_, 1.0f);
    j0 = sample(std::min(lo_m.y, hi_m.y), height_, -1.0f);
    j1 = sample(std::max(lo_m.y, hi_m.y), height_, 1.0f);
  }
  int x0 = i0 / kCell, x1 = i1 / kCell, z0 = j0 / kCell, z1 = j1 / kCell;
  std::size_t level = 0;
  while (level + 1 < levels_.size() && (x1 - x0 >= 4 || z1 - z0 >= 4)) {
    x0 /= 2, x1 /= 2, z0 /= 2, z1 /= 2;
    ++level;
  }
  const Level& l = levels_[level];
  float g2 = 0.0f;
  for (int z = z0; z <= z1; ++z)
    for (int x = x0; x <= x1; ++x)
      g2 = std::max(g2, l.maxGradient2[std::size_t(z) * std::size_t(l.cellsX) + std::size_t(x)]);
  return normalY(g2, spacing_m_);
}

std::size_t SlopeBounds::bytes() const {
  std::size_t b = 0;
  for (const Level& l : levels_) b += l.maxGradient2.size() * sizeof(float);
  return b;
}

}  // namespace krajina
