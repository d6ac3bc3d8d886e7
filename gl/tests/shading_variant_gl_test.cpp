// The terrain's program variants (gl/src/terrain_shading.h): the program built for a frame's shading
// choices draws the picture the generic program draws, which reads every choice from the uniform blocks,
// for every choice; and the variants are built once each.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "gl_test_support.h"
#include "krajina/core/sun.h"

namespace krajina::gl {
namespace {

constexpr int kW = 160, kH = 90;

struct Case {
  std::string name;
  FrameSettings fs;
  std::string against = "default";  // an earlier case whose picture this one's choice changes
};

// South of the mesa, looking north down at it under a low western sun: near splatted ground on the flat
// plain (the top-plane pass) and the steep flanks (the side plane), the mesa's long shadow on the plain, the
// far field and the sky, all in one frame.
FrameSettings baseFrame() {
  FrameSettings fs;
  fs.camera.position_m = {640.0, 260.0, 1150.0};
  fs.camera.yaw_deg = 0.0;
  fs.camera.pitch_deg = -28.0;
  fs.width_px = kW;
  fs.height_px = kH;
  fs.sunDirection = directionFromAngles(255, 10);
  fs.fogDensity_per_m = 0.0;
  return fs;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  const FrameSettings base = baseFrame();
  out.push_back({"default", base});  // splat, per-pixel lighting, exact shadows, AO, physical sky
  for (std::size_t m = 0; m < kMaterialModeNames.size(); ++m)
    for (auto lighting : {TerrainLightingModel::PerPixel, TerrainLightingModel::LightMap}) {
      if (MaterialMode(m) == base.materials && lighting == base.lighting) continue;
      FrameSettings fs = base;
      fs.materials = MaterialMode(m);
      fs.lighting = lighting;
      out.push_back(
          {std::string(kMaterialModeNames[m]) + "-" + std::string(kLightingModelNames[int(lighting)]), fs});
    }
  auto with = [&](std::string name, auto change, std::string against = "default") {
    FrameSettings fs = base;
    change(fs);
    out.push_back({std::move(name), fs, std::move(against)});
  };
  with("shadows-off", [](FrameSettings& fs) { fs.terrainShadows = TerrainShadows::Off; });
  // The shadow map draws nearly the exact sweep's shadow: it differs from none.
  with(
      "shadow-map", [](FrameSettings& fs) { fs.terrainShadows = TerrainShadows::Map; }, "shadows-off");
  // An east–west sun: the sweep's map is transposed.
  with("east-sun", [](FrameSettings& fs) { fs.sunDirection = directionFromAngles(95, 10); });
  with("no-ao", [](FrameSettings& fs) { fs.ambientOcclusion = false; });
  with("fog", [](FrameSettings& fs) { fs.fogDensity_per_m = 1e-3; });
  with("no-aerial", [](FrameSettings& fs) { fs.sky.aerialPerspective = false; });
  with("gradient-sky", [](FrameSettings& fs) { fs.sky.model = SkyModel::Gradient; });
  with("thesis-sky", [](FrameSettings& fs) {
    fs.sky.model = SkyModel::Thesis2;
    fs.materials = MaterialMode::Texture;
  });
  return out;
}

// A case that brings a new sun (the first; east-sun) draws its variant in the sun's first frame, which reads
// the sweep's map from its own texture, and the generic program in the next, which reads it from the surface
// texture's channel (gl/terrain_lighting.h): the two paths are held equal there too.
TEST(ShadingVariantGLTest, EachVariantDrawsWhatTheGenericProgramDraws) {
  testing::context().debug().reset();
  testing::ReferenceScene scene{testing::mesa(), "cdlod"};
  ASSERT_TRUE(scene.ok());
  RenderTarget target{kW, kH};
  std::map<std::string, std::vector<std::uint8_t>> pictures;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    FrameSettings fs = c.fs;
    const DrawList list = scene.select(fs);
    const auto variant = testing::renderRgb(*scene.renderer, target, fs, list);
    fs.genericTerrainProgram = true;
    const auto generic = testing::renderRgb(*scene.renderer, target, fs, list);
    testing::saveForInspection("variant-" + c.name, variant, kW, kH);
    EXPECT_EQ(scene.renderer->terrainVariantError(), "");
    // The same picture: the compiler's folding may round a last bit differently, nothing more.
    EXPECT_LE(testing::channelsOff(variant, generic), int(variant.size()) / 1000);
    // Each case's choice shows in the picture, so a variant that ignored it would fail the line above.
    if (c.name != "default") {
      ASSERT_TRUE(pictures.count(c.against));
      EXPECT_GT(testing::channelsOff(variant, pictures[c.against]), int(variant.size()) / 100);
    }
    pictures[c.name] = variant;
  }
  // Built per choice, not one for all (the four modes alone need four).
  EXPECT_GE(scene.renderer->terrainVariants(), kMaterialModeNames.size());
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

// Another frame with the same choices builds nothing new; a changed choice builds its program once. (The
// first frame reads the new sun's map from its own texture and the second from the surface texture, where it
// is composed once the sun stands still (gl/terrain_lighting.h): two programs; from then on, the same.)
TEST(ShadingVariantGLTest, AVariantIsBuiltOnceAndKept) {
  testing::context().debug().reset();  // first: the scene's renderer needs the context
  testing::ReferenceScene scene{testing::mesa()};
  ASSERT_TRUE(scene.ok());
  RenderTarget target{kW, kH};
  FrameSettings fs = baseFrame();
  const DrawList list = scene.select(fs);
  testing::renderRgb(*scene.renderer, target, fs, list);
  testing::renderRgb(*scene.renderer, target, fs, list);
  const std::size_t first = scene.renderer->terrainVariants();
  EXPECT_GE(first, 1u);
  testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_EQ(scene.renderer->terrainVariants(), first);
  fs.materials = MaterialMode::Vertex;
  testing::renderRgb(*scene.renderer, target, fs, list);
  const std::size_t second = scene.renderer->terrainVariants();
  EXPECT_GT(second, first);
  fs.materials = MaterialMode::Splat;
  testing::renderRgb(*scene.renderer, target, fs, list);
  EXPECT_EQ(scene.renderer->terrainVariants(), second);
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
