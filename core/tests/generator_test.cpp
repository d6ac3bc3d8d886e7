#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "krajina/core/generator.h"

namespace krajina {
namespace {

// Small maps keep the suite fast; 257 still exercises both erosion levels (a 65² coarse grid).
GeneratorOptions smallOptions(int size = 257) {
  GeneratorOptions o;
  o.size = size;
  o.threads = 2;
  return o;
}

Heightfield generateOrFail(const GeneratorOptions& o) {
  Result<Heightfield> r = generateTerrain(o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(r).value() : Heightfield{};
}

bool sameBytes(const Heightfield& a, const Heightfield& b) {
  return a.sampleCount() == b.sampleCount() && a.sampleCount() > 0 &&
         std::memcmp(a.heights().data(), b.heights().data(), a.bytes()) == 0;
}

double mean(const Heightfield& f) {
  double sum = 0.0;
  for (float h : f.heights()) sum += h;
  return sum / double(f.sampleCount());
}

double standardDeviation(const Heightfield& f) {
  const double m = mean(f);
  double sum = 0.0;
  for (float h : f.heights()) sum += (h - m) * (h - m);
  return std::sqrt(sum / double(f.sampleCount()));
}

// Mean absolute discrete Laplacian: how much the surface bends from sample to sample.
double roughness(const Heightfield& f) {
  double sum = 0.0;
  for (int j = 1; j + 1 < f.height(); ++j) {
    for (int i = 1; i + 1 < f.width(); ++i) {
      sum += std::fabs(f.at(i - 1, j) + f.at(i + 1, j) + f.at(i, j - 1) + f.at(i, j + 1) - 4.0f * f.at(i, j));
    }
  }
  return sum / double((f.width() - 2) * (f.height() - 2));
}

TEST(GeneratorTest, SameSeedGivesIdenticalBytes) {
  const GeneratorOptions o = smallOptions();
  const Heightfield a = generateOrFail(o);
  const Heightfield b = generateOrFail(o);
  EXPECT_TRUE(sameBytes(a, b));
}

TEST(GeneratorTest, DifferentSeedsGiveDifferentTerrain) {
  GeneratorOptions o = smallOptions();
  const Heightfield a = generateOrFail(o);
  o.seed = 2;
  const Heightfield b = generateOrFail(o);
  o.seed = 1ull << 40;  // high bits must matter too
  const Heightfield c = generateOrFail(o);
  ASSERT_EQ(a.sampleCount(), b.sampleCount());
  std::size_t differ_ab = 0, differ_ac = 0;
  for (std::size_t k = 0; k < a.sampleCount(); ++k) {
    differ_ab += std::fabs(a.heights()[k] - b.heights()[k]) > 1.0f;
    differ_ac += std::fabs(a.heights()[k] - c.heights()[k]) > 1.0f;
  }
  EXPECT_GT(differ_ab, a.sampleCount() * 9 / 10);
  EXPECT_GT(differ_ac, a.sampleCount() * 9 / 10);
}

TEST(GeneratorTest, ThreadCountDoesNotChangeABit) {
  // 577 samples: the full-resolution erosion runs on 8×8 tiles and the coarse pass on 2×2, so the parallel
  // schedules really differ between the thread counts.
  GeneratorOptions o = smallOptions(577);
  o.threads = 1;
  const Heightfield one = generateOrFail(o);
  o.threads = 2;
  const Heightfield two = generateOrFail(o);
  o.threads = 5;
  const Heightfield five = generateOrFail(o);
  EXPECT_TRUE(sameBytes(one, two));
  EXPECT_TRUE(sameBytes(one, five));
}

TEST(GeneratorTest, SizesThatAreNotPowerOfTwoPlusOneWork) {
  for (int size : {17, 18, 100, 300}) {
    GeneratorOptions o = smallOptions(size);
    o.spacing_m = 25.0f;
    const Heightfield f = generateOrFail(o);
    ASSERT_EQ(f.width(), size);
    ASSERT_EQ(f.height(), size);
    EXPECT_EQ(f.spacing(), 25.0f);
    EXPECT_TRUE(std::all_of(f.heights().begin(), f.heights().end(), [](float h) { return std::isfinite(h); }))
        << "size " << size;
    EXPECT_GT(standardDeviation(f), 10.0) << "size " << size;
  }
}

TEST(GeneratorTest, HeightsAreFiniteAndSpanTheRequestedRange) {
  for (bool erosion : {false, true}) {
    GeneratorOptions o = smallOptions(513);
    o.erosion = erosion;
    o.heightRange_m = 2000.0f;
    const Heightfield f = generateOrFail(o);
    ASSERT_FALSE(f.empty());
    EXPECT_TRUE(
        std::all_of(f.heights().begin(), f.heights().end(), [](float h) { return std::isfinite(h); }));
    const auto [lo, hi] = std::minmax_element(f.heights().begin(), f.heights().end());
    EXPECT_EQ(f.minHeight(), *lo);  // updateRange() was called
    EXPECT_EQ(f.maxHeight(), *hi);
    EXPECT_GE(*lo, -0.05f * o.heightRange_m) << "erosion " << erosion;
    EXPECT_LE(*hi, 1.1f * o.heightRange_m) << "erosion " << erosion;
    EXPECT_GT(*hi - *lo, 0.8f * o.heightRange_m) << "erosion " << erosion;
    EXPECT_GT(standardDeviation(f), 0.1 * o.heightRange_m) << "erosion " << erosion;  // not flat
  }
}

TEST(GeneratorTest, ErosionCarves) {
  GeneratorOptions o = smallOptions(513);
  o.erosion = false;
  const Heightfield raw = generateOrFail(o);
  o.erosion = true;
  const Heightfield eroded = generateOrFail(o);
  ASSERT_EQ(raw.sampleCount(), eroded.sampleCount());

  // Droplets leave the map with sediment and die carrying some: material is lost, so the mean drops.
  EXPECT_LT(mean(eroded), mean(raw) - 1.0);
  // Peaks are worn down.
  EXPECT_LT(eroded.maxHeight(), raw.maxHeight());
  // Gullies bend the surface more than the noise did (about 15 % at this size).
  EXPECT_GT(roughness(eroded), 1.05 * roughness(raw));
  // It changes a lot of the map, but nowhere by more than a fraction of the relief.
  std::size_t changed = 0;
  float largest_change = 0.0f;
  for (std::size_t k = 0; k < raw.sampleCount(); ++k) {
    const float change = std::fabs(eroded.heights()[k] - raw.heights()[k]);
    changed += change > 0.5f;
    largest_change = std::max(largest_change, change);
  }
  EXPECT_GT(changed, raw.sampleCount() / 2);
  EXPECT_LT(largest_change, 0.5f * o.heightRange_m);
}

// Samples lower than all eight neighbours: water could not leave them.
std::size_t singlePits(const Heightfield& f) {
  std::size_t pits = 0;
  for (int j = 1; j + 1 < f.height(); ++j) {
    for (int i = 1; i + 1 < f.width(); ++i) {
      bool pit = true;
      for (int dj = -1; dj <= 1 && pit; ++dj) {
        for (int di = -1; di <= 1 && pit; ++di)
          pit = (di == 0 && dj == 0) || f.at(i + di, j + dj) > f.at(i, j);
      }
      pits += pit;
    }
  }
  return pits;
}

TEST(GeneratorTest, ErodedTerrainHasNoSingleSamplePits) {
  GeneratorOptions o = smallOptions(513);
  o.erosion = false;
  EXPECT_GT(singlePits(generateOrFail(o)), 100u);  // the raw noise has them (~300 at this size)
  o.erosion = true;
  EXPECT_EQ(singlePits(generateOrFail(o)), 0u);
}

TEST(GeneratorTest, InvalidOptionsGiveClearErrors) {
  const auto expectError = [](GeneratorOptions o, const std::string& names) {
    const Result<Heightfield> r = generateTerrain(o);
    ASSERT_FALSE(r.ok()) << names;
    EXPECT_NE(r.error().message.find(names), std::string::npos) << r.error().message;
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  GeneratorOptions o = smallOptions();
  for (int size : {-1, 0, 16, 16386}) {
    o.size = size;
    expectError(o, "size = " + std::to_string(size));
  }
  o = smallOptions();
  for (float spacing : {0.0f, -10.0f, nan, inf}) {
    o.spacing_m = spacing;
    expectError(o, "spacing_m");
  }
  o = smallOptions();
  for (float range : {0.0f, -1.0f, nan, inf}) {
    o.heightRange_m = range;
    expectError(o, "heightRange_m");
  }
  o = smallOptions();
  o.threads = -1;
  expectError(o, "threads");
}

}  // namespace
}  // namespace krajina
