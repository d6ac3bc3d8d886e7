// Bakes per tile (core/tile_bakes.h) on the procedural world: the window's sky visibility assembled from
// tiles baked with a border equals a bake over a much larger field within a stated tolerance, and shows no
// step at tile seams; without the border it does not (the test's own check that it can fail); bad options.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "krajina/core/procedural_tiles.h"
#include "krajina/core/sky_visibility.h"
#include "krajina/core/tile_bakes.h"
#include "krajina/core/tile_cache.h"
#include "krajina/core/tile_window.h"

namespace krajina {
namespace {

constexpr std::uint64_t kSeed = 11;
constexpr int kSamples = 65;  // tiles of 64 intervals at 10 m
constexpr int kTiles = 4;     // a window of 4 × 4 tiles: 257² samples

std::shared_ptr<const TileSource> procedural(int samples, int border) {
  ProceduralTerrainOptions o;
  o.seed = kSeed;
  o.heightRange_m = 1500.0f;
  o.layout.samples = samples;
  o.layout.border = border;
  auto made = makeProceduralTileSource(o);
  EXPECT_TRUE(made) << made.error().message;
  return std::shared_ptr<const TileSource>(std::move(*made));
}

// The window of kTiles² tiles from tile (0, 0), its tiles baked with `border`.
WindowContents bakedWindow(int border) {
  auto baked = withSkyVisibility(procedural(kSamples, border), {border, 1, 16});
  EXPECT_TRUE(baked) << baked.error().message;
  TileCacheOptions co;
  co.capacityBytes = std::size_t(64) * (*baked)->layout().tileBytes();
  auto cache = TileCache::create(*baked, co);
  EXPECT_TRUE(cache);
  TileWindowOptions wo;
  wo.tiles = kTiles;
  wo.prefetch = 0;
  auto window = TileWindow::create(**cache, wo);
  EXPECT_TRUE(window);
  // The window from tile (0, 0): the camera in its centre tile.
  const double extent = (*baked)->layout().tileExtent_m(0);
  EXPECT_TRUE((*window)->fill({(kTiles / 2 + 0.5) * extent, (kTiles / 2 + 0.5) * extent}));
  WindowContents w = (*window)->current();
  EXPECT_EQ(w.first.x, 0);
  EXPECT_EQ(w.first.z, 0);
  return w;
}

// The reference: one bake over the window and 256 samples (2.6 km) of the world on every side, its window
// part (as the window's samples, row-major).
std::vector<float> referenceBake() {
  constexpr int kMargin = 256;
  const auto big = procedural(257, kMargin);  // tile (0, 0): global samples −256 .. 512
  auto tile = big->load({0, 0, 0});
  EXPECT_TRUE(tile);
  const int stride = tile->stride();
  Heightfield field(stride, stride, 10.0f, tile->heights);
  std::vector<float> sky(field.sampleCount());
  computeSkyVisibility(field, {16, 0}, sky);
  const int n = kTiles * (kSamples - 1) + 1;
  std::vector<float> out(std::size_t(n) * std::size_t(n));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      out[std::size_t(j) * std::size_t(n) + std::size_t(i)] =
          sky[std::size_t(j + kMargin) * std::size_t(stride) + std::size_t(i + kMargin)];
  return out;
}

struct Difference {
  double max = 0.0, mean = 0.0;
};
Difference difference(const std::vector<float>& a, const std::vector<float>& b) {
  Difference d;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double e = std::abs(double(a[k]) - double(b[k]));
    d.max = std::max(d.max, e);
    d.mean += e;
  }
  d.mean /= double(a.size());
  return d;
}

// The largest difference, over the samples next to the seams (a seam column or row and its neighbours),
// between the window's step across a seam and the reference's step there: a seam shows as a step the
// terrain does not have.
double seamStepError(const std::vector<float>& w, const std::vector<float>& ref, int n) {
  double worst = 0.0;
  const auto at = [n](const std::vector<float>& v, int i, int j) {
    return double(v[std::size_t(j) * std::size_t(n) + std::size_t(i)]);
  };
  for (int seam = kSamples - 1; seam < n - 1; seam += kSamples - 1) {
    for (int k = 0; k < n; ++k) {
      for (int d = -1; d <= 0; ++d) {
        const double step_x = at(w, seam + d + 1, k) - at(w, seam + d, k);
        const double ref_x = at(ref, seam + d + 1, k) - at(ref, seam + d, k);
        const double step_z = at(w, k, seam + d + 1) - at(w, k, seam + d);
        const double ref_z = at(ref, k, seam + d + 1) - at(ref, k, seam + d);
        worst = std::max({worst, std::abs(step_x - ref_x), std::abs(step_z - ref_z)});
      }
    }
  }
  return worst;
}

// With a 64-sample border (640 m, a tile's width) the window's sky visibility is the large bake's within
// 0.04 at most and 0.006 on average (measured 0.027 and 0.0039: this world's mountains, 1500 m of relief,
// have horizons further than 640 m beyond a tile, seen at low elevations, where cos² is near 1). Without a
// border, each tile alone, the horizons end at the tiles' edges: measured 0.068 and 0.0089, 2.3× the mean
// (the test's check that it can fail).
TEST(TileBakesTest, TheWindowsSkyVisibilityFromBorderedTilesIsTheLargeBakes) {
  const std::vector<float> ref = referenceBake();
  const WindowContents w = bakedWindow(64);
  ASSERT_TRUE(w.skyVisibility);
  ASSERT_EQ(w.skyVisibility->size(), ref.size());
  const Difference d = difference(*w.skyVisibility, ref);
  RecordProperty("max_difference", std::to_string(d.max));
  RecordProperty("mean_difference", std::to_string(d.mean));
  std::fprintf(stderr, "border 64: max %.5f mean %.6f\n", d.max, d.mean);
  EXPECT_LT(d.max, 0.04);
  EXPECT_LT(d.mean, 0.006);

  const WindowContents alone = bakedWindow(1);
  ASSERT_TRUE(alone.skyVisibility);
  const Difference a = difference(*alone.skyVisibility, ref);
  std::fprintf(stderr, "border 1: max %.5f mean %.6f\n", a.max, a.mean);
  EXPECT_GT(a.max, 0.05);
  EXPECT_GT(a.mean, 1.8 * d.mean);
}

// Across a seam the window's AO steps as the large bake's does, within 0.015 (measured 0.0093: the two
// tiles' patches end at different far horizons); the tiles baked alone show their seams (measured 0.044,
// held above 0.03). A sample on a seam, baked by both tiles, takes the same value from each within 0.015.
TEST(TileBakesTest, NoStepAtTileSeams) {
  const std::vector<float> ref = referenceBake();
  const int n = kTiles * (kSamples - 1) + 1;
  const WindowContents w = bakedWindow(64);
  ASSERT_TRUE(w.skyVisibility);
  const double bordered = seamStepError(*w.skyVisibility, ref, n);
  const WindowContents alone = bakedWindow(1);
  const double unbordered = seamStepError(*alone.skyVisibility, ref, n);
  std::fprintf(stderr, "seam step error: border 64 %.5f, border 1 %.5f\n", bordered, unbordered);
  EXPECT_LT(bordered, 0.015);
  EXPECT_GT(unbordered, 0.03);
  // A sample on a seam is baked by both tiles: they agree.
  const auto source = withSkyVisibility(procedural(kSamples, 64), {64, 1, 16});
  ASSERT_TRUE(source);
  auto west = (*source)->load({0, 0, 0}), east = (*source)->load({1, 0, 0});
  ASSERT_TRUE(west && east);
  double worst = 0.0;
  for (int j = 0; j < kSamples; ++j)
    worst = std::max(
        worst,
        std::abs(double(skyVisibilityValue(west->skyVisibility[std::size_t(j) * kSamples + kSamples - 1])) -
                 double(skyVisibilityValue(east->skyVisibility[std::size_t(j) * kSamples]))));
  std::fprintf(stderr, "a seam sample from either tile: %.5f apart at most\n", worst);
  EXPECT_LT(worst, 0.015);
}

// The served tiles: the kept border's heights are the inner tile's, the bytes include the bake, and the
// cache counts them.
TEST(TileBakesTest, TilesKeepTheirHeightsAndCountTheBake) {
  const auto inner = procedural(kSamples, 64);
  const auto plain = procedural(kSamples, 1);
  auto baked = withSkyVisibility(inner, {64, 1, 16});
  ASSERT_TRUE(baked);
  EXPECT_EQ((*baked)->layout().border, 1);
  EXPECT_TRUE((*baked)->layout().skyVisibility);
  EXPECT_EQ((*baked)->layout().tileBytes(),
            plain->layout().tileBytes() + std::size_t(kSamples) * kSamples * 2);
  auto a = (*baked)->load({-3, 2, 0});
  auto b = plain->load({-3, 2, 0});
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->heights, b->heights);
  EXPECT_EQ(a->bytes(), (*baked)->layout().tileBytes());
  EXPECT_EQ(a->minHeight, b->minHeight);
  for (std::uint16_t v : a->skyVisibility) ASSERT_LE(skyVisibilityValue(v), 1.0f);
}

TEST(TileBakesTest, BadOptionsAreRefused) {
  const auto inner = procedural(kSamples, 8);
  EXPECT_FALSE(withSkyVisibility(nullptr, {8, 1, 16}));
  auto wrong = withSkyVisibility(inner, {16, 1, 16});
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find("border of 8"), std::string::npos) << wrong.error().message;
  EXPECT_FALSE(withSkyVisibility(inner, {8, 9, 16}));
  EXPECT_FALSE(withSkyVisibility(inner, {8, -1, 16}));
  EXPECT_FALSE(withSkyVisibility(inner, {8, 1, 12}));
  auto once = withSkyVisibility(inner, {8, 8, 16});
  ASSERT_TRUE(once);
  EXPECT_FALSE(withSkyVisibility(*once, {8, 1, 16}));
}

}  // namespace
}  // namespace krajina
