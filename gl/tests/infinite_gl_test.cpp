// Streamed terrain on the GPU: the procedural tile source's resident window (core/tile_window.h) drawn with
// CDLOD. The lower half of a 320×180 frame, looking east 25° down, is terrain to the last pixel (no window
// edge, no hole); after the camera moves 1.5 tiles east the window moves, Renderer::replaceTerrain takes the
// new field and maps, and the frame equals a renderer made afresh for that window; no GL errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "gl_test_support.h"
#include "krajina/core/materials.h"
#include "krajina/core/procedural_tiles.h"
#include "krajina/core/shadow_height.h"
#include "krajina/core/sun.h"
#include "krajina/core/tile_bakes.h"
#include "krajina/core/tile_window.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"
#include "krajina/gl/splat_cache.h"

namespace krajina::gl {
namespace {

constexpr glm::vec3 kClear{4.0f, 0.0f, 4.0f};  // resolved to a saturated magenta: no terrain is that colour

std::shared_ptr<void> buildCdlod(const WindowContents& w) {
  auto made = makeLodMethod("cdlod");
  EXPECT_TRUE(made);
  std::shared_ptr<LodMethod> method(std::move(*made));
  EXPECT_TRUE(method->build(*w.field, {}));
  return method;
}

// origin_m: the window's, which anchors the materials to the world.
RendererOptions streamedOptions(glm::dvec2 origin_m) {
  RendererOptions o;
  o.materials.worldOrigin_m = origin_m;
  o.ambientOcclusion = false;
  o.materials.rules = rulesForRelief(0.0f, 1200.0f);
  o.materials.layerSize = 64;
  return o;
}

FrameSettings frameAt(const WindowContents& w, glm::dvec3 world) {
  FrameSettings fs;
  fs.camera.position_m = world - glm::dvec3(w.origin_m.x, 0.0, w.origin_m.y);
  fs.camera.yaw_deg = 90.0;
  fs.camera.pitch_deg = -25.0;
  fs.sunDirection = directionFromAngles(135, 35);
  fs.terrainShadows = TerrainShadows::Off;
  fs.ambientOcclusion = false;
  fs.drawSky = false;
  fs.clearColor = kClear;
  fs.fogDensity_per_m = 2e-4;
  return fs;
}

DrawList select(const WindowContents& w, const FrameSettings& fs) {
  DrawList list;
  std::static_pointer_cast<LodMethod>(w.prepared)
      ->select(View::fromCamera(fs.camera, fs.width_px, fs.height_px), 1.0f, list);
  return list;
}

// Pixels of the frame's lower half that are not the clear colour.
double lowerHalfCovered(const std::vector<std::uint8_t>& rgb, int w, int h) {
  int covered = 0, total = 0;
  for (int y = h / 2; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = &rgb[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3];
      ++total;
      covered += !(p[0] > 250 && p[1] < 5 && p[2] > 250);
    }
  }
  return double(covered) / double(total);
}

// The procedural world (seed 3, 65² tiles of 20 m: 1.28 km) in a 6 × 6-tile window (385², 7.7 km) filled
// around an eye 300 m above the ground near the origin.
struct StreamedWorld {
  std::unique_ptr<TileCache> cache;
  std::unique_ptr<TileWindow> window;
  glm::dvec3 eye{0.0};
  double tile = 0.0;
  double ground(const WindowContents& w) const {
    return double(w.field->sampleBilinear(float(eye.x - w.origin_m.x), float(eye.z - w.origin_m.y)));
  }
};

// sky_visibility: the tiles carry their sky visibility (core/tile_bakes.h, a 64-sample border), each window
// its assembly (WindowContents::skyVisibility).
void makeStreamedWorld(StreamedWorld& world, bool sky_visibility = false) {
  ProceduralTerrainOptions po;
  po.seed = 3;
  po.layout.samples = 65;
  po.layout.spacing_m = 20.0f;  // 1.28 km tiles
  po.layout.border = sky_visibility ? 64 : 1;
  auto made = makeProceduralTileSource(po);
  ASSERT_TRUE(made) << made.error().message;
  std::shared_ptr<const TileSource> source(std::move(*made));
  if (sky_visibility) {
    auto baked = withSkyVisibility(source, {64, 1, 16});
    ASSERT_TRUE(baked) << baked.error().message;
    source = *baked;
  }
  TileCacheOptions co;
  co.capacityBytes = 64u << 20;
  co.threads = 2;
  auto cache = TileCache::create(source, co);
  ASSERT_TRUE(cache) << cache.error().message;
  world.cache = std::move(*cache);
  TileWindowOptions wo;
  wo.tiles = 6;  // 385² samples, 7.7 km
  wo.prefetch = 1;
  auto window = TileWindow::create(
      *world.cache, wo,
      [](const WindowContents& w) -> Result<std::shared_ptr<void>> { return buildCdlod(w); });
  ASSERT_TRUE(window) << window.error().message;
  world.window = std::move(*window);
  world.tile = world.window->tileExtent_m();
  world.eye = {0.3 * world.tile, 0.0, 0.4 * world.tile};
  ASSERT_TRUE(world.window->fill({world.eye.x, world.eye.z}));
  // 300 m above the ground, 25° down: the lower half of the frame sees the ground within ~1 km, well inside
  // the window (the camera is at least 2.3 tiles, 2.9 km, from its edges).
  world.eye.y = world.ground(world.window->current()) + 300.0;
}

// Moves the eye 1.5 tiles east (at least `above_m` over the ground there) and returns the window moved one
// tile (prepared on its worker).
WindowContents moveEast(StreamedWorld& world, double above_m = 300.0) {
  world.eye.x += 1.5 * world.tile;
  world.eye.y = std::max(world.eye.y, world.ground(world.window->current()) + above_m);
  EXPECT_FALSE(world.window->update({world.eye.x, world.eye.z}));
  world.window->waitForPending();
  EXPECT_TRUE(world.window->update({world.eye.x, world.eye.z})) << world.window->lastError().value_or("");
  return world.window->current();
}

// The moved window's splat and colour maps, as the apps make them on the window's worker.
std::pair<SplatMap, MapTexels> mapsFor(const WindowContents& w, const Renderer& renderer) {
  SplatMap splat = computeSplatMap(*w.field, {}, *streamedOptions(w.origin_m).materials.rules, 0, w.origin_m);
  MapTexels colour = computeColourMap(splat, renderer.materials().layers()->meanAlbedo);
  return {std::move(splat), std::move(colour)};
}

// The lower half of frame `after` is `before`'s: fewer than 1 in 500 channels moved by more than 16, and the
// mean change is under half a unit.
void expectLowerHalfKept(const std::vector<std::uint8_t>& after, const std::vector<std::uint8_t>& before,
                         const FrameSettings& fs, const char* what) {
  int jumped = 0;
  double sum = 0.0;
  const std::size_t lower = std::size_t(fs.height_px / 2) * std::size_t(fs.width_px) * 3;
  for (std::size_t k = lower; k < after.size(); ++k) {
    const int d = std::abs(int(after[k]) - int(before[k]));
    jumped += d > 16;
    sum += d;
  }
  const std::size_t channels = after.size() - lower;
  const double mean = sum / double(channels);
  std::fprintf(stderr, "%s, lower half: %d of %zu channels differ by > 16, mean %.3f\n", what, jumped,
               channels, mean);
  EXPECT_LT(jumped, int(channels / 500)) << what;
  EXPECT_LT(mean, 0.5) << what;
}

// Channels of two frames that differ by more than 2.
int channelsDiffering(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  int differing = 0;
  for (std::size_t k = 0; k < a.size(); ++k) differing += std::abs(int(a[k]) - int(b[k])) > 2;
  return differing;
}

TEST(InfiniteGLTest, TheWindowCoversTheViewAndMovesWithoutAnEdge) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  StreamedWorld world;
  ASSERT_NO_FATAL_FAILURE(makeStreamedWorld(world));
  TileWindow& win = *world.window;
  glm::dvec3& eye = world.eye;
  const double tile = world.tile;

  const WindowContents first = win.current();
  auto renderer = Renderer::create(*first.field, *std::static_pointer_cast<LodMethod>(first.prepared),
                                   streamedOptions(first.origin_m));
  ASSERT_TRUE(renderer) << renderer.error().message;
  FrameSettings fs = frameAt(first, eye);
  RenderTarget target(fs.width_px, fs.height_px);
  const auto before = testing::renderRgb(**renderer, target, fs, select(first, fs));
  testing::saveForInspection("infinite_start", before, fs.width_px, fs.height_px);
  EXPECT_GE(lowerHalfCovered(before, fs.width_px, fs.height_px), 0.999);

  // 1.5 tiles east: the window moves one tile (prepared on its worker), the renderer takes it. The old
  // window seen from there (it still holds the new position): what the frame must stay after the move
  // (same world camera).
  const WindowContents moved = moveEast(world);
  fs = frameAt(first, eye);
  const auto old_window = testing::renderRgb(**renderer, target, fs, select(first, fs));
  testing::saveForInspection("infinite_before_move", old_window, fs.width_px, fs.height_px);
  EXPECT_EQ(moved.first.x, first.first.x + 1);
  EXPECT_EQ(moved.origin_m.x, first.origin_m.x + tile);
  auto [splat, colour] = mapsFor(moved, **renderer);
  ASSERT_TRUE((*renderer)->replaceTerrain(*moved.field, std::move(splat), std::move(colour), moved.origin_m));
  fs = frameAt(moved, eye);
  const auto after = testing::renderRgb(**renderer, target, fs, select(moved, fs));
  testing::saveForInspection("infinite_moved", after, fs.width_px, fs.height_px);
  EXPECT_GE(lowerHalfCovered(after, fs.width_px, fs.height_px), 0.999);

  // The same window through a renderer made for it: the same frame.
  auto fresh = Renderer::create(*moved.field, *std::static_pointer_cast<LodMethod>(moved.prepared),
                                streamedOptions(moved.origin_m));
  ASSERT_TRUE(fresh) << fresh.error().message;
  const auto reference = testing::renderRgb(**fresh, target, fs, select(moved, fs));
  EXPECT_EQ(channelsDiffering(after, reference), 0);
  // The move does not change the lower half of the picture (the ground within ~1 km, inside both windows;
  // the horizon is the old window's edge): the materials are the world's, not the window's (a window-local
  // noise and texture coordinates would shift the pattern by a tile). What may differ is CDLOD's selection
  // over the new window's quadtree (other nodes, other morphs) and the window's own height range.
  expectLowerHalfKept(after, old_window, fs, "window move, same world camera");
  // And the frames differ from before the move (the terrain under the camera changed).
  int changed = 0;
  for (std::size_t k = 0; k < after.size(); ++k) changed += after[k] != before[k];
  EXPECT_GT(changed, int(after.size() / 4));
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// The same at eye height: 12 m above the ground, 35° down, the lower half is the splat's near ground, where
// the layers' texture coordinates and the switch between their anti-tiling copies (splat.glsl's copySwitch)
// show; both are the world's, so the window's move leaves the ground's texture where it was. Drawn directly
// and through the splat cache (a small layout, filled whole in each frame; the move invalidates it).
TEST(InfiniteGLTest, TheNearGroundsTextureStaysPutWhenTheWindowMoves) {
  testing::context().debug().reset();
  for (const bool cache : {false, true}) {
    SCOPED_TRACE(cache ? "splat cache" : "direct splat");
    StreamedWorld world;
    ASSERT_NO_FATAL_FAILURE(makeStreamedWorld(world));
    const WindowContents first = world.window->current();
    world.eye.y = world.ground(first) + 12.0;
    RendererOptions options = streamedOptions(first.origin_m);
    options.splatCache = {256, 8, 1.0 / 128.0, 8};
    auto renderer =
        Renderer::create(*first.field, *std::static_pointer_cast<LodMethod>(first.prepared), options);
    ASSERT_TRUE(renderer) << renderer.error().message;
    const WindowContents moved = moveEast(world, 0.0);
    world.eye.y = world.ground(moved) + 12.0;
    const auto frame = [&](const WindowContents& w) {
      FrameSettings fs = frameAt(w, world.eye);
      fs.camera.pitch_deg = -35.0;
      fs.splatCache = cache;
      return fs;
    };
    FrameSettings fs = frame(first);
    RenderTarget target(fs.width_px, fs.height_px);
    const auto old_window = testing::renderRgb(**renderer, target, fs, select(first, fs));
    auto [splat, colour] = mapsFor(moved, **renderer);
    ASSERT_TRUE(
        (*renderer)->replaceTerrain(*moved.field, std::move(splat), std::move(colour), moved.origin_m));
    fs = frame(moved);
    const auto after = testing::renderRgb(**renderer, target, fs, select(moved, fs));
    if (cache) {
      ASSERT_NE((*renderer)->splatCache(), nullptr);
      EXPECT_GT((*renderer)->splatCache()->stats().validLevels, 0);
    }
    testing::saveForInspection(cache ? "infinite_near_cached_moved" : "infinite_near_moved", after,
                               fs.width_px, fs.height_px);
    expectLowerHalfKept(after, old_window, fs,
                        cache ? "window move at eye height, cached" : "window move at eye height");
  }
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

// The move spread over frames (Renderer::stageTerrain / uploadStaged, what `--tile-upload-mib` budgets):
// while the new window's slices upload into the second texture set, every frame is still the old window's,
// bit for bit; no slice charges more than its budget (one row at most beyond it: a step always moves); the
// frame whose slice is the last draws the new window, equal to a renderer made afresh for it (whose colour
// map's mip levels glGenerateTextureMipmap made, where the stage uploads colourMapLevels' rows).
TEST(InfiniteGLTest, AStagedWindowIsDrawnFromItsLastSliceOnAndTheOldOneUntilThen) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  StreamedWorld world;
  ASSERT_NO_FATAL_FAILURE(makeStreamedWorld(world));
  const WindowContents first = world.window->current();
  auto renderer = Renderer::create(*first.field, *std::static_pointer_cast<LodMethod>(first.prepared),
                                   streamedOptions(first.origin_m));
  ASSERT_TRUE(renderer) << renderer.error().message;
  const WindowContents moved = moveEast(world);
  FrameSettings fs = frameAt(first, world.eye);
  RenderTarget target(fs.width_px, fs.height_px);
  const DrawList old_list = select(first, fs);
  const auto old_window = testing::renderRgb(**renderer, target, fs, old_list);

  auto [splat, colour] = mapsFor(moved, **renderer);
  auto levels = colourMapLevels(colour, moved.field->width(), moved.field->height());
  ASSERT_TRUE((*renderer)->stageTerrain(*moved.field, std::move(splat), std::move(colour), moved.origin_m, {},
                                        std::move(levels)));
  EXPECT_TRUE((*renderer)->staging());
  const std::size_t total = (*renderer)->stagedBytesLeft();
  const std::size_t samples = moved.field->sampleCount();
  // Heights (4 bytes), two splat maps (4 + 4), the colour map (4) and its mip levels (about a third more).
  EXPECT_GT(total, samples * 17);
  EXPECT_LT(total, samples * 18);
  const std::size_t budget = 256 << 10, row = std::size_t(moved.field->width()) * 4;
  int slices = 0;
  bool done = false;
  while (!done) {
    const std::size_t before = (*renderer)->stagedBytesLeft();
    done = (*renderer)->uploadStaged(budget);
    ++slices;
    const std::size_t spent = before - (*renderer)->stagedBytesLeft();
    EXPECT_GT(spent, 0u);
    EXPECT_LE(spent, std::max(budget, row)) << "slice " << slices;
    // The old window is drawn until the last slice (one frame early on, one half-way).
    if (!done && (slices == 1 || slices == int(total / budget / 2))) {
      EXPECT_EQ(testing::renderRgb(**renderer, target, fs, old_list), old_window) << "slice " << slices;
    }
    ASSERT_LT(slices, 1000);
  }
  EXPECT_FALSE((*renderer)->staging());
  EXPECT_EQ((*renderer)->stagedBytesLeft(), 0u);
  EXPECT_GE(slices, int(total / budget));
  fs = frameAt(moved, world.eye);
  const auto after = testing::renderRgb(**renderer, target, fs, select(moved, fs));
  testing::saveForInspection("infinite_staged_moved", after, fs.width_px, fs.height_px);
  auto fresh = Renderer::create(*moved.field, *std::static_pointer_cast<LodMethod>(moved.prepared),
                                streamedOptions(moved.origin_m));
  ASSERT_TRUE(fresh) << fresh.error().message;
  EXPECT_EQ(channelsDiffering(after, testing::renderRgb(**fresh, target, fs, select(moved, fs))), 0);
  std::fprintf(stderr, "staged window: %zu bytes in %d slices of at most %zu\n", total, slices, budget);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// Streamed AO and exact shadows (the apps' --infinite / --tiles path): a renderer made for the first window
// with its tiles' sky visibility (RendererOptions::skyVisibility), and the moved window staged with its own
// sky visibility and its sun visibility swept as the window's worker sweeps it (StagedLighting), draws the
// moved window as a renderer made afresh for it (which sweeps on its relighter): the same frame within 2
// per channel, and at most 0.1 % of the channels differing at all. The frames with AO and shadows differ from
// those without (the check that they are drawn).
TEST(InfiniteGLTest, AStagedWindowBringsItsSkyAndSunVisibility) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  StreamedWorld world;
  ASSERT_NO_FATAL_FAILURE(makeStreamedWorld(world, true));
  const WindowContents first = world.window->current();
  ASSERT_TRUE(first.skyVisibility);
  const auto lit_options = [](const WindowContents& w) {
    RendererOptions o = streamedOptions(w.origin_m);
    o.ambientOcclusion = true;
    o.skyVisibility = w.skyVisibility;
    return o;
  };
  auto renderer = Renderer::create(*first.field, *std::static_pointer_cast<LodMethod>(first.prepared),
                                   lit_options(first));
  ASSERT_TRUE(renderer) << renderer.error().message;
  EXPECT_EQ((*renderer)->lighting().skyVisibilityBakes(), 0);  // the tiles', not baked again
  FrameSettings fs = frameAt(first, world.eye);
  fs.sunDirection = directionFromAngles(250, 12);  // low, from the west-south-west: long shadows
  fs.terrainShadows = TerrainShadows::Exact;
  fs.ambientOcclusion = true;
  RenderTarget target(fs.width_px, fs.height_px);
  (void)testing::renderRgb(**renderer, target, fs, select(first, fs));
  ASSERT_TRUE((*renderer)->lighting().lastFrame());

  const WindowContents moved = moveEast(world);
  ASSERT_TRUE(moved.skyVisibility);
  const SunAngles angles = anglesFromDirection(fs.sunDirection);
  SunShadowParams sp;
  sp.sunAzimuth_deg = angles.azimuth_deg;
  sp.sunElevation_deg = angles.elevation_deg;
  auto sun_visibility = std::make_shared<std::vector<float>>(moved.field->sampleCount());
  ASSERT_TRUE(computeSunShadows(*moved.field, sp, {{}, *sun_visibility}));
  auto [splat, colour] = mapsFor(moved, **renderer);
  // Without the window's sky visibility a renderer with AO refuses it.
  {
    auto [s2, c2] = mapsFor(moved, **renderer);
    auto refused = (*renderer)->stageTerrain(*moved.field, std::move(s2), std::move(c2), moved.origin_m);
    ASSERT_FALSE(refused);
    EXPECT_NE(refused.error().message.find("needs its own"), std::string::npos) << refused.error().message;
  }
  ASSERT_TRUE((*renderer)->stageTerrain(*moved.field, std::move(splat), std::move(colour), moved.origin_m, {},
                                        {}, {moved.skyVisibility, sun_visibility, fs.sunDirection}));
  while (!(*renderer)->uploadStaged(256 << 10)) {
  }
  fs = frameAt(moved, world.eye);
  fs.sunDirection = directionFromAngles(250, 12);
  fs.terrainShadows = TerrainShadows::Exact;
  fs.ambientOcclusion = true;
  const DrawList list = select(moved, fs);
  const auto after = testing::renderRgb(**renderer, target, fs, list);
  testing::saveForInspection("infinite_staged_lit", after, fs.width_px, fs.height_px);
  auto fresh = Renderer::create(*moved.field, *std::static_pointer_cast<LodMethod>(moved.prepared),
                                lit_options(moved));
  ASSERT_TRUE(fresh) << fresh.error().message;
  const auto expected = testing::renderRgb(**fresh, target, fs, list);
  EXPECT_EQ(channelsDiffering(after, expected), 0);
  int unequal = 0;
  for (std::size_t k = 0; k < after.size(); ++k) unequal += after[k] != expected[k];
  std::fprintf(stderr, "staged against fresh: %d channels differ\n", unequal);
  // Measured: none (the worker's sweep and the relighter's agree); a window drawn with the old window's sky
  // visibility differs in 6154 channels, by a level or two (the check that the AO's texture is the new one).
  EXPECT_LE(unequal, int(after.size() / 1000));
  FrameSettings unlit = fs;
  unlit.terrainShadows = TerrainShadows::Off;
  EXPECT_GT(channelsDiffering(testing::renderRgb(**fresh, target, unlit, list), expected),
            int(after.size() / 50));
  unlit = fs;
  unlit.ambientOcclusion = false;
  const auto no_ao = testing::renderRgb(**fresh, target, unlit, list);
  int changed = 0;  // AO darkens the ambient part only: a level or two in this sunlit view
  for (std::size_t k = 0; k < no_ao.size(); ++k) changed += no_ao[k] != expected[k];
  std::fprintf(stderr, "AO changes %d of %zu channels\n", changed, no_ao.size());
  EXPECT_GT(changed, int(after.size() / 20));

  // The frame above would be the same had the renderer ignored the staged map and swept the sun itself. So
  // the same window staged again with a map that sees the sun everywhere: its first frame must show that
  // map (the frame without shadows), not a sweep of its own.
  auto [splat2, colour2] = mapsFor(moved, **renderer);
  auto all_lit = std::make_shared<std::vector<float>>(moved.field->sampleCount(), 1.0f);
  ASSERT_TRUE((*renderer)->stageTerrain(*moved.field, std::move(splat2), std::move(colour2), moved.origin_m,
                                        {}, {}, {moved.skyVisibility, all_lit, fs.sunDirection}));
  while (!(*renderer)->uploadStaged(256 << 10)) {
  }
  const auto staged_lit = testing::renderRgb(**renderer, target, fs, list);
  unlit = fs;
  unlit.terrainShadows = TerrainShadows::Off;
  EXPECT_EQ(channelsDiffering(staged_lit, testing::renderRgb(**fresh, target, unlit, list)), 0);
  EXPECT_GT(channelsDiffering(staged_lit, expected), int(after.size() / 50));
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

TEST(InfiniteGLTest, ReplacingTheTerrainRefusesAnotherSizeAndBakedAO) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());  // made with AO
  ASSERT_TRUE(scene.ok());
  Heightfield other(129, 129, 20.0f);
  auto st = scene.renderer->replaceTerrain(other, {}, {});
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("cannot replace a 257×257 one"), std::string::npos) << st.error().message;
  Heightfield same = scene.field;
  st = scene.renderer->replaceTerrain(same, {}, {});
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("needs its own"), std::string::npos) << st.error().message;
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
