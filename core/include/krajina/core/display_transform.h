// The display transform's CPU twin (gl/shaders/tonemap.glsl): linear radiance in display units → an sRGB
// value in [0, 1], before the 8-bit dither. The GL tests hold the GPU resolve to it and tone-map with it the
// linear frames they save for inspection.
//
// Tone curve: K. Narkowicz, "ACES Filmic Tone Mapping Curve" (2016), a fit of the ACES RRT + sRGB ODT,
// x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14) per channel; sRGB: IEC 61966-2-1.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/vec3.hpp>

namespace krajina {

inline float acesFitted(float x) {
  return std::clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
}

inline float encodeSrgb(float c) {
  return c < 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// Exposure, tone curve and sRGB, per channel; negative radiance counts as 0.
inline glm::vec3 displayFromLinear(const glm::vec3& linear, float exposure) {
  const auto one = [exposure](float c) {
    return encodeSrgb(acesFitted(std::max(c, 0.0f) * exposure));
  };
  return {one(linear.x), one(linear.y), one(linear.z)};
}

}  // namespace krajina
