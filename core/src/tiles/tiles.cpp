#include "krajina/core/tiles.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <fmt/format.h>

namespace krajina {

std::string describe(const TileKey& key) {
  return fmt::format("tile ({}, {}) level {}", key.x, key.z, key.level);
}

Status validate(const TileLayout& l) {
  if (l.samples < 17 || l.samples > 4097 || !std::has_single_bit(unsigned(l.samples - 1)))
    return Error{fmt::format("tiles: {} samples per side: must be 2^n + 1 in [17, 4097]", l.samples)};
  if (l.border < 0 || l.border > 256)
    return Error{fmt::format("tiles: border {}: must be in [0, 256] samples", l.border)};
  if (!std::isfinite(l.spacing_m) || l.spacing_m <= 0.0f || l.spacing_m > 100000.0f)
    return Error{fmt::format("tiles: spacing {} m: must be a finite number in (0, 100000]", l.spacing_m)};
  if (l.levels < 1 || l.levels > 16)
    return Error{fmt::format("tiles: {} levels: must be in [1, 16]", l.levels)};
  return Ok{};
}

void Tile::updateRange() {
  float lo = heights.empty() ? 0.0f : at(0, 0), hi = lo;
  for (int j = 0; j < samples; ++j) {
    for (int i = 0; i < samples; ++i) {
      lo = std::min(lo, at(i, j));
      hi = std::max(hi, at(i, j));
    }
  }
  minHeight = lo;
  maxHeight = hi;
}

}  // namespace krajina
