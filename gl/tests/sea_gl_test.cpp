// The sea surface pass (gl/sea.h): on a map that slopes from 200 m below sea level (west) to 200 m above
// (east), the pixels of points below the sea level show water (blue, and not what the same frame without the
// sea shows there), the pixels of points above it are untouched, and the pass runs only when some terrain
// lies below the level.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <glm/mat4x4.hpp>

#include "gl_test_support.h"
#include "krajina/core/sun.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"

namespace krajina::gl {
namespace {

Heightfield coastalSlope() {
  const int n = 129;
  Heightfield f(n, n, 40.0f);  // 5.1 km
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      f.at(i, j) = -200.0f + 400.0f * float(i) / float(n - 1) + 20.0f * std::sin(float(j) * 0.3f);
  f.updateRange();
  return f;
}

struct Pixel {
  int x, y;
};

// Where a world point lands in the frame (top row 0); nothing if behind the camera or outside.
std::optional<Pixel> project(const FrameSettings& fs, glm::dvec3 world) {
  const glm::mat4 vp = fs.camera.viewProjectionRelative(float(fs.width_px) / float(fs.height_px));
  const glm::vec4 clip = vp * glm::vec4(glm::vec3(world - fs.camera.position_m), 1.0f);
  if (clip.w <= 0.0f) return std::nullopt;
  const float u = 0.5f * (clip.x / clip.w + 1.0f), v = 0.5f * (clip.y / clip.w + 1.0f);
  const int x = int(u * float(fs.width_px)), y = int((1.0f - v) * float(fs.height_px));
  if (x < 1 || y < 1 || x >= fs.width_px - 1 || y >= fs.height_px - 1) return std::nullopt;
  return Pixel{x, y};
}

TEST(SeaGLTest, PixelsBelowSeaLevelShowWaterAndTheRestIsUntouched) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(coastalSlope());
  ASSERT_TRUE(scene.ok());
  const Heightfield& field = scene.field;
  FrameSettings fs;
  fs.camera.position_m = {0.5 * field.extentX(), 2500.0, 1.05 * field.extentZ()};
  fs.camera.pitch_deg = -35.0;
  fs.sunDirection = directionFromAngles(135, 35);
  fs.seaLevel_m = 0.0;
  RenderTarget target(fs.width_px, fs.height_px);
  const auto with_sea = testing::renderRgb(*scene.renderer, target, fs, scene.select(fs));
  const auto& passes = scene.renderer->lastPasses();
  EXPECT_NE(std::find(passes.begin(), passes.end(), "sea"), passes.end());
  testing::saveForInspection("sea", with_sea, fs.width_px, fs.height_px);
  FrameSettings dry = fs;
  dry.seaLevel_m.reset();
  const auto without = testing::renderRgb(*scene.renderer, target, dry, scene.select(dry));
  EXPECT_EQ(std::find(scene.renderer->lastPasses().begin(), scene.renderer->lastPasses().end(), "sea"),
            scene.renderer->lastPasses().end());
  EXPECT_EQ(ctx.debug().errorCount(), 0u);

  int wet = 0, water = 0, dry_points = 0, untouched = 0;
  for (int j = 8; j < field.height() - 8; j += 6) {
    for (int i = 4; i < field.width() - 4; i += 4) {
      const float h = field.at(i, j);
      if (std::abs(h) < 40.0f) continue;  // near the coastline a pixel may hold both
      const glm::dvec3 p(double(i) * field.spacing(), h, double(j) * field.spacing());
      const auto px = project(fs, p);
      if (!px) continue;
      const std::size_t k = (std::size_t(px->y) * std::size_t(fs.width_px) + std::size_t(px->x)) * 3;
      const int r = with_sea[k], g = with_sea[k + 1], b = with_sea[k + 2];
      const bool changed = r != without[k] || g != without[k + 1] || b != without[k + 2];
      if (h < 0.0f) {
        ++wet;
        water += (b > r + 10 && changed) ? 1 : 0;  // water: blue over red, and not the land drawn there
      } else {
        ++dry_points;
        untouched += changed ? 0 : 1;
      }
    }
  }
  ASSERT_GT(wet, 50);
  ASSERT_GT(dry_points, 50);
  EXPECT_EQ(water, wet);
  EXPECT_EQ(untouched, dry_points);
}

// The sea draws with a program variant of the frame's sky model, aerial perspective and fog (sea.h), as the
// terrain does: each variant's picture is the generic program's, and each choice changes the water.
TEST(SeaGLTest, EachVariantDrawsWhatTheGenericProgramDraws) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(coastalSlope());
  ASSERT_TRUE(scene.ok());
  FrameSettings base;
  base.width_px = 160;
  base.height_px = 90;
  base.camera.position_m = {0.2 * scene.field.extentX(), 900.0, 1.05 * scene.field.extentZ()};
  base.camera.pitch_deg = -20.0;
  base.sunDirection = directionFromAngles(200, 25);
  base.seaLevel_m = 0.0;
  base.fogDensity_per_m = 0.0;
  base.materials = MaterialMode::Texture;
  std::vector<std::pair<std::string, FrameSettings>> cases{{"physical", base}};
  auto with = [&](std::string name, auto change) {
    FrameSettings fs = base;
    change(fs);
    cases.emplace_back(std::move(name), fs);
  };
  with("fog", [](FrameSettings& fs) { fs.fogDensity_per_m = 4e-4; });
  with("no-aerial", [](FrameSettings& fs) { fs.sky.aerialPerspective = false; });
  with("gradient-sky", [](FrameSettings& fs) { fs.sky.model = SkyModel::Gradient; });
  with("thesis-sky", [](FrameSettings& fs) { fs.sky.model = SkyModel::Thesis2; });
  RenderTarget target(base.width_px, base.height_px);
  std::vector<std::uint8_t> first;
  const std::size_t before = scene.renderer->seaVariants();
  for (const auto& [name, fs] : cases) {
    const auto variant = testing::renderRgb(*scene.renderer, target, fs, scene.select(fs));
    FrameSettings generic = fs;
    generic.genericTerrainProgram = true;
    const auto reference = testing::renderRgb(*scene.renderer, target, generic, scene.select(generic));
    testing::saveForInspection("sea-variant-" + name, variant, fs.width_px, fs.height_px);
    EXPECT_LE(testing::channelsOff(variant, reference), int(variant.size() / 1000)) << name;
    if (first.empty())
      first = variant;
    else  // the choice shows: more than 1 % of the channels differ from the first case's
      EXPECT_GT(testing::channelsOff(variant, first), int(variant.size() / 100)) << name;
  }
  // One variant per case (the gradient and thesis skies have no aerial perspective to fix), built once.
  EXPECT_EQ(scene.renderer->seaVariants() - before, cases.size());
  testing::renderRgb(*scene.renderer, target, base, scene.select(base));
  EXPECT_EQ(scene.renderer->seaVariants() - before, cases.size());
  EXPECT_EQ(scene.renderer->seaVariantError(), "");  // built, not fallen back to the generic program
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

TEST(SeaGLTest, NoPassWhenTheWholeMapIsAboveTheSeaLevel) {
  testing::context();
  testing::ReferenceScene scene(testing::hills());  // 100–700 m
  ASSERT_TRUE(scene.ok());
  FrameSettings fs;
  fs.camera.position_m = {2560.0, 1500.0, 5500.0};
  fs.camera.pitch_deg = -25.0;
  fs.seaLevel_m = 0.0;
  RenderTarget target(fs.width_px, fs.height_px);
  testing::renderRgb(*scene.renderer, target, fs, scene.select(fs));
  const auto& passes = scene.renderer->lastPasses();
  EXPECT_EQ(std::find(passes.begin(), passes.end(), "sea"), passes.end());
  fs.seaLevel_m = 400.0;  // raised: the valleys flood
  testing::renderRgb(*scene.renderer, target, fs, scene.select(fs));
  EXPECT_NE(std::find(scene.renderer->lastPasses().begin(), scene.renderer->lastPasses().end(), "sea"),
            scene.renderer->lastPasses().end());
}

}  // namespace
}  // namespace krajina::gl
