#include <algorithm>

#include <gtest/gtest.h>

#include "gl_test_support.h"
#include "krajina/core/lod.h"
#include "krajina/core/sky_gradient.h"
#include "krajina/core/sun.h"
#include "krajina/core/views.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"
#include "krajina/gl/shaders.h"

namespace krajina::gl {
namespace {

struct Rgb {
  int r, g, b;
};
Rgb pixel(const std::vector<std::uint8_t>& img, int w, int x, int y) {
  const std::size_t k = (std::size_t(y) * w + x) * 3;
  return {img[k], img[k + 1], img[k + 2]};
}

TEST(ShaderGLTest, EmbeddedShadersResolveIncludesAndReportMissingOnes) {
  ASSERT_TRUE(testing::context().info().version.size() > 0);
  auto src = shaderSource("terrain.frag");
  ASSERT_TRUE(src.ok()) << src.error().message;
  EXPECT_EQ(src->find("\n#include"), std::string::npos);
  EXPECT_NE(src->find("skyColor"), std::string::npos);
  EXPECT_FALSE(shaderSource("nope.frag").ok());
  EXPECT_FALSE(buildProgram({"nope.vert"}).ok());
  // A program variant: the defines reach every stage after its #version line, so one that renames main
  // leaves the program without one.
  const std::string_view variant[] = {"KRAJINA_SPLAT_TOP_ONLY"};
  EXPECT_TRUE(buildProgram({"terrain_static.vert", "terrain.frag"}, variant).ok());
  const std::string_view breaking[] = {"main renamed"};
  EXPECT_FALSE(buildProgram({"sea.vert", "sea.frag"}, breaking).ok());
}

TEST(RenderGLTest, DefaultViewHasSkyAboveTheHorizonAndLitTerrainBelow) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  const Heightfield& field = scene.field;

  FrameSettings fs;
  fs.camera = defaultCamera(field);
  fs.width_px = 320;
  fs.height_px = 180;
  fs.sunDirection = directionFromAngles(135, 35);
  const DrawList list = scene.select(fs);
  ASSERT_GT(list.triangles, 0u);
  RenderTarget target(fs.width_px, fs.height_px);
  target.bind();
  const GpuTimings t = scene.renderer->render(fs, list, true);
  EXPECT_TRUE(t.valid);
  const auto img = target.readRgb();
  testing::saveForInspection("default_view", img, fs.width_px, fs.height_px);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);

  // Top rows: sky, blue dominant and bright. Bottom rows: terrain, not blue-dominant, lit (not black).
  int sky = 0, terrain = 0;
  for (int x = 0; x < fs.width_px; x += 4) {
    const Rgb top = pixel(img, fs.width_px, x, 2);
    if (top.b > top.r && top.b > 120) ++sky;
    const Rgb bottom = pixel(img, fs.width_px, x, fs.height_px - 3);
    if (bottom.b <= std::max(bottom.r, bottom.g) + 10 && bottom.r + bottom.g + bottom.b > 40) ++terrain;
  }
  EXPECT_EQ(sky, fs.width_px / 4);
  EXPECT_EQ(terrain, fs.width_px / 4);
  // Lit: the slopes are shaded (a spread of brightness), and the terrain is far brighter in daylight than
  // with the sun below the horizon (the same view at night).
  auto lower_third = [&](const std::vector<std::uint8_t>& image, int& lo, int& hi) {
    long sum = 0, n = 0;
    lo = 255 * 3, hi = 0;
    for (int y = fs.height_px * 2 / 3; y < fs.height_px; ++y)
      for (int x = 0; x < fs.width_px; ++x, ++n) {
        const Rgb p = pixel(image, fs.width_px, x, y);
        lo = std::min(lo, p.r + p.g + p.b);
        hi = std::max(hi, p.r + p.g + p.b);
        sum += p.r + p.g + p.b;
      }
    return double(sum) / double(n);
  };
  int lo = 0, hi = 0;
  const double day = lower_third(img, lo, hi);
  EXPECT_GT(hi - lo, 30);
  fs.sunDirection = directionFromAngles(135, -20);
  scene.renderer->render(fs, list, true);
  const auto night_img = target.readRgb();
  const double night = lower_third(night_img, lo, hi);
  EXPECT_GT(day, 1.8 * night);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

TEST(RenderGLTest, LookingStraightDownSeesOnlyTerrain) {
  // Looking straight down from just above the surface, every pixel must be terrain: no background shows
  // through.
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  const Heightfield& field = scene.field;
  FrameSettings fs;
  fs.camera.position_m = {2560.0, 0.0, 2560.0};
  fs.camera.position_m.y = field.sampleBilinear(2560.0f, 2560.0f) + 150.0;
  fs.camera.pitch_deg = -89.0;
  fs.sunDirection = directionFromAngles(180, 50);
  const DrawList list = scene.select(fs);
  RenderTarget target(fs.width_px, fs.height_px);
  const auto img = testing::renderRgb(*scene.renderer, target, fs, list);
  testing::saveForInspection("straight_down", img, fs.width_px, fs.height_px);
  int bluish = 0;
  for (int y = 0; y < fs.height_px; ++y)
    for (int x = 0; x < fs.width_px; ++x) {
      const Rgb p = pixel(img, fs.width_px, x, y);
      if (p.b > p.r + 20 && p.b > p.g) ++bluish;
    }
  EXPECT_EQ(bluish, 0);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// The baked sky visibility darkens the sky light where the terrain hides the sky: with the sun under the
// horizon (sky light only) the terrain is darker with ambient occlusion, most of all in the valleys, but not
// black.
TEST(RenderGLTest, AmbientOcclusionDarkensTheSkyLightInValleys) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  FrameSettings fs;
  fs.camera.position_m = {2560.0, 2600.0, 2560.0};
  fs.camera.pitch_deg = -89.0;
  fs.sunDirection = directionFromAngles(180, -2);
  fs.sky.model = SkyModel::Gradient;  // a fixed exposure and a sky light that does not vanish at dusk
  fs.sky.exposure = 6.0;              // dusk's sky light into the tone curve's middle
  fs.fogDensity_per_m = 0.0;
  const DrawList list = scene.select(fs);
  RenderTarget target(fs.width_px, fs.height_px);
  auto brightness = [&](bool ao) {
    fs.ambientOcclusion = ao;
    const auto img = testing::renderRgb(*scene.renderer, target, fs, list);
    testing::saveForInspection(ao ? "ao_on" : "ao_off", img, fs.width_px, fs.height_px);
    std::vector<int> v;
    for (int y = 0; y < fs.height_px; ++y)
      for (int x = 0; x < fs.width_px; ++x) {
        const Rgb p = pixel(img, fs.width_px, x, y);
        v.push_back(p.r + p.g + p.b);
      }
    return v;
  };
  const std::vector<int> on = brightness(true), off = brightness(false);
  long sum_on = 0, sum_off = 0, darker = 0;
  for (std::size_t k = 0; k < on.size(); ++k) {
    sum_on += on[k], sum_off += off[k];
    ASSERT_LE(on[k], off[k] + 3) << "occlusion never brightens";
    if (on[k] < off[k] - 6) ++darker;
  }
  EXPECT_LT(sum_on, sum_off);
  EXPECT_GT(sum_on, sum_off / 3);
  EXPECT_GT(darker, long(on.size()) / 20);  // the valleys, a good part of the image
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
