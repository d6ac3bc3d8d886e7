// Holes (--nodata hole): a terrain whose hole mask marks a block is drawn by terrain.frag's KRAJINA_HOLES
// variant, which discards the pixels over it: the clear colour (a saturated magenta, as the sky would be)
// shows through the block, from above and from low over the ground (the near splat pass and its top-plane
// program), with the reference method and CDLOD; every other pixel is the frame drawn without holes; and
// without a mask nothing is discarded.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "gl_test_support.h"
#include "krajina/core/sun.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"

namespace krajina::gl {
namespace {

constexpr glm::vec3 kClear{4.0f, 0.0f, 4.0f};  // resolved to a saturated magenta: no terrain is that colour

bool magenta(const std::uint8_t* p) {
  return p[0] >= 245 && p[1] <= 10 && p[2] >= 245;  // the resolve dithers by a few codes
}

// The hills (257², 20 m) with a hole of samples [96, 160)² in the middle.
std::shared_ptr<const std::vector<std::uint8_t>> blockHole(const Heightfield& f) {
  auto mask = std::make_shared<std::vector<std::uint8_t>>(f.sampleCount(), 0);
  for (int j = 96; j < 160; ++j)
    for (int i = 96; i < 160; ++i) (*mask)[std::size_t(j) * std::size_t(f.width()) + std::size_t(i)] = 1;
  return mask;
}

// Straight down onto the hills' centre from `height_m`, unshadowed, no sky: the clear colour shows in a hole.
FrameSettings fromAbove(double height_m) {
  FrameSettings fs;
  fs.camera.position_m = {128 * 20.0, height_m, 128 * 20.0};
  fs.camera.pitch_deg = -89.0;
  fs.terrainShadows = TerrainShadows::Off;
  fs.ambientOcclusion = false;
  fs.drawSky = false;
  fs.clearColor = kClear;
  return fs;
}

TEST(HolesGLTest, TheBackgroundShowsThroughTheHoleOnlyWhereTheMaskSaysSo) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  const auto mask = blockHole(field);
  for (const char* method_name : {"reference", "cdlod"}) {
    auto made = makeLodMethod(method_name);
    ASSERT_TRUE(made) << made.error().message;
    std::unique_ptr<LodMethod> method = std::move(*made);
    ASSERT_TRUE(method->build(field, {}));
    RendererOptions plain;
    plain.ambientOcclusion = false;
    plain.materials.layerSize = 64;
    RendererOptions holed = plain;
    holed.materials.holes = mask;
    auto with = Renderer::create(field, *method, holed);
    ASSERT_TRUE(with) << with.error().message;
    auto without = Renderer::create(field, *method, plain);
    ASSERT_TRUE(without) << without.error().message;

    // From 3 km above the hole looking down; from 150 m above the ground 600 m south of its edge, looking
    // north at it (the near splat pass).
    const glm::dvec3 centre{128 * 20.0, 0.0, 128 * 20.0};
    struct Shot {
      glm::dvec3 eye;
      double yaw, pitch;
      int min_magenta;
    };
    const double ground_south = field.sampleBilinear(float(centre.x), float(centre.z + 1240.0));
    const Shot shots[] = {{centre + glm::dvec3(0.0, 3000.0, 0.0), 0.0, -89.0, 320 * 180 / 10},
                          {{centre.x, ground_south + 150.0, centre.z + 1240.0}, 0.0, -12.0, 320 * 180 / 50}};
    for (const Shot& shot : shots) {
      FrameSettings fs;
      fs.camera.position_m = shot.eye;
      fs.camera.yaw_deg = shot.yaw;
      fs.camera.pitch_deg = shot.pitch;
      fs.sunDirection = directionFromAngles(135, 35);
      fs.terrainShadows = TerrainShadows::Off;
      fs.ambientOcclusion = false;
      fs.drawSky = false;
      fs.clearColor = kClear;
      RenderTarget target(fs.width_px, fs.height_px);
      DrawList list;
      method->select(View::fromCamera(fs.camera, fs.width_px, fs.height_px), 1.0f, list);
      const auto holes = testing::renderRgb(**with, target, fs, list);
      const auto filled = testing::renderRgb(**without, target, fs, list);
      // The program variant with holes (terrain_shading.h) builds, and draws what the generic program does.
      EXPECT_EQ((*with)->terrainVariantError(), "") << method_name;
      EXPECT_GE((*with)->terrainVariants(), 1u) << method_name;
      fs.genericTerrainProgram = true;
      EXPECT_LE(testing::channelsOff(testing::renderRgb(**with, target, fs, list), holes),
                int(holes.size()) / 1000)
          << method_name << " pitch " << shot.pitch;
      fs.genericTerrainProgram = false;
      testing::saveForInspection(std::string("holes_") + method_name + (shot.pitch < -45 ? "_above" : "_low"),
                                 holes, fs.width_px, fs.height_px);
      // The pixels the hole opens: the background in the frame with holes, terrain in the one without.
      int opened = 0, differing = 0;
      glm::ivec2 lo(fs.width_px, fs.height_px), hi(-1);
      for (std::size_t p = 0; p < holes.size(); p += 3) {
        if (magenta(&holes[p]) && !magenta(&filled[p])) {
          ++opened;
          const glm::ivec2 xy(int(p / 3) % fs.width_px, int(p / 3) / fs.width_px);
          lo = glm::min(lo, xy), hi = glm::max(hi, xy);
          continue;
        }
        for (int k = 0; k < 3; ++k) differing += std::abs(int(holes[p + k]) - int(filled[p + k])) > 2;
      }
      EXPECT_GE(opened, shot.min_magenta) << method_name << " pitch " << shot.pitch;
      // Off the hole the frame is the same: the mask hides, it does not reshade (the heights are filled).
      EXPECT_EQ(differing, 0) << method_name << " pitch " << shot.pitch;
      if (shot.pitch < -45) {  // straight down onto the block: the opening is the square at the centre
        EXPECT_NEAR(0.5 * (lo.x + hi.x), 0.5 * fs.width_px, 3.0) << method_name;
        EXPECT_NEAR(0.5 * (lo.y + hi.y), 0.5 * fs.height_px, 3.0) << method_name;
        EXPECT_NEAR(double(hi.x - lo.x), double(hi.y - lo.y), 3.0) << method_name;
      }
    }
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// A map that also has sea: the water is not drawn over a hole either (sea.frag's KRAJINA_HOLES variant).
TEST(HolesGLTest, TheSeaDoesNotCoverAHole) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  Heightfield field = testing::hills();
  for (float& h : field.heights()) h -= 400.0f;  // the hole's block lies partly under the sea at 0 m
  field.updateRange();
  auto made = makeLodMethod("reference");
  ASSERT_TRUE(made);
  ASSERT_TRUE((*made)->build(field, {}));
  RendererOptions o;
  o.ambientOcclusion = false;
  o.materials.layerSize = 64;
  RendererOptions holed = o;
  holed.materials.holes = blockHole(field);
  auto with = Renderer::create(field, **made, holed);
  ASSERT_TRUE(with) << with.error().message;
  auto without = Renderer::create(field, **made, o);
  ASSERT_TRUE(without) << without.error().message;
  FrameSettings fs = fromAbove(2600.0);
  fs.seaLevel_m = 0.0;
  RenderTarget target(fs.width_px, fs.height_px);
  DrawList list;
  (*made)->select(View::fromCamera(fs.camera, fs.width_px, fs.height_px), 1.0f, list);
  const auto holes = testing::renderRgb(**with, target, fs, list);
  const auto filled = testing::renderRgb(**without, target, fs, list);
  testing::saveForInspection("holes_sea", holes, fs.width_px, fs.height_px);
  testing::saveForInspection("holes_sea_filled", filled, fs.width_px, fs.height_px);
  // The frame's centre lies in the hole: the background there, the sea or land without the mask.
  const std::size_t centre =
      (std::size_t(fs.height_px / 2) * std::size_t(fs.width_px) + std::size_t(fs.width_px / 2)) * 3;
  int opened = 0;
  for (int dy = -10; dy <= 10; ++dy)
    for (int dx = -10; dx <= 10; ++dx) {
      const std::size_t p = centre + (std::size_t(std::int64_t(dy) * fs.width_px + dx)) * 3;
      opened += magenta(&holes[p]) && !magenta(&filled[p]);
    }
  EXPECT_EQ(opened, 21 * 21);
  EXPECT_TRUE(std::find((*with)->lastPasses().begin(), (*with)->lastPasses().end(), "sea") !=
              (*with)->lastPasses().end());
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// A streamed window's mask (--tiles --nodata hole): Renderer::stageTerrain takes the next window's mask with
// its field and maps, so after the upload the holes are the new mask's, as a renderer made with it draws
// them; the old mask's block is terrain again. A renderer with holes refuses a window without a mask (and
// replaceTerrain, which has none), one without holes a window with a mask.
TEST(HolesGLTest, AStagedWindowBringsItsOwnMask) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  const Heightfield next = field;  // the "next window": the same heights, another mask
  auto mask = std::make_shared<std::vector<std::uint8_t>>(field.sampleCount(), 0);
  for (int j = 32; j < 96; ++j)
    for (int i = 160; i < 224; ++i)
      (*mask)[std::size_t(j) * std::size_t(field.width()) + std::size_t(i)] = 255;
  auto made = makeLodMethod("cdlod");
  ASSERT_TRUE(made);
  ASSERT_TRUE((*made)->build(field, {}));
  RendererOptions o;
  o.ambientOcclusion = false;
  o.materials.layerSize = 64;
  RendererOptions first = o, second = o;
  first.materials.holes = blockHole(field);
  second.materials.holes = mask;
  auto streamed = Renderer::create(field, **made, first);
  ASSERT_TRUE(streamed) << streamed.error().message;
  auto fresh = Renderer::create(next, **made, second);
  ASSERT_TRUE(fresh) << fresh.error().message;
  const FrameSettings fs = fromAbove(4000.0);
  RenderTarget target(fs.width_px, fs.height_px);
  DrawList list;
  (*made)->select(View::fromCamera(fs.camera, fs.width_px, fs.height_px), 1.0f, list);
  const auto before = testing::renderRgb(**streamed, target, fs, list);
  const auto maps = [&] {
    return std::pair((*streamed)->materials().splatMap(), (*streamed)->materials().colourMap());
  };

  auto [splat0, colour0] = maps();
  const Status no_mask = (*streamed)->stageTerrain(next, std::move(splat0), std::move(colour0), {});
  ASSERT_FALSE(no_mask);
  EXPECT_NE(no_mask.error().message.find("hole mask has 0 samples"), std::string::npos)
      << no_mask.error().message;
  auto [splat1, colour1] = maps();
  const Status replaced = (*streamed)->replaceTerrain(next, std::move(splat1), std::move(colour1));
  ASSERT_FALSE(replaced);
  EXPECT_NE(replaced.error().message.find("stageTerrain"), std::string::npos) << replaced.error().message;
  EXPECT_FALSE((*streamed)->staging());

  auto [splat, colour] = maps();
  ASSERT_TRUE((*streamed)->stageTerrain(next, std::move(splat), std::move(colour), {}, *mask));
  int slices = 0;
  while (!(*streamed)->uploadStaged(64 << 10)) ASSERT_LT(++slices, 1000);
  const auto after = testing::renderRgb(**streamed, target, fs, list);
  const auto reference = testing::renderRgb(**fresh, target, fs, list);
  testing::saveForInspection("holes_staged", after, fs.width_px, fs.height_px);
  int differing = 0, opened_before = 0, opened_after = 0;
  for (std::size_t p = 0; p < after.size(); p += 3) {
    opened_before += magenta(&before[p]);
    opened_after += magenta(&after[p]);
    for (int k = 0; k < 3; ++k) differing += std::abs(int(after[p + k]) - int(reference[p + k])) > 2;
  }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(opened_after, 320 * 180 / 20);
  EXPECT_GT(opened_before, 320 * 180 / 20);
  // The old block (the frame's centre) is terrain now.
  const std::size_t centre =
      (std::size_t(fs.height_px / 2) * std::size_t(fs.width_px) + std::size_t(fs.width_px / 2)) * 3;
  EXPECT_TRUE(magenta(&before[centre]));
  EXPECT_FALSE(magenta(&after[centre]));

  // Without holes, a mask is refused.
  auto plain = Renderer::create(field, **made, o);
  ASSERT_TRUE(plain) << plain.error().message;
  auto [splat2, colour2] = maps();
  const Status unexpected = (*plain)->stageTerrain(next, std::move(splat2), std::move(colour2), {}, *mask);
  ASSERT_FALSE(unexpected);
  EXPECT_NE(unexpected.error().message.find("created without holes"), std::string::npos)
      << unexpected.error().message;
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

TEST(HolesGLTest, AMaskOfAnotherSizeIsAnError) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  auto made = makeLodMethod("reference");
  ASSERT_TRUE(made);
  ASSERT_TRUE((*made)->build(field, {}));
  RendererOptions o;
  o.ambientOcclusion = false;
  o.materials.holes = std::make_shared<std::vector<std::uint8_t>>(100, 1);
  auto r = Renderer::create(field, **made, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("hole mask has 100 samples"), std::string::npos) << r.error().message;
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
