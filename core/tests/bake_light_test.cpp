// Phong (thesis eq. 10–14) against hand-computed values, and the light map against phong().
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "krajina/core/light_map.h"

namespace krajina {
namespace {

LightMapParams handParams() {
  LightMapParams p;
  p.sunDirection = {0.6f, 0.8f, 0.0f};
  p.viewDirection = {0.0f, 1.0f, 0.0f};
  p.sunColor = {1.0f, 0.5f, 0.25f};
  p.ambientColor = {0.2f, 0.2f, 0.2f};
  p.ambientReflectance = 0.5f;
  p.diffuseReflectance = 0.7f;
  p.specularReflectance = 0.3f;
  p.specularExponent = 3;
  return p;
}

void expectVec(const glm::vec3& got, const glm::vec3& want) {
  EXPECT_NEAR(got.x, want.x, 1e-5f);
  EXPECT_NEAR(got.y, want.y, 1e-5f);
  EXPECT_NEAR(got.z, want.z, 1e-5f);
}

TEST(BakeLightTest, PhongMatchesHandComputedValues) {
  // N = up, L = (0.6, 0.8, 0): N·L = 0.8. I_A = 0.2 · 0.5 · 1 = 0.1. I_D = I_L · 0.7 · 0.8 = (0.56, 0.28,
  // 0.14). R = 2 · 0.8 · N − L = (−0.6, 0.8, 0), V·R = 0.8, 0.8³ = 0.512: I_S = I_L · 0.3 · 0.512 = (0.1536,
  // 0.0768, 0.0384).
  const LightMapParams p = handParams();
  expectVec(phong({0, 1, 0}, 1.0f, 1.0f, p), {0.8136f, 0.4568f, 0.2784f});
  // Half the sun's disc hidden halves the sun's terms; half the sky hidden halves the ambient one.
  expectVec(phong({0, 1, 0}, 0.5f, 1.0f, p),
            {0.1f + 0.28f + 0.0768f, 0.1f + 0.14f + 0.0384f, 0.1f + 0.07f + 0.0192f});
  expectVec(phong({0, 1, 0}, 1.0f, 0.5f, p),
            {0.05f + 0.56f + 0.1536f, 0.05f + 0.28f + 0.0768f, 0.05f + 0.14f + 0.0384f});
}

TEST(BakeLightTest, PhongTiltedNormalAndBackFacing) {
  const LightMapParams p = handParams();
  // N = (0.6, 0.8, 0) = L: N·L = 1, N·up = 0.8; R = 2N − L = L, V·R = 0.8 again.
  // I = 0.2·0.5·0.8 + I_L (0.7 + 0.3 · 0.512).
  const glm::vec3 n{0.6f, 0.8f, 0.0f};
  const float sun = 0.7f + 0.3f * 0.512f;
  expectVec(phong(n, 1.0f, 1.0f, p), {0.08f + sun, 0.08f + 0.5f * sun, 0.08f + 0.25f * sun});
  // Facing away from the sun (N·L < 0): ambient only, no diffuse, no specular.
  const glm::vec3 away = glm::normalize(glm::vec3(-1.0f, 0.3f, 0.0f));  // N·L < 0
  const float amb = 0.1f * away.y;
  expectVec(phong(away, 1.0f, 1.0f, p), {amb, amb, amb});
}

TEST(BakeLightTest, NightHillsStayShadedByTheLightFromAbove) {
  // The thesis's fix: with no sun a slope is still darker than flat ground.
  LightMapParams p;
  p.sunColor = glm::vec3(0.0f);
  p.ambientColor = glm::vec3(0.1f, 0.1f, 0.2f);
  EXPECT_LT(phong(glm::normalize(glm::vec3(1, 1, 0)), 1, 1, p).z, phong({0, 1, 0}, 1, 1, p).z);
}

std::vector<PackedNormal> randomNormals(std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<PackedNormal> out(n);
  for (PackedNormal& v : out) {
    const glm::vec3 d = glm::normalize(glm::vec3(u(rng), std::abs(u(rng)) + 0.05f, u(rng)));
    v = packNormal(d);
  }
  return out;
}

void expectMapMatchesPhong(const LightMapParams& p, bool with_sun, bool with_sky) {
  std::mt19937 rng(7);
  const std::size_t n = 200003;  // not a multiple of the chunk or vector width
  const std::vector<PackedNormal> normals = randomNormals(n, rng);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  std::vector<float> sun(n), sky(n);
  for (std::size_t k = 0; k < n; ++k) sun[k] = u01(rng), sky[k] = u01(rng);
  std::vector<std::uint32_t> out(n);
  computeLightMap(normals, with_sun ? std::span<const float>(sun) : std::span<const float>(),
                  with_sky ? std::span<const float>(sky) : std::span<const float>(), p, out);
  int mismatches = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const glm::vec3 want =
        phong(unpackNormal(normals[k]), with_sun ? sun[k] : 1.0f, with_sky ? sky[k] : 1.0f, p);
    const std::uint8_t got[3] = {lightRed(out[k]), lightGreen(out[k]), lightBlue(out[k])};
    for (int c = 0; c < 3; ++c) {
      const float expected = std::min(std::max(want[c], 0.0f), 1.0f) * 255.0f;
      if (std::abs(float(got[c]) - expected) > 1.0f && ++mismatches < 5)
        ADD_FAILURE() << "texel " << k << " channel " << c << ": " << int(got[c]) << " vs " << expected;
    }
    if ((out[k] >> 24) != 255u && ++mismatches < 5)
      ADD_FAILURE() << "texel " << k << ": alpha " << (out[k] >> 24);
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(BakeLightTest, LightMapMatchesPhongPerTexel) {
  LightMapParams p = handParams();
  p.sunDirection = glm::normalize(glm::vec3(0.3f, 0.5f, -0.8f));
  p.sunColor = {1.2f, 1.0f, 0.8f};  // bright enough that some texels clamp at 255
  expectMapMatchesPhong(p, true, true);
  expectMapMatchesPhong(p, false, true);
  expectMapMatchesPhong(p, true, false);
  p.specularReflectance = 0.0f;  // the matte kernel
  expectMapMatchesPhong(p, true, true);
  expectMapMatchesPhong(p, false, false);
  p.specularReflectance = 0.5f;
  p.specularExponent = 255;
  expectMapMatchesPhong(p, true, true);
  p.specularExponent = 0;
  expectMapMatchesPhong(p, true, true);
}

}  // namespace
}  // namespace krajina
