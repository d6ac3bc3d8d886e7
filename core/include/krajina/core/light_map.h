// The light map: Phong lighting precomputed per texel (thesis §2.1.2 eq. 10–14, §3 "wLoaderLight"; SPEC
// §1.4).
//
//   I_V = I_A + I_D + I_S                         (10)
//   I_A = I_a · r_A · max(N·up, 0) · sky          (11, the thesis's improvement: ambient as a second diffuse
//                                                   light from straight above, so hills stay shaded at night)
//   I_D = I_L · r_D · max(N·L, 0) · sun           (12)
//   I_S = I_L · r_S · max(V·R, 0)^n_S · sun       (13), only where N·L > 0
//   R   = 2 (N·L) N − L                           (14)
//
// `sun` is the soft-shadow intensity (the visible fraction of the sun's disc, shadow_height.h), `sky` the sky
// visibility (ambient occlusion, sky_visibility.h); either may be left out (taken as 1). Colours are linear
// RGB, per channel; the result is clamped to [0, 1] and stored as 8 bits, linear (the light map multiplies
// the terrain's colour; it is not an sRGB picture).
//
// Memory: 4 bytes per texel (RGBA8 in one uint32, R in the low byte, A = 255): 4.2 MB at 1025², 67 MB at
// 4097².
#pragma once

#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "krajina/core/normal_map.h"

namespace krajina {

struct LightMapParams {
  glm::vec3 sunDirection{0.0f, 1.0f, 0.0f};   // L: unit vector towards the sun
  glm::vec3 viewDirection{0.0f, 1.0f, 0.0f};  // V: unit vector towards the viewer (a bake has no camera: up)
  glm::vec3 sunColor{1.0f};                   // I_L
  glm::vec3 ambientColor{0.3f};               // I_a
  float ambientReflectance = 1.0f;            // r_A
  float diffuseReflectance = 1.0f;            // r_D
  float specularReflectance = 0.0f;           // r_S (terrain is matte by default)
  int specularExponent = 16;                  // n_S, 0..255
  int threads = 0;                            // 0: std::thread::hardware_concurrency()
};

// Eq. 10–14 for one unit normal, unclamped: the reference the light map and the shader are tested against.
glm::vec3 phong(const glm::vec3& normal, float sun_visibility, float sky_visibility,
                const LightMapParams& params);

// RGBA8 texel as written by computeLightMap.
inline std::uint8_t lightRed(std::uint32_t t) {
  return std::uint8_t(t & 0xFFu);
}
inline std::uint8_t lightGreen(std::uint32_t t) {
  return std::uint8_t((t >> 8) & 0xFFu);
}
inline std::uint8_t lightBlue(std::uint32_t t) {
  return std::uint8_t((t >> 16) & 0xFFu);
}

// Writes round(255 · clamp(phong(...), 0, 1)) per channel for every texel (to within 1 LSB).
// Preconditions: out.size() == normals.size(); sun_visibility and sky_visibility each empty or of that size;
// params.specularExponent in [0, 255]; sunDirection and viewDirection unit vectors.
void computeLightMap(std::span<const PackedNormal> normals, std::span<const float> sun_visibility,
                     std::span<const float> sky_visibility, const LightMapParams& params,
                     std::span<std::uint32_t> out_rgba8);

}  // namespace krajina
