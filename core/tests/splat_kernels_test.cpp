// The splat and colour maps' vector kernels (materials/splat_kernels.h) against the scalar reference, bit for
// bit: whole maps (built-in terrain, streamed-window origins, NaN, flat, steep, border samples, the noise's
// lattice rows kept between map rows) and crafted rows of extreme inputs.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "krajina/core/generator.h"
#include "krajina/core/materials.h"
#include "materials/splat_kernels.h"
#include "materials/splat_texels.h"

namespace krajina {
namespace {

using materials::SplatKernel;

std::vector<SplatKernel> vectorKernels() {
  std::vector<SplatKernel> out;
  for (SplatKernel k : {SplatKernel::Sse2, SplatKernel::Avx2, SplatKernel::Avx512})
    if (materials::splatKernelAvailable(k)) out.push_back(k);
  return out;
}

// Samples a step.
int lanes(SplatKernel k) {
  return k == SplatKernel::Avx512 ? 16 : k == SplatKernel::Avx2 ? 8 : 4;
}

// The number of samples where two maps differ (in either texel or the colour).
void expectSameMaps(const Heightfield& f, std::span<const float> sky, const MaterialRules& r,
                    glm::dvec2 origin, const char* what) {
  const SplatMap ref = materials::computeSplatMapWith(SplatKernel::Scalar, f, sky, r, 1, origin);
  std::array<glm::vec3, kMaterialLayers> albedo{};
  for (int l = 0; l < kMaterialLayers; ++l)
    albedo[std::size_t(l)] =
        glm::vec3(0.03f + 0.11f * float(l), 0.5f - 0.05f * float(l), 0.9f / float(l + 1));
  const auto ref_colour = materials::computeColourMapWith(SplatKernel::Scalar, ref, albedo, 1);
  for (SplatKernel k : vectorKernels()) {
    const SplatMap fast = materials::computeSplatMapWith(k, f, sky, r, 2, origin);
    std::size_t differ = 0, first = f.sampleCount();
    for (std::size_t i = 0; i < f.sampleCount(); ++i)
      if (fast.layers0123[i] != ref.layers0123[i] || fast.layers4567[i] != ref.layers4567[i]) {
        ++differ;
        first = std::min(first, i);
      }
    EXPECT_EQ(differ, 0u) << what << ", kernel " << int(k) << ", first at " << first % std::size_t(f.width())
                          << "," << first / std::size_t(f.width());
    const auto colour = materials::computeColourMapWith(k, ref, albedo, 2);
    EXPECT_EQ(colour, ref_colour) << what << ", kernel " << int(k);
  }
}

Heightfield roughField(int w, int h, float spacing, float relief, std::uint32_t seed) {
  Heightfield f(w, h, spacing);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, relief);
  for (float& v : f.heights()) v = u(rng);
  f.updateRange();
  return f;
}

TEST(SplatKernelTest, TheBestKernelIsOneThisMachineRuns) {
  EXPECT_TRUE(materials::splatKernelAvailable(materials::bestSplatKernel()));
  EXPECT_TRUE(materials::splatKernelAvailable(SplatKernel::Scalar));
#if defined(__x86_64__)
  EXPECT_TRUE(materials::splatKernelAvailable(SplatKernel::Sse2));
  EXPECT_EQ(materials::splatKernelAvailable(SplatKernel::Avx2), bool(__builtin_cpu_supports("avx2")));
  EXPECT_EQ(materials::splatKernelAvailable(SplatKernel::Avx512),
            __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl"));
#endif
}

TEST(SplatKernelTest, TheBuiltInTerrainGivesTheReferenceMapsBitForBit) {
  GeneratorOptions o;
  o.size = 257;
  const Heightfield f = std::move(generateTerrain(o).value());
  expectSameMaps(f, {}, rulesForRelief(f.minHeight(), f.maxHeight()), {}, "built-in 257");
  expectSameMaps(f, {}, rulesForLatitude(46.0), {}, "built-in 257, the Alps' lines");
  // A baked sky visibility, here any values in and out of 0..1.
  std::vector<float> sky(f.sampleCount());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.2f, 1.2f);
  for (float& v : sky) v = u(rng);
  expectSameMaps(f, sky, rulesForRelief(f.minHeight(), f.maxHeight()), {}, "built-in 257 with sky");
}

// The maps' row-wise reference (lattice rows interpolated along x once per lattice row and kept between map
// rows, on two threads) is the per-sample definition at every sample: quantizeWeights(materialWeights(
// surfaceAt)), bit for bit, at spacings whose octaves change lattice row every few rows, every row, or more.
TEST(SplatKernelTest, TheRowWiseReferenceIsThePerSampleDefinitionBitForBit) {
  MaterialRules r;
  r.snowLine_m = 600.0f, r.treeLine_m = 300.0f, r.beachHeight_m = 40.0f, r.noiseScale_m = 150.0f;
  for (const float spacing : {2.5f, 11.0f, 60.0f})
    for (const glm::dvec2 origin : {glm::dvec2(0.0), glm::dvec2(-3300.0, 4180.5)}) {
      const Heightfield f = roughField(37, 71, spacing, 900.0f, std::uint32_t(spacing * 10.0f));
      for (SplatKernel k : {SplatKernel::Scalar, materials::bestSplatKernel()}) {
        const SplatMap map = materials::computeSplatMapWith(k, f, {}, r, 2, origin);
        for (int j = 0; j < f.height(); ++j)
          for (int i = 0; i < f.width(); ++i) {
            const auto [a, b] =
                materials::quantizeWeights(materialWeights(surfaceAt(f, i, j, {}, r, origin), r));
            const std::size_t at = std::size_t(j) * std::size_t(f.width()) + std::size_t(i);
            ASSERT_EQ(map.layers0123[at], a)
                << "kernel " << int(k) << " spacing " << spacing << " " << i << "," << j;
            ASSERT_EQ(map.layers4567[at], b)
                << "kernel " << int(k) << " spacing " << spacing << " " << i << "," << j;
          }
      }
    }
}

TEST(SplatKernelTest, StreamedWindowOriginsAndEveryRowWidthGiveTheReferenceMaps) {
  MaterialRules r;
  r.snowLine_m = 600.0f, r.treeLine_m = 300.0f, r.beachHeight_m = 40.0f;
  // Widths around the vectors' 4 and 8 (the scalar tail: 9 and 17 leave one sample after the vectors), from
  // a field's smallest, 2; spacings from many samples per noise cell to several cells per sample (100 m: the
  // finest octave's cell is ~24 m).
  for (const int w : {2, 3, 5, 8, 9, 15, 17, 31, 67})
    for (const float spacing : {0.37f, 30.87f, 100.0f})
      for (const glm::dvec2 origin :
           {glm::dvec2(0.0), glm::dvec2(30870.0, -21609.0), glm::dvec2(-8.0e5, 7.9e5)}) {
        const Heightfield f = roughField(w, 13, spacing, 900.0f, std::uint32_t(w * 31 + int(spacing)));
        expectSameMaps(f, {}, r, origin, "rough");
      }
}

TEST(SplatKernelTest, FlatSteepNanAndInfiniteSamplesGiveTheReferenceMaps) {
  MaterialRules r;
  Heightfield f(41, 23, 10.0f);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) {
      float h = r.snowLine_m;                        // flat at the snow line: the noise decides
      if (i > 10 && i < 20) h = 1000.0f * float(i);  // a 84° cliff (atan's reciprocal branch)
      if (i >= 20 && i < 30) h = 3.0f * float(i) + 10.0f * u(rng);  // gentle (no reduction), then mid (45°)
      if (i >= 30) h = 2.0f + 0.001f * float(j);                    // the shore, nearly flat
      f.at(i, j) = h;
    }
  f.at(5, 5) = std::numeric_limits<float>::quiet_NaN();
  f.at(0, 0) = std::numeric_limits<float>::quiet_NaN();  // a corner: one-sided differences
  f.at(33, 7) = std::numeric_limits<float>::infinity();
  f.at(34, 9) = -std::numeric_limits<float>::infinity();
  f.at(36, 11) = std::numeric_limits<float>::denorm_min();
  f.at(37, 12) = -0.0f;
  f.at(12, 22) = 3.0e38f;  // bottom row, overflowing differences
  f.updateRange();
  std::vector<float> sky(f.sampleCount(), 0.7f);
  sky[40] = std::numeric_limits<float>::quiet_NaN();
  sky[100] = -std::numeric_limits<float>::infinity();
  expectSameMaps(f, {}, r, {}, "flat/steep/NaN");
  expectSameMaps(f, sky, r, {}, "flat/steep/NaN with sky");
  expectSameMaps(f, sky, rulesForRelief(0.0f, 4000.0f), {1234.5, -987.25}, "flat/steep/NaN, relief rules");
}

// Crafted rows: every input of the row loop random over wide ranges (NaN, infinities and denormals among
// them), and unusual rules, through the kernels and the reference.
TEST(SplatKernelTest, CraftedRowsOfExtremeInputsGiveTheReferenceTexels) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const float specials[] = {std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::denorm_min(),
                            -0.0f,
                            0.0f,
                            1e-30f,
                            2.414213562f,
                            0.414213562f,
                            1.0f};
  const auto value = [&](float scale) {
    if (rng() % 16 == 0) return specials[rng() % std::size(specials)];
    return u(rng) * scale;
  };
  for (int round = 0; round < 40; ++round) {
    MaterialRules r;
    if (round % 4 == 1) r = rulesForLatitude(double(u(rng)) * 90.0);
    if (round % 4 == 2) r.rockSlope_deg = 0.0f, r.snowMaxSlope_deg = 90.0f, r.noiseAmplitude_m = 0.0f;
    if (round % 4 == 3) r.snowLine_m = -1.0e9f, r.iceAboveSnow_m = 0.0f;  // snow and ice everywhere
    const materials::RuleSteps steps(r);
    const int w = 61;
    std::vector<float> rows[9];
    for (auto& v : rows) v.resize(std::size_t(w));
    for (int i = 0; i < w; ++i) {
      for (int k = 0; k < 5; ++k) rows[k][std::size_t(i)] = value(round % 2 ? 5000.0f : 50.0f);  // heights
      rows[5][std::size_t(i)] = value(20.0f) + 10.0f;                                            // step x
      rows[6][std::size_t(i)] = value(1.5f);                                                     // sky
      rows[7][std::size_t(i)] = value(1.2f);                                                     // noises
      rows[8][std::size_t(i)] = value(1.2f);
    }
    const materials::SplatRowInputs in{rows[0].data(), rows[1].data(), rows[2].data(), rows[3].data(),
                                       rows[4].data(), rows[5].data(), rows[6].data(), rows[7].data(),
                                       rows[8].data(), value(30.0f),   value(900.0f)};
    std::vector<std::uint32_t> ref0(static_cast<std::size_t>(w)), ref1(static_cast<std::size_t>(w));
    materials::splatRowReference(steps, in, 0, w, ref0.data(), ref1.data());
    for (SplatKernel k : vectorKernels()) {
      std::vector<std::uint32_t> out0(std::size_t(w), 0xDEADBEEFu), out1(std::size_t(w), 0xDEADBEEFu);
      const int done = materials::splatRowKernel(k, steps, in, w, out0.data(), out1.data());
      EXPECT_EQ(done, w / lanes(k) * lanes(k));
      for (int i = 0; i < done; ++i) {
        ASSERT_EQ(out0[std::size_t(i)], ref0[std::size_t(i)]) << "round " << round << " sample " << i;
        ASSERT_EQ(out1[std::size_t(i)], ref1[std::size_t(i)]) << "round " << round << " sample " << i;
      }
      EXPECT_EQ(out0[std::size_t(done)], 0xDEADBEEFu);  // the tail is the reference's
    }
  }
}

// Quantisation of weights with equal remainders (the first layer first), NaN, zeros and sums off one.
TEST(SplatKernelTest, TheQuantisationKernelsBreakTiesAndTreatNanAsTheReference) {
  std::mt19937 rng(13);
  const int w = 4 * 8 * 7 + 5;
  std::vector<std::vector<float>> layers(kMaterialLayers, std::vector<float>(static_cast<std::size_t>(w)));
  for (int i = 0; i < w; ++i) {
    std::array<float, kMaterialLayers> x{};
    switch (i % 7) {
      case 0:
        x.fill(1.0f / 8.0f);
        break;  // seven units to layers 0–6
      case 1:
        x[rng() % 8] = 0.5f, x[rng() % 8] += 0.5f;
        break;  // 127.5 twice, or one 1
      case 2:
        for (float& v : x) v = float(rng() % 4) / 6.0f;
        break;  // sixths: ties of 42.5
      case 3:
        x.fill(std::numeric_limits<float>::quiet_NaN());
        break;  // a NaN sample
      case 4:
        for (float& v : x) v = float(rng() % 1000) / 999.0f;
        break;  // any, not summing to one
      case 5:
        x.fill(0.0f), x[i % 8] = -0.0f, x[(i + 3) % 8] = 1.0f;
        break;  // a signed zero beside a one
      default:
        for (float& v : x) v = float(rng() % 3) * (1.0f / 3.0f);
        break;
    }
    for (int l = 0; l < kMaterialLayers; ++l) layers[std::size_t(l)][std::size_t(i)] = x[std::size_t(l)];
  }
  std::array<const float*, kMaterialLayers> rows{};
  for (int l = 0; l < kMaterialLayers; ++l) rows[std::size_t(l)] = layers[std::size_t(l)].data();
  for (SplatKernel k : vectorKernels()) {
    std::vector<std::uint32_t> out0(static_cast<std::size_t>(w)), out1(static_cast<std::size_t>(w));
    const int done = materials::quantizeRowKernel(k, rows.data(), w, out0.data(), out1.data());
    EXPECT_GT(done, w - lanes(k));
    for (int i = 0; i < done; ++i) {
      float x[kMaterialLayers];
      for (int l = 0; l < kMaterialLayers; ++l) x[l] = rows[std::size_t(l)][i];
      const auto [a, b] = materials::quantizeWeights(x);
      ASSERT_EQ(out0[std::size_t(i)], a) << "kernel " << int(k) << " sample " << i;
      ASSERT_EQ(out1[std::size_t(i)], b) << "kernel " << int(k) << " sample " << i;
    }
  }
}

// The colour map of any texels (not only sums of 255) and unusual albedos (NaN and over 1 among them), and
// linear values exactly on the sRGB codes' thresholds.
TEST(SplatKernelTest, TheColourKernelsEncodeAnyTexelsAsTheReference) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float specials[] = {0.0f,
                            -0.0f,
                            1.0f,
                            1.5f,
                            -0.25f,
                            std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::denorm_min()};
  // The least linear value of each code and the float below it (bisection over the bit patterns).
  std::vector<float> thresholds;
  for (int code = 1; code <= 255; ++code) {
    std::uint32_t lo = 0, hi = std::bit_cast<std::uint32_t>(1.0f);
    while (hi - lo > 1) {
      const std::uint32_t mid = lo + (hi - lo) / 2;
      (linearToSrgb8(std::bit_cast<float>(mid)) >= code ? hi : lo) = mid;
    }
    thresholds.push_back(std::bit_cast<float>(hi));
    thresholds.push_back(std::bit_cast<float>(lo));
  }
  // The kernels' table encodes the values below 1/8192 as 0 without looking: code 1 starts above.
  EXPECT_EQ(linearToSrgb8(std::nextafter(1.0f / float(materials::kSrgbBuckets), 0.0f)), 0);
  EXPECT_GT(thresholds[0], 1.0f / float(materials::kSrgbBuckets));
  const int w = 203;
  std::vector<std::uint32_t> a(static_cast<std::size_t>(w)), b(static_cast<std::size_t>(w));
  std::vector<std::uint32_t> ref(static_cast<std::size_t>(w)), out(static_cast<std::size_t>(w));
  for (int round = 0; round < 30 + int(thresholds.size()) / 3; ++round) {
    materials::ColourRowInputs in = materials::colourRowInputs({});
    for (auto& c : in.unit)
      for (int ch = 0; ch < 3; ++ch)
        c[ch] = (round > 20 && rng() % 5 == 0) ? specials[rng() % std::size(specials)] : u(rng) / 255.0f;
    for (int i = 0; i < w; ++i) {
      a[std::size_t(i)] = std::uint32_t(rng());
      b[std::size_t(i)] = round % 3 ? std::uint32_t(rng()) & 0x0F0F0F0Fu : 0u;
    }
    if (round >=
        30) {  // one unit of layer 0 alone: the linear colour is the unit, on or just below a threshold
      for (int ch = 0; ch < 3; ++ch) in.unit[0][ch] = thresholds[std::size_t(3 * (round - 30) + ch)];
      for (int i = 0; i < w; i += 2) a[std::size_t(i)] = 1u, b[std::size_t(i)] = 0u;
    }
    materials::colourRowReference(in, a.data(), b.data(), 0, w, ref.data());
    for (SplatKernel k : vectorKernels()) {
      const int done = materials::colourRowKernel(k, in, a.data(), b.data(), w, out.data());
      EXPECT_GT(done, w - lanes(k));
      for (int i = 0; i < done; ++i)
        ASSERT_EQ(out[std::size_t(i)], ref[std::size_t(i)])
            << "kernel " << int(k) << " round " << round << " i " << i;
    }
  }
}

// The row-wise noise (lattice rows hashed per cell and interpolated along x per row) is materialNoise's at
// every sample.
TEST(SplatKernelTest, TheNoiseRowsAreMaterialNoiseBitForBit) {
  for (const float spacing : {0.5f, 7.0f, 30.87f, 100.0f})
    for (const double origin : {0.0, -12345.678, 8.0e5})
      for (const int w : {3, 16, 77}) {
        const float z = float(origin * 0.5) + 17.25f;
        for (SplatKernel k :
             {SplatKernel::Scalar, SplatKernel::Sse2, SplatKernel::Avx2, SplatKernel::Avx512}) {
          const auto row = materials::noiseRowWith(k, w, origin, spacing, z, 200.0f, 77u);
          for (int i = 0; i < w; ++i) {
            const float x = float(origin + double(i) * double(spacing));
            ASSERT_EQ(std::bit_cast<std::uint32_t>(row[std::size_t(i)]),
                      std::bit_cast<std::uint32_t>(materialNoise(x, z, 200.0f, 77u)))
                << "kernel " << int(k) << " spacing " << spacing << " origin " << origin << " i " << i;
          }
        }
      }
}

}  // namespace
}  // namespace krajina
