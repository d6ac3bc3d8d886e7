// The far field (core/far_field.h): a coarser level of the tiled world agrees with the finest (the procedural
// world bit for bit at shared samples, a GDAL raster's decimation exactly, its overviews within their
// averaging), the coarse window moves like the fine one within its own cache's cap and always holds the fine
// window, and the coarse draws dropped inside the fine window's footprint leave no point of the coarse
// window uncovered outside it.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "krajina/core/far_field.h"
#include "krajina/core/generator.h"
#include "krajina/core/procedural_tiles.h"
#include "krajina/core/tile_cache.h"
#include "krajina/core/tile_window.h"

#ifdef KRAJINA_HAVE_GDAL
#include <fmt/format.h>
#include <gdal/gdal.h>
#include <gdal/gdal_utils.h>

#include "krajina/core/gdal_tiles.h"
#include "krajina/core/heightmap_io.h"
#include "test_support.h"
#endif

namespace krajina {
namespace {

std::shared_ptr<const TileSource> procedural(int samples = 33, int levels = 4) {
  ProceduralTerrainOptions o;
  o.seed = 11;
  o.layout.samples = samples;
  o.layout.border = 1;
  o.layout.levels = levels;
  auto source = makeProceduralTileSource(o);
  EXPECT_TRUE(source) << source.error().message;
  return std::shared_ptr<const TileSource>(std::move(*source));
}

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// The finest level's height at its global sample (gi, gj), from the tile that holds it.
class FineSamples {
 public:
  explicit FineSamples(const TileSource& s) : source_(s) {}
  float at(std::int64_t gi, std::int64_t gj) {
    const std::int64_t step = source_.layout().samples - 1;
    const TileKey key{floorDiv(gi, step), floorDiv(gj, step), 0};
    auto it = tiles_.find(key);
    if (it == tiles_.end()) {
      auto t = source_.load(key);
      EXPECT_TRUE(t) << t.error().message;
      it = tiles_.emplace(key, std::move(*t)).first;
    }
    return it->second.at(int(gi - key.x * step), int(gj - key.z * step));
  }

 private:
  const TileSource& source_;
  std::map<TileKey, Tile> tiles_;
};

TEST(FarFieldTest, AProceduralCoarseLevelIsTheFinestSeenEvery2PowLSamplesBitForBit) {
  const auto source = procedural();
  FineSamples fine(*source);
  const std::int64_t step = source->layout().samples - 1;
  for (int level = 1; level <= 3; ++level) {
    for (const TileKey& k : {TileKey{0, 0, level}, TileKey{-1, 2, level}, TileKey{3, -2, level}}) {
      auto coarse = source->load(k);
      ASSERT_TRUE(coarse) << coarse.error().message;
      const int r = 1 << level;
      for (int j = -1; j <= int(step) + 1; ++j) {
        for (int i = -1; i <= int(step) + 1; ++i) {
          const std::int64_t gi = (k.x * step + i) * r, gj = (k.z * step + j) * r;
          ASSERT_EQ(coarse->at(i, j), fine.at(gi, gj)) << describe(k) << " sample " << i << ", " << j;
        }
      }
    }
  }
}

// A fine and a coarse window around one camera, each with its own cache.
struct Windows {
  std::unique_ptr<TileCache> fine_cache, coarse_cache;
  std::unique_ptr<TileWindow> fine, coarse;
};
Windows windows(const std::shared_ptr<const TileSource>& source, int fine_tiles, int level, int coarse_tiles,
                glm::dvec2 camera) {
  Windows w;
  for (int k = 0; k < 2; ++k) {
    TileWindowOptions wo;
    wo.tiles = k == 0 ? fine_tiles : coarse_tiles;
    wo.prefetch = 1;
    wo.level = k == 0 ? 0 : level;
    TileCacheOptions co;  // exactly what the window and its prefetch ring need
    co.capacityBytes = std::size_t((wo.tiles + 2) * (wo.tiles + 2)) * source->layout().tileBytes();
    auto cache = TileCache::create(source, co);
    EXPECT_TRUE(cache) << cache.error().message;
    auto window = TileWindow::create(**cache, wo);
    EXPECT_TRUE(window) << window.error().message;
    EXPECT_TRUE((*window)->fill(camera));
    (k == 0 ? w.fine_cache : w.coarse_cache) = std::move(*cache);
    (k == 0 ? w.fine : w.coarse) = std::move(*window);
  }
  return w;
}

TEST(FarFieldTest, TheCoarseLevelAgreesWithTheFineWithinItsSpacing) {
  // The stated bound (far_field.h): |fine − coarse read bilinearly| ≤ the coarse spacing, the interpolation
  // error of slopes up to 1:1. Level 2 (40 m) and 3 (80 m) over the mountains of the procedural world.
  const auto source = procedural(33);
  for (int level : {2, 3}) {
    Windows w = windows(source, 8, level, 4, {150.0, -420.0});
    const float error = coarseLevelError_m(*w.fine->current().field, w.fine->current().origin_m,
                                           *w.coarse->current().field, w.coarse->current().origin_m);
    const double spacing = source->layout().spacingAt(level);
    EXPECT_LE(error, spacing) << "level " << level;
    EXPECT_GT(error, 0.0f) << "the coarse level has less detail than the fine one";
    RecordProperty("level" + std::to_string(level) + "_error_m", std::to_string(error));
  }
}

// The fine window's footprint in the coarse window's coordinates.
FarFieldHole footprint(const TileWindow& fine, const TileWindow& coarse) {
  const glm::dvec2 lo = fine.current().origin_m - coarse.current().origin_m;
  const Heightfield& f = *fine.current().field;
  return {glm::vec2(lo), glm::vec2(lo + glm::dvec2(f.extentX(), f.extentZ()))};
}

TEST(FarFieldTest, TheCoarseWindowMovesWithinItsCapAndAlwaysHoldsTheFineWindow) {
  const auto source = procedural(33);
  Windows w = windows(source, 8, 3, 4, {0.0, 0.0});
  const std::size_t cap = w.coarse_cache->capacityBytes();
  // 60 km east and 20 km south in 200 steps; each step waits for both windows' tiles and workers, so each
  // window is where its camera's centre tile says.
  for (int step = 0; step <= 200; ++step) {
    const glm::dvec2 camera{300.0 * step, 100.0 * step};
    for (TileWindow* win : {w.fine.get(), w.coarse.get()}) {
      win->update(camera);
      (win == w.fine.get() ? *w.fine_cache : *w.coarse_cache).waitUntilIdle();
      win->update(camera);
      win->waitForPending();
      win->update(camera);
    }
    const FarFieldHole hole = footprint(*w.fine, *w.coarse);
    const Heightfield& c = *w.coarse->current().field;
    ASSERT_GE(hole.lo.x, 0.0f) << "step " << step;
    ASSERT_GE(hole.lo.y, 0.0f) << "step " << step;
    ASSERT_LE(hole.hi.x, c.extentX()) << "step " << step;
    ASSERT_LE(hole.hi.y, c.extentZ()) << "step " << step;
    ASSERT_LE(w.coarse_cache->stats().residentBytes, cap);
  }
  EXPECT_GE(w.coarse->shifts(), 4u);  // 60 km over 10.24 km coarse tiles
  EXPECT_LE(w.coarse_cache->stats().peakBytes, cap);
  EXPECT_GT(w.coarse_cache->stats().evicted, 0u);
}

TEST(FarFieldTest, CullingInsideTheHoleLeavesEveryPointOutsideItCovered) {
  // The coarse window of the procedural world drawn by CDLOD from a camera over the fine window's middle.
  const auto source = procedural(33);
  Windows w = windows(source, 8, 3, 4, {500.0, 700.0});
  const Heightfield& field = *w.coarse->current().field;
  CdlodLod method;
  ASSERT_TRUE(method.build(field, {}));
  const FarFieldHole hole = footprint(*w.fine, *w.coarse);
  // What the drawer draws of a list: per drawn sub-block its fine run or its coarse one (cdlodSubBlockRun).
  const auto drawn = [&](const DrawList& l) {
    std::uint64_t triangles = 0, vertices = 0;
    bool coarse_seen = false;
    for (const GridInstance& g : l.instances) {
      for (int sub = 0; sub < 16; ++sub) {
        const bool coarse = g.coarseMask >> sub & 1;
        if (!(g.quadrantMask >> (sub / 4) & 1)) {
          EXPECT_FALSE(coarse) << "a coarse sub-block in a quadrant not drawn";
          continue;
        }
        coarse_seen |= coarse;
        triangles += cdlodSubBlockRun(method.gridQuads(), sub, coarse).count / 3;
      }
      vertices += method.verticesFor(g.quadrantMask, g.coarseMask);
    }
    return std::tuple(triangles, vertices, coarse_seen);
  };
  Camera cam;
  const glm::vec2 mid = 0.5f * (hole.lo + hole.hi);
  cam.position_m = {mid.x, 900.0, mid.y};
  cam.pitch_deg = -60.0;
  bool coarse_seen = false;
  for (double yaw : {0.0, 90.0, 200.0, 300.0}) {
    cam.yaw_deg = yaw;
    cam.pitch_deg = yaw < 250.0 ? -60.0 : -15.0;  // the last view reaches the coarse sub-blocks' distances
    DrawList list;
    method.select(View::fromCamera(cam, 320, 180, false), yaw < 250.0 ? 1.0f : 4.0f, list);
    const DrawList before = list;
    const float margin = 2.0f * field.spacing();
    const std::size_t dropped = cullInsideHole(list, hole, margin, method);
    EXPECT_GT(dropped, 0u) << "yaw " << yaw;
    EXPECT_LT(list.triangles, before.triangles);
    // The counts are the drawn ones, coarse sub-blocks included, before and after the cut.
    const auto [t0, v0, coarse0] = drawn(before);
    EXPECT_EQ(before.triangles, t0);
    EXPECT_EQ(before.vertices, v0);
    coarse_seen |= coarse0;
    const auto [t1, v1, coarse1] = drawn(list);
    EXPECT_EQ(list.triangles, t1) << "yaw " << yaw;
    EXPECT_EQ(list.vertices, v1) << "yaw " << yaw;
    const auto covered = [](const DrawList& l, glm::vec2 p) {
      for (const GridInstance& g : l.instances) {
        const float half = 0.5f * g.size_m;
        for (std::uint32_t q = 0; q < 4; ++q) {
          if (!(g.quadrantMask & (1u << q))) continue;
          const glm::vec2 lo = g.origin_m + glm::vec2(float(q & 1u) * half, float(q >> 1) * half);
          if (p.x >= lo.x && p.y >= lo.y && p.x <= lo.x + half && p.y <= lo.y + half) return true;
        }
      }
      return false;
    };
    // Every point the uncut list covers outside the hole shrunk by the margin is still covered; every
    // dropped point lies inside it.
    for (float z = 5.0f; z < field.extentZ(); z += 37.0f) {
      for (float x = 5.0f; x < field.extentX(); x += 37.0f) {
        const glm::vec2 p{x, z};
        if (!covered(before, p)) continue;
        const bool inner = p.x > hole.lo.x + margin && p.x < hole.hi.x - margin && p.y > hole.lo.y + margin &&
                           p.y < hole.hi.y - margin;
        if (!inner) {
          ASSERT_TRUE(covered(list, p)) << "a hole at " << x << ", " << z << " yaw " << yaw;
        }
        if (!covered(list, p)) {
          ASSERT_TRUE(inner);
        }
      }
    }
  }
  EXPECT_TRUE(coarse_seen) << "no view had coarse sub-blocks: the counts' test lacks its case";
}

TEST(FarFieldTest, TheDropAndTheFogFollowTheirRules) {
  const FarFieldDrop d = farFieldDrop(80.0f, 1.0, 60.0, 180);
  EXPECT_FLOAT_EQ(d.base_m, 80.0f);
  EXPECT_NEAR(d.perMetre, 2.0 * 2.0 * std::tan(30.0 * M_PI / 180.0) / 180.0, 1e-7);
  EXPECT_NEAR(d.at(10000.0f), 80.0f + 10000.0f * d.perMetre, 1e-3);
  EXPECT_NEAR(std::exp(-farFieldFogDensity(30000.0) * 30000.0), 0.2, 1e-12);
}

#ifdef KRAJINA_HAVE_GDAL

namespace fs = std::filesystem;
const std::string kJacksboro = std::string(KRAJINA_TEST_DATA_DIR) + "/jacksboro_3s.tif";

std::shared_ptr<GdalTileSource> openLevels(const std::string& path, int levels) {
  GdalTileOptions o;
  o.samples = 65;
  o.levels = levels;
  auto made = openGdalTileSource(path, o);
  EXPECT_TRUE(made) << (made ? "" : made.error().message);
  return made ? std::shared_ptr<GdalTileSource>(std::move(*made)) : nullptr;
}

// Every coarse tile's sample (i, j) of `key` and the raster's pixel under it (level 0's sample g·2^L).
template <class F>
void forEachSample(const GdalTileSource& s, const TileKey& key, F&& f) {
  auto coarse = s.load(key);
  ASSERT_TRUE(coarse) << coarse.error().message;
  const std::int64_t step = s.layout().samples - 1;
  for (int j = 0; j < s.layout().samples; ++j)
    for (int i = 0; i < s.layout().samples; ++i)
      f(coarse->at(i, j), (key.x * step + i) << key.level, (key.z * step + j) << key.level);
}

TEST(FarFieldTest, AGdalCoarseLevelWithoutOverviewsIsEveryRthPixelExactly) {
  const auto source = openLevels(kJacksboro, 4);
  ASSERT_TRUE(source);
  auto whole = loadHeightmap(kJacksboro);
  ASSERT_TRUE(whole) << whole.error().message;
  const Heightfield& f = whole->field;
  int checked = 0;
  for (int level = 1; level <= 3; ++level) {
    for (const TileKey& k : {TileKey{0, 0, level}, TileKey{1, 0, level}}) {
      forEachSample(*source, k, [&](float h, std::int64_t pi, std::int64_t pj) {
        if (pi >= f.width() || pj >= f.height()) return;
        ASSERT_EQ(h, f.at(int(pi), int(pj))) << describe(k) << " pixel " << pi << ", " << pj;
        ++checked;
      });
    }
  }
  EXPECT_GT(checked, 10000);
  const auto cov = source->coverage(3);
  ASSERT_TRUE(cov);
  EXPECT_EQ(cov->samplesX, (f.width() - 1) / 8 + 1);
  EXPECT_FALSE(source->load({0, 0, 4})) << "a level beyond the source's";
}

TEST(FarFieldTest, AGdalCoarseLevelReadsTheRastersOverviewsAtTheSamplesPlaces) {
  // A copy of the fixture with AVERAGE overviews of 2, 4, 8, and a linear ramp with the same overviews: over
  // the ramp the overview read bilinearly at the sample's place is the ramp's height there (a half-pixel
  // placement error would show as a step of (r − 1)/2 pixels of slope); over the DEM each coarse sample lies
  // within the heights of the pixels within r of its place (the overviews average blocks of r × r).
  testing::TempDir dir;
  const std::string dem = dir.file("dem.tif"), ramp = dir.file("ramp.tif");
  fs::copy_file(kJacksboro, dem);
  {
    GDALAllRegister();
    GDALDatasetH src = GDALOpen(kJacksboro.c_str(), GA_ReadOnly);
    ASSERT_NE(src, nullptr);
    const int w = GDALGetRasterXSize(src), h = GDALGetRasterYSize(src);
    double gt[6];
    GDALGetGeoTransform(src, gt);
    GDALDatasetH out = GDALCreate(GDALGetDriverByName("GTiff"), ramp.c_str(), w, h, 1, GDT_Float32, nullptr);
    ASSERT_NE(out, nullptr);
    GDALSetGeoTransform(out, gt);
    GDALSetProjection(out, GDALGetProjectionRef(src));
    std::vector<float> px(std::size_t(w) * std::size_t(h));
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        px[std::size_t(j) * std::size_t(w) + std::size_t(i)] = 100.0f + 0.5f * float(i) + 0.25f * float(j);
    ASSERT_EQ(
        GDALRasterIO(GDALGetRasterBand(out, 1), GF_Write, 0, 0, w, h, px.data(), w, h, GDT_Float32, 0, 0),
        CE_None);
    GDALClose(out);
    GDALClose(src);
  }
  for (const std::string& path : {dem, ramp}) {
    GDALDatasetH ds = GDALOpen(path.c_str(), GA_Update);
    ASSERT_NE(ds, nullptr);
    int factors[] = {2, 4, 8};
    ASSERT_EQ(GDALBuildOverviews(ds, "AVERAGE", 3, factors, 0, nullptr, nullptr, nullptr), CE_None);
    GDALClose(ds);
  }
  auto whole = loadHeightmap(kJacksboro);
  ASSERT_TRUE(whole);
  const Heightfield& f = whole->field;
  const auto ramp_source = openLevels(ramp, 4), dem_source = openLevels(dem, 4);
  ASSERT_TRUE(ramp_source && dem_source);
  for (int level = 1; level <= 3; ++level) {
    const int r = 1 << level;
    const TileKey k{0, 0, level};
    forEachSample(*ramp_source, k, [&](float h, std::int64_t pi, std::int64_t pj) {
      // Away from the raster's edges, where the overview's last pixels are clamped.
      if (pi < 2 * r || pj < 2 * r || pi + 2 * r >= f.width() || pj + 2 * r >= f.height()) return;
      ASSERT_NEAR(h, 100.0 + 0.5 * double(pi) + 0.25 * double(pj), 0.05) << "level " << level << " " << pi;
    });
    int inside = 0;
    forEachSample(*dem_source, k, [&](float h, std::int64_t pi, std::int64_t pj) {
      if (pi + r >= f.width() || pj + r >= f.height()) return;
      float lo = 1e30f, hi = -1e30f;
      for (std::int64_t y = std::max<std::int64_t>(0, pj - r); y <= pj + r; ++y)
        for (std::int64_t x = std::max<std::int64_t>(0, pi - r); x <= pi + r; ++x) {
          lo = std::min(lo, f.at(int(x), int(y)));
          hi = std::max(hi, f.at(int(x), int(y)));
        }
      ASSERT_GE(h, lo - 1e-3f) << "level " << level << " pixel " << pi << ", " << pj;
      ASSERT_LE(h, hi + 1e-3f) << "level " << level << " pixel " << pi << ", " << pj;
      ++inside;
    });
    EXPECT_GT(inside, 1000);
  }
}

#endif  // KRAJINA_HAVE_GDAL

}  // namespace
}  // namespace krajina
