// The splat cache (gl/splat_cache.h): the terrain read from the cache looks like the splat computed per
// pixel, keeps the near ground's texture detail, does not shimmer in the distance, and a toroidal update
// after a move leaves the texels a fill from scratch at the new place makes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include "gl_test_support.h"
#include "krajina/core/sun.h"
#include "krajina/gl/shaders.h"
#include "krajina/gl/splat_cache.h"
#include "uniform_blocks.h"

namespace krajina::gl {
namespace {

constexpr int kW = 320, kH = 180;

// The absolute differences of two pictures' channels over rows [y0, y1): mean and a percentile.
struct Difference {
  double mean = 0.0, p95 = 0.0;
};
Difference difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int y0 = 0,
                      int y1 = kH) {
  std::vector<int> d;
  for (std::size_t k = std::size_t(y0) * kW * 3; k < std::size_t(y1) * kW * 3; ++k)
    d.push_back(std::abs(int(a[k]) - int(b[k])));
  std::sort(d.begin(), d.end());
  return {std::accumulate(d.begin(), d.end(), 0.0) / double(d.size()), double(d[d.size() * 95 / 100])};
}

// A cache small enough for 320×180 tests: 512² texels of 1/128 m and up, ten levels (the coarsest, 4 m
// texels, reaches 1 km).
RendererOptions cacheOptions() {
  RendererOptions o;
  o.splatCache = {512, 10, 1.0 / 128.0, 8};
  return o;
}

FrameSettings groundFrame(const Heightfield& field) {
  FrameSettings fs;
  const double x = 2600.0, z = 4200.0;
  fs.camera.position_m = {x, double(field.sampleBilinear(float(x), float(z))) + 1.8, z};
  fs.camera.yaw_deg = 0.0;
  fs.camera.pitch_deg = -8.0;
  fs.width_px = kW;
  fs.height_px = kH;
  fs.sunDirection = directionFromAngles(150, 35);
  fs.fogDensity_per_m = 0.0;
  fs.materials = MaterialMode::Splat;
  return fs;
}

class SplatCacheGLTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::context().debug().reset();
    ASSERT_TRUE(scene.ok());
  }
  void TearDown() override { EXPECT_EQ(testing::context().debug().errorCount(), 0u); }
  std::vector<std::uint8_t> render(const FrameSettings& fs) {
    return testing::renderRgb(*scene.renderer, target, fs, scene.select(fs));
  }
  // The same frame drawn directly and from the cache (filled whole for it).
  std::pair<std::vector<std::uint8_t>, std::vector<std::uint8_t>> both(FrameSettings fs,
                                                                       const std::string& name) {
    fs.splatCache = false;
    auto direct = render(fs);
    fs.splatCache = true;
    auto cached = render(fs);
    EXPECT_TRUE(scene.renderer->splatCache() != nullptr) << scene.renderer->splatCacheError();
    testing::saveForInspection("splatcache-" + name + "-direct", direct, kW, kH);
    testing::saveForInspection("splatcache-" + name + "-cached", cached, kW, kH);
    return {std::move(direct), std::move(cached)};
  }
  HeadlessContext& context = testing::context();
  testing::ReferenceScene scene{testing::hills(), "reference", cacheOptions()};
  RenderTarget target{kW, kH};
};

TEST_F(SplatCacheGLTest, TheCachedSplatLooksLikeTheDirectOne) {
  for (const auto& [name, dy, pitch] : {std::tuple<std::string, double, double>{"eye", 0.0, -8.0},
                                        {"above", 120.0, -14.0},
                                        {"high", 300.0, -20.0}}) {
    SCOPED_TRACE(name);
    FrameSettings fs = groundFrame(scene.field);
    fs.camera.position_m.y += dy;
    fs.camera.pitch_deg = pitch;
    const auto [direct, cached] = both(fs, name);
    const Difference d = difference(direct, cached);
    RecordProperty("mean_abs_difference_" + name, std::to_string(d.mean));
    RecordProperty("p95_abs_difference_" + name, std::to_string(d.p95));
    // Measured: mean 1.4, p95 5 at eye height; 0.5 and 2 from above (after the cache in RGBA8).
    EXPECT_LT(d.mean, 2.5) << "p95 " << d.p95;
    EXPECT_LE(d.p95, 8.0) << "mean " << d.mean;
    EXPECT_GT(scene.renderer->splatCache()->stats().validLevels, 0);
  }
}

// A steep flank (the mesa's 48°, past the biplanar threshold: the side plane is read): the cache, whose
// texels are laid out in x and z, still matches the direct splat there.
TEST(SplatCacheSteepGLTest, TheCachedSplatLooksLikeTheDirectOneOnASteepFlank) {
  testing::context().debug().reset();
  testing::ReferenceScene scene{testing::mesa(), "reference", cacheOptions()};
  ASSERT_TRUE(scene.ok());
  RenderTarget target{kW, kH};
  FrameSettings fs = groundFrame(scene.field);
  fs.camera.position_m = {640.0, 190.0, 930.0};
  fs.camera.pitch_deg = -25.0;
  fs.splatCache = false;
  const auto direct = testing::renderRgb(*scene.renderer, target, fs, scene.select(fs));
  fs.splatCache = true;
  const auto cached = testing::renderRgb(*scene.renderer, target, fs, scene.select(fs));
  testing::saveForInspection("splatcache-steep-direct", direct, kW, kH);
  testing::saveForInspection("splatcache-steep-cached", cached, kW, kH);
  const Difference d = difference(direct, cached);
  RecordProperty("mean_abs_difference_steep", std::to_string(d.mean));
  RecordProperty("p95_abs_difference_steep", std::to_string(d.p95));
  EXPECT_LT(d.mean, 2.5) << "p95 " << d.p95;
  EXPECT_LE(d.p95, 8.0) << "mean " << d.mean;
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

// materials_gl_test.cpp's SplattingPutsDetailOnTheNearGround with the cache: the near ground at eye height
// keeps the layers' detail (over 10× the colour map's high-frequency energy), and most of the direct splat's.
TEST_F(SplatCacheGLTest, TheNearGroundKeepsItsDetail) {
  FrameSettings fs = groundFrame(scene.field);
  fs.materials = MaterialMode::Texture;
  const auto plain = render(fs);
  fs.materials = MaterialMode::Splat;
  const auto [direct, cached] = both(fs, "ground");
  const double e_plain = testing::nearGroundEnergy(plain, kW, kH, "texture");
  const double e_direct = testing::nearGroundEnergy(direct, kW, kH, "direct");
  const double e_cached = testing::nearGroundEnergy(cached, kW, kH, "cached");
  EXPECT_GT(e_cached, 10.0 * e_plain) << e_cached << " vs " << e_plain;
  // Neither blurred nor sharpened beside the direct splat (measured: 608–693 against 680).
  EXPECT_GT(e_cached, 0.7 * e_direct) << e_cached << " vs " << e_direct;
  EXPECT_LT(e_cached, 1.5 * e_direct) << e_cached << " vs " << e_direct;
}

// The mean of each channel over rows [y0, y1).
glm::dvec3 meanColour(const std::vector<std::uint8_t>& rgb, int y0, int y1) {
  glm::dvec3 sum(0.0);
  for (std::size_t k = std::size_t(y0) * kW * 3; k < std::size_t(y1) * kW * 3; k += 3)
    sum += glm::dvec3(rgb[k], rgb[k + 1], rgb[k + 2]);
  return sum / double(std::size_t(y1 - y0) * kW);
}

// A camera that outruns the fine levels (a move of 12 m at eye height with a budget that only the coarse
// levels' strips fit: the finest levels are refilled whole, over frames, and are not valid meanwhile): the
// near ground reads the next valid coarser level, blurred but the splat's colour, instead of the colour map
// times the macro variation, whose colour differs where height blending picks one layer of two (an olive
// band with an edge where the cache took over, before).
TEST_F(SplatCacheGLTest, TheNearGroundReadsACoarserLevelWhileTheFineOnesRefill) {
  FrameSettings fs = groundFrame(scene.field);
  fs.splatCache = true;
  (void)render(fs);  // every level filled
  fs.camera.position_m.z -= 12.0;
  fs.camera.position_m.y =
      double(scene.field.sampleBilinear(float(fs.camera.position_m.x), float(fs.camera.position_m.z))) + 1.8;
  fs.splatCacheBudget_texels = 30000;
  const auto outrun = render(fs);
  const SplatCache& cache = *scene.renderer->splatCache();
  const SplatCacheStats stats = cache.stats();
  fs.splatCacheBudget_texels = 0;
  fs.splatCache = false;
  const auto direct = render(fs);
  testing::saveForInspection("splatcache-outrun-cached", outrun, kW, kH);
  testing::saveForInspection("splatcache-outrun-direct", direct, kW, kH);
  // The move left the finest levels invalid (4 of 10 here), the one the nearest ground needs among them.
  EXPECT_FALSE(cache.schedule().slot(cache.schedule().slotOf(stats.firstLevel)).valid);
  EXPECT_LE(stats.validLevels, cache.layout().slots() - 3) << stats.validLevels;
  // The near ground (the bottom third) in the direct splat's colour. Measured: each channel's mean within 4.5
  // of the direct's (the colour map times the macro variation before: 15.5 off in red).
  const glm::dvec3 off = glm::abs(meanColour(outrun, 2 * kH / 3, kH) - meanColour(direct, 2 * kH / 3, kH));
  RecordProperty("near_ground_mean_colour_off", std::to_string(std::max({off.x, off.y, off.z})));
  EXPECT_LT(std::max({off.x, off.y, off.z}), 7.0) << off.x << " " << off.y << " " << off.z;
}

// materials_gl_test.cpp's shimmer measure with the cache: the camera moves half a metre (the cache's fine
// windows move with it and refill), the distant rows change by a small fraction of their contrast, as the
// direct splat's do.
TEST_F(SplatCacheGLTest, DistantTerrainDoesNotShimmerWhenTheCameraMovesHalfAMetre) {
  FrameSettings fs = groundFrame(scene.field);
  fs.camera.position_m.y += 120.0;
  fs.camera.pitch_deg = -14.0;
  const auto changeOverContrast = [&](bool cache) {
    fs.splatCache = cache;
    FrameSettings a = fs, b = fs;
    b.camera.position_m.x += 0.5;
    const auto ra = render(a);
    const auto rb = render(b);
    testing::saveForInspection(std::string("splatcache-shimmer-") + (cache ? "cached" : "direct"), ra, kW,
                               kH);
    return testing::changeOverContrast(ra, rb, kW, 45, 80);
  };
  const double direct = changeOverContrast(false);
  const double cached = changeOverContrast(true);
  RecordProperty("distant_change_over_contrast_direct", std::to_string(direct));
  RecordProperty("distant_change_over_contrast_cached", std::to_string(cached));
  EXPECT_LT(cached, 0.35) << "direct: " << direct;
  EXPECT_LT(cached, 1.25 * direct + 0.02) << "direct: " << direct;
}

// A toroidal update after a move leaves every valid level's texels as a cache filled from scratch at the
// new place has them (another renderer, its first frame there): identical, or within one unit.
TEST_F(SplatCacheGLTest, AToroidalUpdateEqualsAFillFromScratch) {
  FrameSettings fs = groundFrame(scene.field);
  fs.camera.position_m.y += 20.0;
  fs.splatCache = true;
  (void)render(fs);
  // 3.3 m east and 1.7 m south: every level's window moves by a strip or stays (< n texels of the finest).
  fs.camera.position_m += glm::dvec3(3.3, 0.0, 1.7);
  (void)render(fs);
  const SplatCache& moved = *scene.renderer->splatCache();
  const std::size_t moved_texels = moved.stats().lastTexels;
  testing::ReferenceScene fresh{testing::hills(), "reference", cacheOptions()};
  ASSERT_TRUE(fresh.ok());
  (void)testing::renderRgb(*fresh.renderer, target, fs, fresh.select(fs));
  const SplatCache& scratch = *fresh.renderer->splatCache();
  const int n = moved.layout().texels();
  // The move refilled strips only: less than a third of what the fill from scratch computed.
  EXPECT_GT(moved_texels, 0u);
  EXPECT_LT(moved_texels * 3, scratch.stats().lastTexels);
  int compared = 0;
  for (int s = 0; s < moved.layout().slots(); ++s) {
    const auto& a = moved.schedule().slot(s);
    const auto& b = scratch.schedule().slot(s);
    ASSERT_EQ(a.level, b.level);
    ASSERT_EQ(a.valid, b.valid);
    if (!a.valid) continue;
    ASSERT_EQ(a.origin, b.origin);
    for (bool tilt : {false, true}) {
      const auto ta = moved.readSlot(s, tilt), tb = scratch.readSlot(s, tilt);
      int worst = 0;
      for (std::size_t k = 0; k < ta.size(); ++k)
        for (int c = 0; c < 4; ++c) {
          const int shift = 8 * c;
          worst = std::max(worst, std::abs(int((ta[k] >> shift) & 0xFFu) - int((tb[k] >> shift) & 0xFFu)));
        }
      EXPECT_LE(worst, 1) << "slot " << s << (tilt ? " tilt" : " albedo") << " of " << n << "²";
      ++compared;
    }
  }
  // Every level filled, from the finest the ground's footprint needs out to the splat's reach and one more:
  // several, but not every slot (the coarsest, beyond the splat's far field, are not filled).
  EXPECT_GE(compared, 2 * 6);
  EXPECT_LE(moved.stats().validLevels,
            moved.layout().slots() - 2);  // 7 of 10 here; all 10 when every slot was filled
}

// The SplatCache block's C++ layout is the program's (std140), by introspection of the cache's variant.
TEST(SplatCacheBlockGLTest, TheBlockMatchesItsCppStruct) {
  testing::context().debug().reset();
  const std::array<std::string_view, 2> defines{"KRAJINA_FIX_MATERIALS 3", "KRAJINA_SPLAT_CACHE"};
  auto program = buildProgram({"terrain_static.vert", "terrain.frag"}, defines);
  ASSERT_TRUE(program.ok()) << program.error().message;
  const GLuint p = program->id();
  const GLuint block = glGetProgramResourceIndex(p, GL_UNIFORM_BLOCK, "SplatCacheBlock");
  ASSERT_NE(block, GL_INVALID_INDEX);
  const GLenum props[2] = {GL_BUFFER_BINDING, GL_BUFFER_DATA_SIZE};
  GLint got[2] = {-1, -1};
  glGetProgramResourceiv(p, GL_UNIFORM_BLOCK, block, 2, props, 2, nullptr, got);
  EXPECT_EQ(got[0], KRAJINA_UBO_SPLAT_CACHE);
  EXPECT_EQ(std::size_t(got[1]), sizeof(SplatCacheBlock));
  for (const auto& [name, offset] :
       {std::pair<const char*, std::size_t>{"SplatCacheBlock.level[0]", offsetof(SplatCacheBlock, level)},
        {"SplatCacheBlock.invFinestTexel", offsetof(SplatCacheBlock, invFinestTexel)},
        {"SplatCacheBlock.levels", offsetof(SplatCacheBlock, levels)},
        {"SplatCacheBlock.blendTexels", offsetof(SplatCacheBlock, blendTexels)},
        {"SplatCacheBlock.invReach0", offsetof(SplatCacheBlock, invReach0)},
        {"SplatCacheBlock.texels", offsetof(SplatCacheBlock, texels)}}) {
    const GLuint u = glGetProgramResourceIndex(p, GL_UNIFORM, name);
    ASSERT_NE(u, GL_INVALID_INDEX) << name;
    const GLenum offset_prop = GL_OFFSET;
    GLint at = -1;
    glGetProgramResourceiv(p, GL_UNIFORM, u, 1, &offset_prop, 1, nullptr, &at);
    EXPECT_EQ(std::size_t(at), offset) << name;
  }
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

TEST(SplatCacheBlockGLTest, ALayoutWithNoRoomForItsBlendIsRefused) {
  // 32 texels a side, windows snapped to 8: the half window that surely holds a point (16 − 8 − 1) is
  // narrower than the 8-texel blend ramp, so no point would ever be read from the cache.
  testing::context().debug().reset();
  auto refused = SplatCache::create({32, 4, 1.0 / 128.0, 8}, 8.0f, -0.5f);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("no room"), std::string::npos) << refused.error().message;
  auto made = SplatCache::create({256, 4, 1.0 / 128.0, 8}, 8.0f, -0.5f);
  EXPECT_TRUE(made) << made.error().message;
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
