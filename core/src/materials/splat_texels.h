// Private: a sample's weights as the splat map's two RGBA8 texels (rules.cpp, splat_files.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <utility>

#include "krajina/core/materials.h"

namespace krajina::materials {

// Weights ≥ 0 that sum to 1 → layers 0–3 and 4–7, summing to exactly 255: largest remainder (floor every
// weight · 255, then give the missing units to the largest fractions, the first layer first among equal
// ones). Without branches: a layer gets a unit when fewer layers than are missing come before it in that
// order, which is the order of picking them one by one.
//
// Defined for any input, NaN included (a NaN height makes every weight NaN): the truncation gives INT_MIN
// outside int's range, as x86's cvttss2si and the vector kernels' cvttps2dq do, and the total wraps.
[[gnu::always_inline]] inline int truncateToInt(float x) {
  return x >= -2147483648.0f && x < 2147483648.0f ? int(x) : std::numeric_limits<int>::min();
}
[[gnu::always_inline]] inline std::pair<std::uint32_t, std::uint32_t> quantizeWeights(const float* w) {
  int q[kMaterialLayers];
  float rest[kMaterialLayers];
  std::uint32_t total = 0;
  for (int l = 0; l < kMaterialLayers; ++l) {
    const float scaled = w[l] * 255.0f;
    q[l] = truncateToInt(scaled);
    rest[l] = scaled - float(q[l]);
    total += std::uint32_t(q[l]);
  }
  const int missing = int(255u - total);
  std::uint32_t texel[2] = {0, 0};
  for (int l = 0; l < kMaterialLayers; ++l) {
    int before = 0;
    for (int m = 0; m < kMaterialLayers; ++m)
      before += int(rest[m] > rest[l]) | (int(rest[m] == rest[l]) & int(m < l));
    texel[l / 4] |= (std::uint32_t(q[l]) + std::uint32_t(before < missing)) << (8 * (l % 4));
  }
  return {texel[0], texel[1]};
}
inline std::pair<std::uint32_t, std::uint32_t> quantizeWeights(const std::array<float, kMaterialLayers>& w) {
  return quantizeWeights(w.data());
}

}  // namespace krajina::materials
