// A ridge at low sun shades the valley behind it (issue 4): flat ground north of an east-west ridge, with the
// sun low in the south, is clearly darker than the same flat ground south of it; with terrain shadows off,
// both sides are lit alike.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "gl_test_support.h"
#include "krajina/core/lod.h"
#include "krajina/core/sun.h"
#include "krajina/core/views.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"

namespace krajina::gl {
namespace {

// 1.28 km square, flat at 0 with a 150 m ridge along z = 640 m.
Heightfield ridgeField() {
  const int n = 129;
  Heightfield field(n, n, 10.0f);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float dz = float(j - 64) / 4.0f;
      field.at(i, j) = 150.0f * std::exp(-dz * dz);
    }
  field.updateRange();
  return field;
}

TEST(ShadowGLTest, RidgeShadesTheValleyBehindItAtLowSun) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(ridgeField());
  ASSERT_TRUE(scene.ok());

  FrameSettings fs;
  fs.camera.position_m = {640.0, 1500.0, 640.0};
  fs.camera.pitch_deg = -89.0;  // looking down, north at the top of the image
  fs.width_px = 160;
  fs.height_px = 160;
  fs.fogDensity_per_m = 0.0;
  fs.sunDirection = directionFromAngles(180.0, 12.0);  // low in the south
  fs.sky.model = SkyModel::Gradient;                   // whose sun colour can be overridden:
  fs.sunColor = glm::vec3(3.0f);  // strong direct light, so its absence in the shadow is plain to measure
  const DrawList list = scene.select(fs);
  RenderTarget target(fs.width_px, fs.height_px);

  // Mean brightness of a band of flat ground: north of the ridge (image rows ~20%) and south (~80%).
  std::vector<std::uint8_t> exact_img, map_img;
  auto bands = [&](TerrainShadows shadows) {
    fs.terrainShadows = shadows;
    const auto img = testing::renderRgb(*scene.renderer, target, fs, list);
    testing::saveForInspection(shadows == TerrainShadows::Map     ? "ridge_shadow_map"
                               : shadows == TerrainShadows::Exact ? "ridge_shadows"
                                                                  : "ridge_no_shadows",
                               img, fs.width_px, fs.height_px);
    if (shadows == TerrainShadows::Map) map_img = img;
    if (shadows == TerrainShadows::Exact) exact_img = img;
    auto mean = [&](int y0, int y1) {
      double sum = 0;
      int count = 0;
      for (int y = y0; y < y1; ++y)
        for (int x = 40; x < 120; ++x, ++count) {
          const std::size_t k = (std::size_t(y) * fs.width_px + x) * 3;
          sum += img[k] + img[k + 1] + img[k + 2];
        }
      return sum / count;
    };
    // The ridge's shadow at 12° reaches 150 m / tan 12° ≈ 700 m north of its crest (z = 640 m); the northern
    // band, rows 25..35 % (z ≈ 320..450 m), lies inside it; the southern band is open to the sun.
    return std::pair(mean(fs.height_px * 25 / 100, fs.height_px * 35 / 100),
                     mean(fs.height_px * 70 / 100, fs.height_px * 80 / 100));
  };
  const auto [north_lit, south_lit] = bands(TerrainShadows::Off);
  const auto [north_shadowed, south_sunny] = bands(TerrainShadows::Exact);
  EXPECT_NEAR(north_lit / south_lit, 1.0, 0.1);     // flat ground both sides, same light without shadows
  EXPECT_NEAR(south_sunny / south_lit, 1.0, 0.03);  // the sunny side is untouched by shadowing
  EXPECT_LT(north_shadowed, 0.75 * north_lit);      // the valley behind the ridge is in its shadow
  // Off again, then exact again the viewer's way (not waiting): off lights the valley without dropping the
  // map, which is back in the very next frame for the unchanged sun.
  const auto [north_off, south_off] = bands(TerrainShadows::Off);
  EXPECT_NEAR(north_off / north_lit, 1.0, 0.02);
  EXPECT_NEAR(south_off / south_lit, 1.0, 0.02);
  fs.waitForShadows = false;
  const auto [north_back, south_back] = bands(TerrainShadows::Exact);
  fs.waitForShadows = true;
  EXPECT_NEAR(north_back / north_shadowed, 1.0, 0.02);
  EXPECT_NEAR(south_back / south_sunny, 1.0, 0.02);

  // The GPU's shadow map against the exact CPU sweep: the same bands, and nearly every pixel alike (they
  // differ within a few texels of the shadow's edge: PCF's and the soft sun's penumbrae are not the same).
  const auto [north_map, south_map] = bands(TerrainShadows::Map);
  EXPECT_NEAR(north_map / north_shadowed, 1.0, 0.15);
  EXPECT_NEAR(south_map / south_sunny, 1.0, 0.03);
  std::size_t alike = 0;
  for (std::size_t k = 0; k < exact_img.size(); k += 3) {
    const int a = exact_img[k] + exact_img[k + 1] + exact_img[k + 2];
    const int b = map_img[k] + map_img[k + 1] + map_img[k + 2];
    if (std::abs(a - b) <= 24) ++alike;
  }
  EXPECT_GT(double(alike) / double(exact_img.size() / 3), 0.95);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// The viewer's way: waitForShadows = false never waits for the sweep; frame after frame the newest finished
// map is shown, so the image settles on what a waiting render shows for the new sun.
TEST(ShadowGLTest, ShadowsRelitOffTheRenderThreadSettleOnTheNewSun) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(ridgeField());
  ASSERT_TRUE(scene.ok());
  FrameSettings fs;
  fs.camera.position_m = {640.0, 1500.0, 640.0};
  fs.camera.pitch_deg = -89.0;
  fs.width_px = fs.height_px = 96;
  fs.fogDensity_per_m = 0.0;
  const DrawList list = scene.select(fs);
  RenderTarget target(fs.width_px, fs.height_px);
  auto frame = [&](double azimuth, bool wait) {
    fs.sunDirection = directionFromAngles(azimuth, 12.0);
    fs.waitForShadows = wait;
    return testing::renderRgb(*scene.renderer, target, fs, list);
  };
  const auto north_sun = frame(0.0, true);  // the reference for the new sun
  const auto south_sun = frame(180.0, true);
  ASSERT_NE(north_sun, south_sun);
  bool settled = false;
  for (int k = 0; k < 400 && !settled; ++k) {
    settled = frame(0.0, false) == north_sun;
    if (!settled) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(settled);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// Found in review: the shadow map shadowed fully lit terrain (acne) where the caster's triangulation or a
// coarser LOD mesh differed from the drawn surface. With the sun overhead nothing is in shadow: the map must
// darken no pixel against shadows off, for the full grid and for a simplified mesh.
TEST(ShadowGLTest, ShadowMapHasNoAcneUnderAnOverheadSun) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  for (const char* name : {"reference", "geomipmap"}) {
    SCOPED_TRACE(name);
    auto method = makeLodMethod(name);
    ASSERT_TRUE(method.ok());
    ASSERT_TRUE((*method)->build(field, {}).ok());
    auto renderer = Renderer::create(field, **method);
    ASSERT_TRUE(renderer.ok()) << renderer.error().message;
    FrameSettings fs;
    fs.camera = defaultCamera(field);
    fs.width_px = 320;
    fs.height_px = 180;
    fs.fogDensity_per_m = 0.0;
    fs.sky.model = SkyModel::Gradient;
    fs.sunDirection = directionFromAngles(0.0, 90.0);
    DrawList list;
    (*method)->select(View::fromCamera(fs.camera, fs.width_px, fs.height_px), 2.0f, list);
    RenderTarget target(fs.width_px, fs.height_px);
    auto frame = [&](TerrainShadows shadows) {
      fs.terrainShadows = shadows;
      return testing::renderRgb(**renderer, target, fs, list);
    };
    const auto off = frame(TerrainShadows::Off), mapped = frame(TerrainShadows::Map);
    int darker = 0;
    for (std::size_t k = 0; k < off.size(); k += 3)
      darker += int(off[k]) + off[k + 1] + off[k + 2] - (int(mapped[k]) + mapped[k + 1] + mapped[k + 2]) > 12;
    EXPECT_LE(darker, int(off.size() / 3) / 1000);
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// East–west suns come from the relighter transposed (core/relight.h) and are sampled with swapped
// coordinates: on a square and on an oblong terrain with a north–south ridge and the sun low in the east, the
// exact sweep's shadows lie where the GPU shadow map's do (an independent method), west of the ridge.
TEST(ShadowGLTest, EastWestSunShadowsLandWhereTheShadowMapPutsThem) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  for (const auto& [w, h] : {std::pair(129, 129), std::pair(161, 97)}) {
    SCOPED_TRACE(::testing::Message() << w << "x" << h);
    Heightfield field(w, h, 10.0f);  // flat with a 150 m ridge along x = 800 m
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const float dx = float(i - 80) / 4.0f;
        field.at(i, j) = 150.0f * std::exp(-dx * dx);
      }
    field.updateRange();
    testing::ReferenceScene scene(std::move(field));
    ASSERT_TRUE(scene.ok());
    FrameSettings fs;
    fs.camera.position_m = {0.5 * (w - 1) * 10.0, 2500.0, 0.5 * (h - 1) * 10.0};
    fs.camera.pitch_deg = -89.0;
    fs.width_px = fs.height_px = 96;
    fs.fogDensity_per_m = 0.0;
    fs.sky.model = SkyModel::Gradient;
    fs.sunColor = glm::vec3(3.0f);
    fs.sunDirection = directionFromAngles(95.0, 10.0);  // low in the east, x-dominant
    const DrawList list = scene.select(fs);
    RenderTarget target(fs.width_px, fs.height_px);
    auto frame = [&](TerrainShadows shadows) {
      fs.terrainShadows = shadows;
      return testing::renderRgb(*scene.renderer, target, fs, list);
    };
    const auto exact = frame(TerrainShadows::Exact), mapped = frame(TerrainShadows::Map);
    // Dark: under half the brightness of the sunlit ground (the 90th percentile), whatever its colour.
    std::vector<int> sums;
    for (std::size_t k = 0; k < exact.size(); k += 3) sums.push_back(exact[k] + exact[k + 1] + exact[k + 2]);
    std::vector<int> sorted = sums;
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() * 9 / 10), sorted.end());
    const int lit = sorted[sorted.size() * 9 / 10];
    std::size_t alike = 0, dark = 0;
    for (std::size_t k = 0; k < exact.size(); k += 3) {
      const int a = sums[k / 3], b = mapped[k] + mapped[k + 1] + mapped[k + 2];
      alike += std::abs(a - b) <= 24;
      dark += 2 * a < lit;
    }
    EXPECT_GT(double(alike) / double(exact.size() / 3), 0.95);
    EXPECT_GT(dark, exact.size() / 3 / 20) << "the ridge's shadow must cover a good part of the view";
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
