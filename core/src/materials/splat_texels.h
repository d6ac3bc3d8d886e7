// Private: a sample's weights as the splat map's two RGBA8 texels (rules.cpp, splat_files.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <utility>

#include "krajina/core/materials.h"

namespace krajina::materials {

// Weights ≥ 0 that sum to 1 → layers 0–3 and 4–7, summing to exactly 255: largest remainder (floor every
// weight · 255, then give the missing units to the largest fractions).
std::pair<std::uint32_t, std::uint32_t> quantizeWeights(const std::array<float, kMaterialLayers>& w);

}  // namespace krajina::materials
