#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "krajina/core/slope_bounds.h"

namespace krajina {
namespace {

// The shader's normal y at world (x, z): central differences of the bilinear heights a sample either side.
float shaderNormalY(const Heightfield& f, float x_m, float z_m) {
  const float s = f.spacing();
  const float dx = f.sampleBilinear(x_m + s, z_m) - f.sampleBilinear(x_m - s, z_m);
  const float dz = f.sampleBilinear(x_m, z_m + s) - f.sampleBilinear(x_m, z_m - s);
  return 2.0f * s / std::sqrt(dx * dx + 4.0f * s * s + dz * dz);
}

TEST(SlopeBoundsTest, AnInclinedPlaneHasItsOwnSlopeAndAFlatOneNone) {
  // z rises 1 m per metre east of x = 300 m (45°), flat west of it; 10 m spacing.
  Heightfield f(129, 65, 10.0f);
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) f.at(i, j) = std::max(0.0f, float(i - 30) * 10.0f);
  const SlopeBounds b(f);
  // Up to 60 m short of the slope's first sample (i = 29's difference is still 0): no slope at all.
  EXPECT_FLOAT_EQ(b.minNormalY({0.0f, 0.0f}, {200.0f, 200.0f}), 1.0f);
  EXPECT_FLOAT_EQ(b.minNormalY({0.0f, 300.0f}, {100.0f, 320.0f}), 1.0f);
  EXPECT_NEAR(b.minNormalY({600.0f, 100.0f}, {900.0f, 300.0f}), std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(b.minNormalY({0.0f, 0.0f}, {1280.0f, 640.0f}), std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(shadingNormalY(f, 60, 10), std::sqrt(0.5f), 1e-6f);
  // Not finite: the whole map.
  EXPECT_NEAR(b.minNormalY({NAN, 0.0f}, {10.0f, 10.0f}), std::sqrt(0.5f), 1e-6f);
}

TEST(SlopeBoundsTest, NoPointInARectangleIsSteeperThanItsBound) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> height(0.0f, 40.0f);
  Heightfield f(97, 75, 5.0f);  // sizes not multiples of the cell
  for (float& h : f.heights()) h = height(rng);
  const SlopeBounds b(f);
  std::uniform_real_distribution<float> x(-20.0f, f.extentX() + 20.0f), z(-20.0f, f.extentZ() + 20.0f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int trial = 0; trial < 300; ++trial) {
    const glm::vec2 a{x(rng), z(rng)};
    const glm::vec2 c = a + glm::vec2(unit(rng), unit(rng)) * (trial % 3 == 0 ? 200.0f : 30.0f);
    const float bound = b.minNormalY(a, c);
    float least = 1.0f;
    for (int k = 0; k < 400; ++k) {
      const float px = std::clamp(a.x + unit(rng) * (c.x - a.x), 0.0f, f.extentX());
      const float pz = std::clamp(a.y + unit(rng) * (c.y - a.y), 0.0f, f.extentZ());
      least = std::min(least, shaderNormalY(f, px, pz));
    }
    ASSERT_LE(bound, least + 1e-5f) << "rectangle " << a.x << "," << a.y << " – " << c.x << "," << c.y;
    EXPECT_GT(bound, 0.0f);
  }
}

// Single spikes on and beside cell edges (multiples of the 8-sample cell ± 1): every rectangle that reaches a
// point whose normal the spike tilts is bounded by it, checked against the shader's normal at the samples and
// between them; a rectangle two cells away from every spike stays flat.
TEST(SlopeBoundsTest, SpikesAtCellEdgesAreSeenByEveryRectangleThatReachesThem) {
  Heightfield f(65, 65, 10.0f);
  for (const auto& [i, j] : std::vector<std::pair<int, int>>{{16, 16}, {31, 40}, {47, 23}, {8, 57}})
    f.at(i, j) = 50.0f;
  const SlopeBounds b(f);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> at(0.0f, 640.0f), size(0.0f, 60.0f);
  for (int trial = 0; trial < 2000; ++trial) {
    const glm::vec2 lo{at(rng), at(rng)};
    const glm::vec2 hi = lo + glm::vec2(size(rng), size(rng));
    const float bound = b.minNormalY(lo, hi);
    for (float x = lo.x; x <= std::min(hi.x, f.extentX()); x += 2.5f)
      for (float z = lo.y; z <= std::min(hi.y, f.extentZ()); z += 2.5f)
        ASSERT_LE(bound, shaderNormalY(f, x, z) + 1e-5f) << x << "," << z;
  }
  EXPECT_FLOAT_EQ(b.minNormalY({400.0f, 500.0f}, {560.0f, 620.0f}), 1.0f);
}

TEST(SlopeBoundsTest, ItsPyramidIsSmall) {
  Heightfield f(1025, 1025, 10.0f);
  const SlopeBounds b(f);
  EXPECT_LT(b.bytes(), std::size_t(100 * 1024));
  EXPECT_FLOAT_EQ(b.minNormalY({0.0f, 0.0f}, {10240.0f, 10240.0f}), 1.0f);
}

}  // namespace
}  // namespace krajina
