#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "krajina/core/display_transform.h"
#include "krajina/core/material_layers.h"
#include "krajina/core/materials.h"
#include "materials/splat_texels.h"

namespace krajina {
namespace {

int dominant(const std::array<float, kMaterialLayers>& w) {
  return int(std::max_element(w.begin(), w.end()) - w.begin());
}

SurfaceSample flatAt(float height_m) {
  SurfaceSample s;
  s.height_m = height_m;
  return s;
}

TEST(MaterialRulesTest, HandMadeSurfacesGetTheirLayer) {
  const MaterialRules r;  // snow 2800 m, tree line 1900 m, sea 0 m
  EXPECT_EQ(dominant(materialWeights(flatAt(400.0f), r)), int(MaterialLayer::Grass));
  EXPECT_EQ(dominant(materialWeights(flatAt(2.0f), r)), int(MaterialLayer::Sand));
  EXPECT_EQ(dominant(materialWeights(flatAt(3100.0f), r)), int(MaterialLayer::Snow));
  EXPECT_EQ(dominant(materialWeights(flatAt(4000.0f), r)), int(MaterialLayer::Ice));
  EXPECT_EQ(dominant(materialWeights(flatAt(2100.0f), r)), int(MaterialLayer::DryGrass));

  SurfaceSample cliff = flatAt(400.0f);
  cliff.slope_deg = 60.0f;
  EXPECT_EQ(dominant(materialWeights(cliff, r)), int(MaterialLayer::Rock));
  cliff.height_m = 3500.0f;  // snow does not hold on a cliff
  EXPECT_EQ(dominant(materialWeights(cliff, r)), int(MaterialLayer::Rock));

  SurfaceSample talus = flatAt(2000.0f);
  talus.slope_deg = 31.0f;
  EXPECT_EQ(dominant(materialWeights(talus, r)), int(MaterialLayer::Scree));

  SurfaceSample gully = flatAt(500.0f);
  gully.curvature_per_m = 0.01f;
  gully.skyVisibility = 0.4f;
  EXPECT_EQ(dominant(materialWeights(gully, r)), int(MaterialLayer::Soil));
}

TEST(MaterialRulesTest, WeightsAreNonNegativeAndSumToOne) {
  const MaterialRules r;
  for (float h : {-50.0f, 0.0f, 3.0f, 800.0f, 1900.0f, 2800.0f, 3600.0f, 9000.0f})
    for (float slope : {0.0f, 15.0f, 30.0f, 45.0f, 80.0f})
      for (float noise : {-1.0f, 0.0f, 1.0f}) {
        SurfaceSample s = flatAt(h);
        s.slope_deg = slope;
        s.noise = s.noise2 = noise;
        const auto w = materialWeights(s, r);
        for (float x : w) EXPECT_GE(x, 0.0f);
        EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0f), 1.0f, 1e-5f);
      }
}

TEST(MaterialRulesTest, LinesComeFromTheLatitudeInMetres) {
  // Tennessee ridges at 36° N, 236–1076 m: no snow, whatever the map's own range.
  const MaterialRules tennessee = rulesForLatitude(36.0);
  EXPECT_GT(tennessee.snowLine_m, 3000.0f);
  for (float h : {236.0f, 700.0f, 1076.0f}) {
    SurfaceSample s = flatAt(h);
    s.noise = 1.0f;  // the line's highest excursion downwards in height terms
    EXPECT_EQ(materialWeights(s, tennessee)[int(MaterialLayer::Snow)], 0.0f) << h;
  }
  EXPECT_NEAR(rulesForLatitude(46.0).snowLine_m, 2809.0f, 5.0f);  // the Alps
  EXPECT_LT(rulesForLatitude(70.0).snowLine_m, 1000.0f);
  EXPECT_FLOAT_EQ(rulesForLatitude(-46.0).snowLine_m, rulesForLatitude(46.0).snowLine_m);
  EXPECT_FLOAT_EQ(rulesForLatitude(46.0).treeLine_m, rulesForLatitude(46.0).snowLine_m - 900.0f);
}

TEST(MaterialRulesTest, NoiseIsDeterministicSmoothAndBounded) {
  EXPECT_EQ(materialNoise(123.0f, 456.0f, 400.0f, 7), materialNoise(123.0f, 456.0f, 400.0f, 7));
  EXPECT_NE(materialNoise(123.0f, 456.0f, 400.0f, 7), materialNoise(123.0f, 456.0f, 400.0f, 8));
  float lo = 1.0f, hi = -1.0f;
  for (int k = 0; k < 4000; ++k) {
    const float x = float(k) * 3.7f, n = materialNoise(x, 0.3f * x, 400.0f, 1);
    lo = std::min(lo, n);
    hi = std::max(hi, n);
    // A metre changes it by little: its finest octave's period is 400/8 m.
    EXPECT_LT(std::abs(materialNoise(x + 1.0f, 0.3f * x, 400.0f, 1) - n), 0.1f);
  }
  EXPECT_GE(lo, -1.0f);
  EXPECT_LE(hi, 1.0f);
  EXPECT_GT(hi - lo, 0.8f);  // it does vary
}

Heightfield slopeField() {
  // West half flat at 300 m, east half a 50° ramp climbing east.
  const int n = 33;
  const float spacing = 10.0f, rise = spacing * std::tan(50.0f * 3.14159265f / 180.0f);
  Heightfield f(n, n, spacing);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) f.at(i, j) = 300.0f + float(std::max(0, i - 16)) * rise;
  f.updateRange();
  return f;
}

// Largest remainder, the first layer first among equal remainders: eight equal weights give 31.875 each, so
// the seven missing units go to layers 0–6.
TEST(SplatMapTest, QuantisationGivesTheMissingUnitsToTheLargestRemaindersFirstLayerFirst) {
  const auto bytes = [](std::pair<std::uint32_t, std::uint32_t> t) {
    std::array<int, kMaterialLayers> q{};
    for (int l = 0; l < kMaterialLayers; ++l)
      q[std::size_t(l)] = int(((l < 4 ? t.first : t.second) >> (8 * (l % 4))) & 0xFF);
    return q;
  };
  std::array<float, kMaterialLayers> w{};
  w.fill(1.0f / 8.0f);
  EXPECT_EQ(bytes(materials::quantizeWeights(w)),
            (std::array<int, kMaterialLayers>{32, 32, 32, 32, 32, 32, 32, 31}));
  // Two equal halves of one unit's worth: 127.5 each, one unit missing, the first gets it.
  w.fill(0.0f);
  w[2] = w[6] = 0.5f;
  EXPECT_EQ(bytes(materials::quantizeWeights(w)),
            (std::array<int, kMaterialLayers>{0, 0, 128, 0, 0, 0, 127, 0}));
  // The largest remainder wins over earlier layers: 63.2, 64.3, 127.5 → one unit missing, to the last.
  w.fill(0.0f);
  w[1] = 63.2f / 255.0f, w[3] = 64.3f / 255.0f, w[5] = 127.5f / 255.0f;
  const auto q = bytes(materials::quantizeWeights(w));
  EXPECT_EQ(q[1], 63);
  EXPECT_EQ(q[3], 64);
  EXPECT_EQ(q[5], 128);
}

TEST(SplatMapTest, EverySampleSumsToExactly255AndFollowsTheRules) {
  const Heightfield f = slopeField();
  const MaterialRules r;
  const SplatMap splat = computeSplatMap(f, {}, r, 2);
  ASSERT_EQ(splat.width, f.width());
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) {
      const std::size_t k = std::size_t(j) * std::size_t(f.width()) + std::size_t(i);
      int sum = 0;
      for (int b = 0; b < 4; ++b)
        sum += int((splat.layers0123[k] >> (8 * b)) & 0xFF) + int((splat.layers4567[k] >> (8 * b)) & 0xFF);
      ASSERT_EQ(sum, 255) << i << "," << j;
      const auto w = materialWeights(surfaceAt(f, i, j, {}, r), r);
      for (int l = 0; l < kMaterialLayers; ++l)
        EXPECT_NEAR(splat.weight(i, j, l), w[std::size_t(l)], 1.0f / 255.0f);
    }
  EXPECT_GT(splat.weight(4, 16, int(MaterialLayer::Grass)), 0.5f);  // the flat
  EXPECT_GT(splat.weight(28, 16, int(MaterialLayer::Rock)), 0.9f);  // the ramp
  // Threads do not change the result.
  const SplatMap one = computeSplatMap(f, {}, r, 1);
  EXPECT_EQ(one.layers0123, splat.layers0123);
  EXPECT_EQ(one.layers4567, splat.layers4567);
}

// The Into forms write every texel of memory they reuse: over a map of another size and over one of the
// same size holding other texels, the maps equal fresh ones.
TEST(SplatMapTest, BuildsIntoReusedMemoryEqualFreshOnes) {
  MaterialRules r;
  Heightfield f(53, 29, 40.0f), small(7, 5, 40.0f);
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) f.at(i, j) = 300.0f + 37.0f * float((i * 7 + j * 13) % 11);
  f.updateRange();
  small.updateRange();
  std::array<glm::vec3, kMaterialLayers> albedo{};
  for (int l = 0; l < kMaterialLayers; ++l) albedo[std::size_t(l)] = glm::vec3(0.1f * float(l + 1));
  const SplatMap fresh = computeSplatMap(f, {}, r, 2);
  const MapTexels fresh_colour = computeColourMap(fresh, albedo, 2);
  SplatMap reused = computeSplatMap(small, {}, r, 2);
  MapTexels reused_colour = computeColourMap(reused, albedo, 2);
  for (int round = 0; round < 2; ++round) {
    computeSplatMapInto(reused, f, {}, r, 2);
    computeColourMapInto(reused_colour, reused, albedo, 2);
    EXPECT_EQ(reused.width, f.width());
    EXPECT_EQ(reused.height, f.height());
    EXPECT_EQ(reused.layers0123, fresh.layers0123) << round;
    EXPECT_EQ(reused.layers4567, fresh.layers4567) << round;
    EXPECT_EQ(reused_colour, fresh_colour) << round;
    std::fill(reused.layers0123.begin(), reused.layers0123.end(), 0xDEADBEEFu);  // other texels, same size
    std::fill(reused.layers4567.begin(), reused.layers4567.end(), 0xDEADBEEFu);
    std::fill(reused_colour.begin(), reused_colour.end(), 0xDEADBEEFu);
  }
}

// On a plain at the snow line the noise alone decides snow or not: the map's row-wise noise (computed per
// lattice cell, not per sample) must be the rules' noise at every sample.
TEST(SplatMapTest, TheNoiseThatMovesTheLinesIsTheRulesNoiseAtEverySample) {
  MaterialRules r;
  Heightfield f(97, 61, 37.5f);
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) f.at(i, j) = r.snowLine_m;
  f.updateRange();
  const SplatMap splat = computeSplatMap(f, {}, r, 2);
  float lo = 1.0f, hi = 0.0f;
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) {
      const SurfaceSample s = surfaceAt(f, i, j, {}, r);
      const auto w = materialWeights(s, r);
      for (int l = 0; l < kMaterialLayers; ++l)
        ASSERT_NEAR(splat.weight(i, j, l), w[std::size_t(l)], 1.0f / 255.0f)
            << i << "," << j << " layer " << l;
      const float snow = splat.weight(i, j, int(MaterialLayer::Snow));
      lo = std::min(lo, snow), hi = std::max(hi, snow);
    }
  EXPECT_LT(lo, 0.2f);
  EXPECT_GT(hi, 0.8f);
}

// Streamed windows (tile_window.h): the noises are the world's, at the window's origin, so two overlapping
// windows give the same texels on their overlap. A plain at the snow line, where the noise alone decides;
// an inexact spacing and origins 30 km and 800 km out.
TEST(SplatMapTest, TwoOverlappingWindowsAgreeOnTheirOverlap) {
  MaterialRules r;
  const float spacing = 30.87f;
  Heightfield a(97, 61, spacing), b(97, 61, spacing);
  for (Heightfield* f : {&a, &b}) {
    for (int j = 0; j < f->height(); ++j)
      for (int i = 0; i < f->width(); ++i) f->at(i, j) = r.snowLine_m;
    f->updateRange();
  }
  for (const glm::ivec2 first : {glm::ivec2(1000, -700), glm::ivec2(-26000, 25000)}) {
    const glm::ivec2 shift(40, 25);  // b's sample (0, 0) is a's (40, 25)
    const glm::dvec2 origin_a = glm::dvec2(first) * double(spacing);
    const glm::dvec2 origin_b = glm::dvec2(first + shift) * double(spacing);
    const SplatMap sa = computeSplatMap(a, {}, r, 2, origin_a), sb = computeSplatMap(b, {}, r, 1, origin_b);
    const SplatMap local_a = computeSplatMap(a, {}, r, 2), local_b = computeSplatMap(b, {}, r, 2);
    int differ = 0, differ_local = 0;
    float lo = 1.0f, hi = 0.0f;
    for (int j = shift.y; j < a.height(); ++j)
      for (int i = shift.x; i < a.width(); ++i) {
        const std::size_t ka = std::size_t(j) * 97 + std::size_t(i),
                          kb = std::size_t(j - shift.y) * 97 + std::size_t(i - shift.x);
        differ += sa.layers0123[ka] != sb.layers0123[kb] || sa.layers4567[ka] != sb.layers4567[kb];
        differ_local += local_a.layers0123[ka] != local_b.layers0123[kb];
        const float snow = sa.weight(i, j, int(MaterialLayer::Snow));
        lo = std::min(lo, snow), hi = std::max(hi, snow);
      }
    EXPECT_EQ(differ, 0) << first.x;
    // Without the origin the overlap's materials differ: the test sees a jump at a window move.
    EXPECT_GT(differ_local, 100) << first.x;
    EXPECT_LT(lo, 0.2f);  // the noise does decide here
    EXPECT_GT(hi, 0.8f);
    // The map's row-wise noise is the rules' noise at the world position.
    for (const glm::ivec2 s : {glm::ivec2(0, 0), glm::ivec2(50, 30), glm::ivec2(96, 60)}) {
      const auto w = materialWeights(surfaceAt(a, s.x, s.y, {}, r, origin_a), r);
      for (int l = 0; l < kMaterialLayers; ++l)
        EXPECT_NEAR(sa.weight(s.x, s.y, l), w[std::size_t(l)], 1.0f / 255.0f);
    }
  }
}

TEST(SplatMapTest, SurfaceMeasuresSlopeCurvatureAndSkyVisibility) {
  const Heightfield f = slopeField();
  std::vector<float> sky(f.sampleCount(), 0.25f);
  const SurfaceSample flat = surfaceAt(f, 4, 4, sky, MaterialRules{});
  EXPECT_FLOAT_EQ(flat.slope_deg, 0.0f);
  EXPECT_FLOAT_EQ(flat.curvature_per_m, 0.0f);
  EXPECT_FLOAT_EQ(flat.skyVisibility, 0.25f);
  EXPECT_NEAR(surfaceAt(f, 24, 4, sky, MaterialRules{}).slope_deg, 50.0f, 0.01f);
  EXPECT_GT(surfaceAt(f, 16, 4, sky, MaterialRules{}).curvature_per_m,
            0.0f);  // the foot of the ramp: concave
  EXPECT_NEAR(surfaceAt(f, 32, 4, {}, MaterialRules{}).slope_deg, 50.0f, 0.01f);  // one-sided at the border
}

TEST(ColourMapTest, EqualsTheRulesColour) {
  const Heightfield f = slopeField();
  const SplatMap splat = computeSplatMap(f, {}, MaterialRules{}, 2);
  std::array<glm::vec3, kMaterialLayers> albedo{};
  for (int l = 0; l < kMaterialLayers; ++l)
    albedo[std::size_t(l)] = glm::vec3(0.05f * float(l + 1), 0.3f, 0.02f * float(l));
  const auto colour = computeColourMap(splat, albedo, 2);
  ASSERT_EQ(colour.size(), f.sampleCount());
  for (int j = 0; j < f.height(); j += 3)
    for (int i = 0; i < f.width(); ++i) {
      glm::vec3 expected(0.0f);
      for (int l = 0; l < kMaterialLayers; ++l) expected += splat.weight(i, j, l) * albedo[std::size_t(l)];
      const std::uint32_t t = colour[std::size_t(j) * std::size_t(f.width()) + std::size_t(i)];
      EXPECT_NEAR(srgb8ToLinear(std::uint8_t(t & 0xFF)), expected.x, 0.004f);
      EXPECT_NEAR(srgb8ToLinear(std::uint8_t((t >> 8) & 0xFF)), expected.y, 0.004f);
      EXPECT_NEAR(srgb8ToLinear(std::uint8_t((t >> 16) & 0xFF)), expected.z, 0.004f);
      EXPECT_EQ(t >> 24, 0xFFu);
    }
}

TEST(ColourMapTest, SrgbRoundTrips) {
  for (int k = 0; k < 256; ++k) EXPECT_EQ(linearToSrgb8(srgb8ToLinear(std::uint8_t(k))), k);
  EXPECT_FLOAT_EQ(srgb8ToLinear(255), 1.0f);
  EXPECT_EQ(linearToSrgb8(0.5f), std::uint8_t(std::lround(255.0f * encodeSrgb(0.5f))));
  // The step table gives the exact transfer's result for every value (a sweep, with the ends).
  for (int k = -1000; k <= 121000; ++k) {
    const float c = float(k) / 120000.0f;
    ASSERT_EQ(linearToSrgb8(c), std::uint8_t(std::lround(255.0f * encodeSrgb(std::clamp(c, 0.0f, 1.0f)))))
        << c;
  }
}

// The colour map's mip levels for a streamed window's upload (colourMapLevels): the sizes glTexStorage2D
// gives (⌊size / 2^k⌋, at least 1) down to 1 × 1; a 2 × 2 block of black and white averages in linear light
// (0.5 → sRGB 188, not 128); a uniform colour stays itself; alpha averages; a map of another size is none;
// an odd side is scaled, not cut: the last texel of level 1 reads the source's last column.
TEST(ColourMapTest, MipLevelsAverageInLinearLight) {
  const int w = 384, h = 6;
  std::vector<std::uint32_t> colour(std::size_t(w) * std::size_t(h), 0xFF336699u);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      colour[std::size_t(j) * std::size_t(w) + std::size_t(i)] = (i + j) % 2 ? 0x00FFFFFFu : 0xFF000000u;
  const auto levels = colourMapLevels(colour, w, h);
  ASSERT_EQ(levels.size(), 8u);  // 192×3, 96×1, 48, 24, 12, 6, 3, 1
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const int lw = std::max(1, w >> (l + 1)), lh = std::max(1, h >> (l + 1));
    EXPECT_EQ(levels[l].size(), std::size_t(lw) * std::size_t(lh)) << l;
  }
  const std::uint32_t grey = levels[0][0];
  EXPECT_EQ(grey & 0xFFu, linearToSrgb8(0.5f));
  EXPECT_EQ(grey & 0xFFu, 188u);
  EXPECT_EQ((grey >> 8) & 0xFFu, 188u);
  EXPECT_EQ(grey >> 24, 128u);  // (255 + 0 + 0 + 255) / 4, rounded
  EXPECT_EQ(levels[0][5], 0xFF336699u);
  EXPECT_EQ(levels[0][std::size_t(192) * 2 + 100], 0xFF336699u);
  EXPECT_TRUE(colourMapLevels(colour, w + 1, h).empty());

  std::vector<std::uint32_t> odd(std::size_t(w) * std::size_t(h),
                                 0xFF000000u);  // black, the last column white
  for (int j = 0; j < h; ++j) odd[std::size_t(j) * std::size_t(w) + std::size_t(w - 1)] = 0xFFFFFFFFu;
  const auto scaled = colourMapLevels(odd, w, h);
  EXPECT_GT(scaled[0][191] & 0xFFu, 100u);  // x = 383.97: mostly the white last column
  EXPECT_EQ(scaled[0][190] & 0xFFu, 0u);
}

TEST(MaterialModeTest, ParsesTheNames) {
  for (std::size_t k = 0; k < kMaterialModeNames.size(); ++k)
    EXPECT_EQ(parseMaterialMode(kMaterialModeNames[k]), MaterialMode(k));
  EXPECT_FALSE(parseMaterialMode("Splat"));
  EXPECT_FALSE(parseMaterialMode(""));
}

}  // namespace
}  // namespace krajina
