// The far field on the GPU (gl/far_field.h, core/far_field.h): the procedural world's fine window (6 tiles of
// 1.28 km) and a coarse window at level 2 (4 tiles of 5.12 km) drawn beyond it. From altitude the frame shows
// terrain where there was only the clear colour beyond the fine window's edge; in no column of the frame does
// the clear colour (a saturated magenta) show below terrain, from altitude and from near the ground looking
// at the fine window's edge (a crack or gap at the fine/coarse boundary would); no GL errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "gl_test_support.h"
#include "krajina/core/far_field.h"
#include "krajina/core/materials.h"
#include "krajina/core/procedural_tiles.h"
#include "krajina/core/sun.h"
#include "krajina/core/tile_window.h"
#include "krajina/gl/far_field.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"

namespace krajina::gl {
namespace {

constexpr glm::vec3 kClear{4.0f, 0.0f, 4.0f};  // resolved to a saturated magenta: no terrain is that colour

bool magenta(const std::uint8_t* p) {
  return p[0] > 250 && p[1] < 5 && p[2] > 250;
}

std::shared_ptr<void> buildCdlod(const WindowContents& w) {
  auto method = std::make_shared<CdlodLod>();
  EXPECT_TRUE(method->build(*w.field, {}));
  return method;
}

TerrainMaterialsOptions materialsAt(glm::dvec2 origin_m) {
  TerrainMaterialsOptions o;
  o.worldOrigin_m = origin_m;
  o.rules = rulesForRelief(0.0f, 1200.0f);
  o.layerSize = 64;
  return o;
}

struct Window {
  std::unique_ptr<TileCache> cache;
  std::unique_ptr<TileWindow> window;
  const WindowContents& current() const { return window->current(); }
  CdlodLod& method() const { return *std::static_pointer_cast<CdlodLod>(current().prepared); }
};

Window makeWindow(const std::shared_ptr<const TileSource>& source, int tiles, int level, glm::dvec2 at) {
  Window w;
  TileCacheOptions co;
  co.capacityBytes = 64u << 20;
  co.threads = 2;
  auto cache = TileCache::create(source, co);
  EXPECT_TRUE(cache) << cache.error().message;
  w.cache = std::move(*cache);
  TileWindowOptions wo;
  wo.tiles = tiles;
  wo.prefetch = 1;
  wo.level = level;
  auto window = TileWindow::create(
      *w.cache, wo, [](const WindowContents& c) -> Result<std::shared_ptr<void>> { return buildCdlod(c); });
  EXPECT_TRUE(window) << window.error().message;
  w.window = std::move(*window);
  EXPECT_TRUE(w.window->fill(at));
  return w;
}

struct Shot {
  std::vector<std::uint8_t> rgb;
  double terrain = 0.0;  // fraction of the frame that is not the clear colour
  int holes = 0;         // clear-colour pixels below a terrain pixel of their column
};

Shot measure(std::vector<std::uint8_t> rgb, int w, int h) {
  Shot s;
  int covered = 0;
  for (int x = 0; x < w; ++x) {
    bool below_terrain = false;
    for (int y = 0; y < h; ++y) {
      const bool sky = magenta(&rgb[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3]);
      covered += !sky;
      if (!sky) below_terrain = true;
      if (sky && below_terrain) ++s.holes;
    }
  }
  s.terrain = double(covered) / double(w * h);
  s.rgb = std::move(rgb);
  return s;
}

TEST(FarFieldGLTest, TerrainBeyondTheFineWindowWithoutAHoleAtItsEdge) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  ProceduralTerrainOptions po;
  po.seed = 3;
  po.layout.samples = 65;
  po.layout.spacing_m = 20.0f;  // 1.28 km tiles
  po.layout.levels = 3;
  auto made = makeProceduralTileSource(po);
  ASSERT_TRUE(made) << made.error().message;
  const std::shared_ptr<const TileSource> source(std::move(*made));
  const glm::dvec2 start{300.0, 500.0};
  Window fine = makeWindow(source, 6, 0, start);    // 7.7 km
  Window coarse = makeWindow(source, 4, 2, start);  // 20.5 km
  const WindowContents& f = fine.current();
  const WindowContents& c = coarse.current();

  auto renderer = Renderer::create(*f.field, fine.method(), [&] {
    RendererOptions o;
    o.ambientOcclusion = false;
    o.materials = materialsAt(f.origin_m);
    return o;
  }());
  ASSERT_TRUE(renderer) << renderer.error().message;
  TerrainMaterialsOptions far_materials = materialsAt(c.origin_m);
  far_materials.layers = (*renderer)->materials().layers();
  auto far = FarFieldTerrain::create(*c.field, coarse.method(), far_materials);
  ASSERT_TRUE(far) << far.error().message;

  struct View3 {
    const char* name;
    double height_m, pitch_deg, yaw_deg;
  };
  for (const View3& v : {View3{"altitude", 3000.0, -20.0, 90.0}, View3{"altitude_north", 3000.0, -12.0, 0.0},
                         View3{"ground", 150.0, -2.0, 90.0}, View3{"ground_south", 250.0, -4.0, 200.0}}) {
    FrameSettings fs;
    const double ground =
        f.field->sampleBilinear(float(start.x - f.origin_m.x), float(start.y - f.origin_m.y));
    Camera world;
    world.position_m = {start.x, ground + v.height_m, start.y};
    world.yaw_deg = v.yaw_deg;
    world.pitch_deg = v.pitch_deg;
    fs.camera = world;
    fs.camera.position_m -= glm::dvec3(f.origin_m.x, 0.0, f.origin_m.y);
    fs.sunDirection = directionFromAngles(135, 35);
    fs.terrainShadows = TerrainShadows::Off;
    fs.ambientOcclusion = false;
    fs.drawSky = false;
    fs.clearColor = kClear;
    fs.fogDensity_per_m = 4e-5;
    DrawList list;
    fine.method().select(View::fromCamera(fs.camera, fs.width_px, fs.height_px), 1.0f, list);
    RenderTarget target(fs.width_px, fs.height_px);

    (*renderer)->setFarField(nullptr);
    const Shot without = measure(testing::renderRgb(**renderer, target, fs, list), fs.width_px, fs.height_px);

    // The far field's draws as the apps make them (far_field_stream.cpp).
    Camera local = world;
    local.position_m -= glm::dvec3(c.origin_m.x, 0.0, c.origin_m.y);
    DrawList far_list;
    coarse.method().select(View::fromCamera(local, fs.width_px, fs.height_px), 1.0f, far_list);
    const glm::vec2 offset(f.origin_m - c.origin_m);
    const FarFieldHole hole{offset, offset + glm::vec2(f.field->extentX(), f.field->extentZ())};
    const std::uint64_t far_triangles = far_list.triangles;
    EXPECT_GT(cullInsideHole(far_list, hole, 2.0f * c.field->spacing(), coarse.method()), 0u) << v.name;
    EXPECT_LT(far_list.triangles, far_triangles);
    (*far)->setFrame(far_list, offset, hole,
                     farFieldDrop(c.field->spacing(), 1.0, world.fovY_deg, fs.height_px),
                     glm::vec3(fs.camera.position_m));
    (*renderer)->setFarField(far->get());
    const Shot with = measure(testing::renderRgb(**renderer, target, fs, list), fs.width_px, fs.height_px);
    testing::saveForInspection(std::string("far_field_") + v.name, with.rgb, fs.width_px, fs.height_px);
    testing::saveForInspection(std::string("far_field_off_") + v.name, without.rgb, fs.width_px,
                               fs.height_px);
    const auto& passes = (*renderer)->lastPasses();
    EXPECT_NE(std::find(passes.begin(), passes.end(), "terrain beyond the window"), passes.end());
    std::fprintf(stderr, "%s: terrain %.3f of the frame without the far field, %.3f with; holes %d\n", v.name,
                 without.terrain, with.terrain, with.holes);
    EXPECT_EQ(with.holes, 0) << v.name;
    // Where the fine terrain was drawn it still shows (the coarse surface is dropped below it there, so no
    // z-fighting): a pixel may change by the aerial volume's new depth, or where the coarse surface's ramp
    // rises above the fine edge, not by more.
    int fine_pixels = 0, changed = 0;
    for (std::size_t p = 0; p < with.rgb.size(); p += 3) {
      if (magenta(&without.rgb[p])) continue;
      ++fine_pixels;
      int d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(with.rgb[p + k]) - int(without.rgb[p + k])));
      changed += d > 12;
    }
    std::fprintf(stderr, "%s: %d of %d fine-terrain pixels changed by > 12\n", v.name, changed, fine_pixels);
    EXPECT_LT(changed, fine_pixels / 500) << v.name;
    EXPECT_GT(with.terrain, without.terrain + 0.02) << v.name;
  }
  (*renderer)->setFarField(nullptr);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
