// Geometry clipmaps (clipmap.h): the per-level height store and its toroidal update.
#include <algorithm>
#include <cassert>
#include <cstdlib>

#include "krajina/core/clipmap.h"

namespace krajina {

void clipmapChangedLines(int level, glm::ivec2 from, glm::ivec2 to, int texture_size,
                         std::vector<ClipmapLine>& out) {
  const int n = texture_size, mask = n - 1;
  const glm::ivec2 d = to - from;
  if (std::abs(d.x) >= n || std::abs(d.y) >= n) {
    for (int r = 0; r < n; ++r) out.push_back({level, true, r});
    return;
  }
  // Lattice lines in the new window [to, to + N) but not the old one; each maps to one texel line.
  const int x0 = d.x > 0 ? from.x + n : to.x, x1 = d.x > 0 ? to.x + n : from.x;
  for (int x = x0; x < x1; ++x) out.push_back({level, false, x & mask});
  const int z0 = d.y > 0 ? from.y + n : to.y, z1 = d.y > 0 ? to.y + n : from.y;
  for (int z = z0; z < z1; ++z) out.push_back({level, true, z & mask});
}

void ClipmapHeights::reset(const ClipmapLayout& layout, const Heightfield& field) {
  field_ = &field;
  levels_ = layout.levels;
  n_ = layout.textureSize();
  texels_.assign(std::size_t(levels_) * std::size_t(n_) * std::size_t(n_), glm::vec2(0.0f));
  corners_.assign(std::size_t(levels_), glm::ivec2(0));
  lines_.clear();
  valid_ = false;
}

glm::vec2 ClipmapHeights::compute(int l, glm::ivec2 g) const {
  const Heightfield& f = *field_;
  const int s = 1 << l, max_x = f.width() - 1, max_z = f.height() - 1;
  const glm::ivec2 p = g * s;
  const float h0 = f.at(std::clamp(p.x, 0, max_x), std::clamp(p.y, 0, max_z));
  if (l + 1 >= levels_) return {h0, h0};  // the coarsest level never morphs
  const bool ox = (g.x & 1) != 0, oz = (g.y & 1) != 0;
  if (!ox && !oz) return {h0, h0};  // a vertex of level l+1 as well
  glm::ivec2 e(ox ? s : 0, oz ? s : 0);
  if (ox && oz && (((g.x >> 1) + (g.y >> 1)) & 1) != 0) e.y = -e.y;  // the coarse cell's diagonal
  auto inside = [&](glm::ivec2 q) {
    return q.x >= 0 && q.y >= 0 && q.x <= max_x && q.y <= max_z;
  };
  if (!inside(p) || !inside(p - e) || !inside(p + e)) return {h0, h0};  // the border rule of rings.h
  return {h0, 0.5f * (f.at(p.x - e.x, p.y - e.y) + f.at(p.x + e.x, p.y + e.y))};
}

void ClipmapHeights::writeLine(const ClipmapLine& line, glm::ivec2 corner) {
  const int mask = n_ - 1;
  glm::vec2* level = texels_.data() + std::size_t(line.level) * std::size_t(n_) * std::size_t(n_);
  // The lattice coordinate in [corner, corner + N) that maps to texel t.
  auto lattice = [&](int t, int c) {
    return c + ((t - c) & mask);
  };
  if (line.row) {
    const int z = lattice(line.index, corner.y);
    for (int t = 0; t < n_; ++t)
      level[std::size_t(line.index) * n_ + t] = compute(line.level, {lattice(t, corner.x), z});
  } else {
    const int x = lattice(line.index, corner.x);
    for (int t = 0; t < n_; ++t)
      level[std::size_t(t) * n_ + line.index] = compute(line.level, {x, lattice(t, corner.y)});
  }
}

void ClipmapHeights::update(std::span<const glm::ivec2> corners) {
  assert(int(corners.size()) == levels_);
  lines_.clear();
  if (!valid_) {
    rebuild(corners);
    return;
  }
  for (int l = 0; l < levels_; ++l) {
    const std::size_t first = lines_.size();
    clipmapChangedLines(l, corners_[std::size_t(l)], corners[std::size_t(l)], n_, lines_);
    for (std::size_t k = first; k < lines_.size(); ++k) writeLine(lines_[k], corners[std::size_t(l)]);
    corners_[std::size_t(l)] = corners[std::size_t(l)];
  }
}

void ClipmapHeights::rebuild(std::span<const glm::ivec2> corners) {
  assert(int(corners.size()) == levels_);
  lines_.clear();
  for (int l = 0; l < levels_; ++l) {
    corners_[std::size_t(l)] = corners[std::size_t(l)];
    for (int r = 0; r < n_; ++r) {
      lines_.push_back({l, true, r});
      writeLine(lines_.back(), corners_[std::size_t(l)]);
    }
  }
  valid_ = true;
}

}  // namespace krajina
