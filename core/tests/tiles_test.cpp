// Tiles: the procedural tile source (seamless, deterministic, the generator's synthesis), the tile cache
// (cap, LRU, loading off the caller's thread, failures) and the resident window.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <future>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "krajina/core/generator.h"
#include "krajina/core/procedural_tiles.h"
#include "krajina/core/tile_cache.h"
#include "krajina/core/tile_window.h"

namespace krajina {
namespace {

std::shared_ptr<const TileSource> procedural(std::uint64_t seed = 7, int samples = 65, int border = 2,
                                             int threads = 1) {
  ProceduralTerrainOptions o;
  o.seed = seed;
  o.layout.samples = samples;
  o.layout.border = border;
  o.layout.levels = 3;
  o.threads = threads;
  auto source = makeProceduralTileSource(o);
  EXPECT_TRUE(source) << source.error().message;
  return std::shared_ptr<const TileSource>(std::move(*source));
}

Tile load(const TileSource& source, TileKey key) {
  auto tile = source.load(key);
  EXPECT_TRUE(tile) << tile.error().message;
  return std::move(*tile);
}

TEST(ProceduralTilesTest, NeighboursShareTheirEdgesAndBordersBitForBit) {
  const auto source = procedural();
  const int s = source->layout().samples, b = source->layout().border;
  for (const TileKey& k : {TileKey{0, 0, 0}, TileKey{-1, -1, 0}, TileKey{5, -3, 1}, TileKey{-2, 4, 2}}) {
    const Tile here = load(*source, k);
    const Tile east = load(*source, {k.x + 1, k.z, k.level});
    const Tile south = load(*source, {k.x, k.z + 1, k.level});
    const Tile south_east = load(*source, {k.x + 1, k.z + 1, k.level});
    for (int j = -b; j < s + b; ++j) {
      for (int d = -b; d <= b; ++d) {
        // Column s−1+d of this tile is column d of its eastern neighbour (the edge for d = 0).
        ASSERT_EQ(here.at(s - 1 + d, j), east.at(d, j)) << describe(k) << " j " << j << " d " << d;
        ASSERT_EQ(here.at(j, s - 1 + d), south.at(j, d)) << describe(k) << " i " << j << " d " << d;
      }
    }
    for (int d = -b; d <= b; ++d) ASSERT_EQ(here.at(s - 1 + d, s - 1 + d), south_east.at(d, d));
  }
}

TEST(ProceduralTilesTest, NoHeightStepAcrossABorder) {
  // The step from a tile's last column to the neighbour's second is an ordinary slope: no larger than the
  // steepest step inside either tile (a seam would show as an outlier).
  const auto source = procedural(3, 129, 1);
  const Tile a = load(*source, {2, 2, 0}), b = load(*source, {3, 2, 0});
  const int s = 129;
  float inside = 0.0f, across = 0.0f;
  for (int j = 0; j < s; ++j) {
    for (int i = 0; i + 1 < s; ++i) inside = std::max(inside, std::abs(a.at(i + 1, j) - a.at(i, j)));
    across = std::max(across, std::abs(b.at(1, j) - a.at(s - 1, j)));
    across = std::max(across, std::abs(a.at(s, j) - a.at(s - 1, j)));  // the border continues the slope
  }
  EXPECT_GT(inside, 0.0f);
  EXPECT_LE(across, inside);
}

TEST(ProceduralTilesTest, DeterministicPerSeedAndThreadCount) {
  const Tile a = load(*procedural(11), {3, -2, 0});
  const Tile b = load(*procedural(11, 65, 2, 3), {3, -2, 0});
  const Tile c = load(*procedural(12), {3, -2, 0});
  EXPECT_EQ(a.heights, b.heights);
  EXPECT_NE(a.heights, c.heights);
  // Loading others first changes nothing.
  const auto source = procedural(11);
  (void)load(*source, {0, 0, 0});
  EXPECT_EQ(load(*source, {3, -2, 0}).heights, a.heights);
}

TEST(ProceduralTilesTest, IsTheGeneratorsSynthesisWithFixedBounds) {
  // Tile (0, 0) without a border holds the generator's samples 0..64 of an unnormalised, uneroded map: the
  // generated map's heights are an affine function of the tile's.
  const auto source = procedural(5, 65, 0);
  const Tile tile = load(*source, {0, 0, 0});
  GeneratorOptions g;
  g.size = 65;
  g.seed = 5;
  g.erosion = false;
  auto field = generateTerrain(g);
  ASSERT_TRUE(field);
  // Fit generated = p·tile + q on two samples, check every sample.
  const float t0 = tile.at(0, 0), t1 = tile.at(40, 30);
  const float g0 = field->at(0, 0), g1 = field->at(40, 30);
  ASSERT_NE(t0, t1);
  const double p = double(g1 - g0) / double(t1 - t0), q = double(g0) - p * double(t0);
  for (int j = 0; j < 65; ++j)
    for (int i = 0; i < 65; ++i) ASSERT_NEAR(p * double(tile.at(i, j)) + q, double(field->at(i, j)), 1e-3);
}

TEST(ProceduralTilesTest, HeightsStayNearTheRange) {
  const auto source = procedural(1, 129, 1);
  float lo = 1e9f, hi = -1e9f;
  for (int z = -2; z < 2; ++z) {
    for (int x = -2; x < 2; ++x) {
      const Tile t = load(*source, {x, z, 0});
      lo = std::min(lo, t.minHeight);
      hi = std::max(hi, t.maxHeight);
    }
  }
  EXPECT_GT(hi - lo, 300.0f);  // relief
  EXPECT_GT(lo, -0.05f * 1200.0f);
  EXPECT_LT(hi, 1.05f * 1200.0f);
}

TEST(ProceduralTilesTest, BadInputsGiveClearErrors) {
  ProceduralTerrainOptions o;
  o.layout.samples = 100;
  auto bad = makeProceduralTileSource(o);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("100 samples per side"), std::string::npos) << bad.error().message;
  o.layout.samples = 129;
  o.heightRange_m = -1.0f;
  ASSERT_FALSE(makeProceduralTileSource(o));
  o.heightRange_m = 1200.0f;
  o.layout.spacing_m = std::nanf("");
  ASSERT_FALSE(makeProceduralTileSource(o));

  const auto source = procedural();
  auto far = source->load({std::int64_t(1) << 40, 0, 0});
  ASSERT_FALSE(far);
  EXPECT_NE(far.error().message.find("tile (1099511627776, 0) level 0: beyond the procedural world"),
            std::string::npos)
      << far.error().message;
  auto level = source->load({0, 0, 3});
  ASSERT_FALSE(level);
  EXPECT_NE(level.error().message.find("levels 0..2"), std::string::npos) << level.error().message;
}

// A fake source: heights = 1000·x + z of the tile everywhere, optionally failing one key or held at a gate.
class FakeSource final : public TileSource {
 public:
  explicit FakeSource(int samples = 17) { layout_.samples = samples; }
  const TileLayout& layout() const override { return layout_; }
  std::string name() const override { return "fake"; }
  Result<Tile> load(const TileKey& key) const override {
    ++loads;
    if (gate.valid()) gate.wait();
    if (fail && key == *fail) return Error{"fake: " + describe(key) + ": broken"};
    Tile t;
    t.key = key;
    t.samples = layout_.samples;
    t.border = layout_.border;
    t.heights.assign(layout_.tileBytes() / sizeof(float), float(1000 * key.x + key.z));
    t.updateRange();
    return t;
  }
  TileLayout layout_;
  std::shared_future<void> gate;
  std::optional<TileKey> fail;
  mutable std::atomic<int> loads{0};
};

std::unique_ptr<TileCache> makeCache(std::shared_ptr<const TileSource> source, std::size_t tiles,
                                     int threads = 1) {
  TileCacheOptions o;
  o.capacityBytes = tiles * source->layout().tileBytes() + 100;  // not a whole tile more
  o.threads = threads;
  auto cache = TileCache::create(std::move(source), o);
  EXPECT_TRUE(cache) << cache.error().message;
  return std::move(*cache);
}

TEST(TileCacheTest, NeverAboveItsCapAlongAFlight) {
  auto source = std::make_shared<FakeSource>();
  auto cache = makeCache(source, 20, 3);
  for (int step = 0; step < 40; ++step) {
    // A 5×5 neighbourhood moving east: more wanted than the cap holds, so the list is cut.
    std::vector<TileKey> wanted;
    for (int z = -2; z <= 2; ++z)
      for (int x = -2; x <= 2; ++x) wanted.push_back({step + x, z, 0});
    cache->request(wanted);
    cache->waitUntilIdle();
    const TileCacheStats s = cache->stats();
    ASSERT_LE(s.residentBytes, cache->capacityBytes());
    ASSERT_LE(s.peakBytes, cache->capacityBytes());
    ASSERT_EQ(s.residentBytes, s.residentTiles * source->layout().tileBytes());
    ASSERT_EQ(s.wanted, 20u);
    // The first 20 wanted are resident.
    for (std::size_t k = 0; k < 20; ++k) ASSERT_TRUE(cache->resident(wanted[k])) << step << " " << k;
  }
  EXPECT_GT(cache->stats().evicted, 100u);
}

TEST(TileCacheTest, EvictsTheLeastRecentlyUsed) {
  auto source = std::make_shared<FakeSource>();
  auto cache = makeCache(source, 4);
  const TileKey a{0, 0, 0}, b{1, 0, 0}, c{2, 0, 0}, d{3, 0, 0}, e{4, 0, 0};
  for (const TileKey& k : {a, b, c, d}) {
    cache->request(std::span(&k, 1));
    cache->waitUntilIdle();
  }
  EXPECT_EQ(cache->lruOrder(), (std::vector<TileKey>{a, b, c, d}));
  ASSERT_TRUE(cache->find(a));  // a becomes the most recent
  EXPECT_EQ(cache->lruOrder(), (std::vector<TileKey>{b, c, d, a}));
  cache->request(std::span(&e, 1));
  cache->waitUntilIdle();
  EXPECT_EQ(cache->lruOrder(), (std::vector<TileKey>{c, d, a, e}));  // b went
  EXPECT_FALSE(cache->find(b));
  EXPECT_EQ(cache->find(e)->heights[0], 4000.0f);
  // A request makes its resident tiles the most recent, its first the most recent of all.
  const std::vector<TileKey> wanted{c, d};
  cache->request(wanted);
  EXPECT_EQ(cache->lruOrder(), (std::vector<TileKey>{a, e, d, c}));
  EXPECT_EQ(cache->stats().evicted, 1u);
}

TEST(TileCacheTest, LoadingDoesNotBlockTheCaller) {
  auto source = std::make_shared<FakeSource>();
  std::promise<void> release;
  source->gate = release.get_future().share();
  auto cache = makeCache(source, 8, 2);
  const std::vector<TileKey> wanted{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  // The loaders are held inside load(): every call here returns regardless (were one to wait for a load,
  // this test would hang: the gate opens only below).
  cache->request(wanted);
  for (int frame = 0; frame < 100; ++frame) {
    for (const TileKey& k : wanted) ASSERT_FALSE(cache->find(k));
    cache->request(wanted);
  }
  EXPECT_EQ(cache->stats().residentTiles, 0u);
  release.set_value();
  cache->waitUntilIdle();
  for (const TileKey& k : wanted) EXPECT_TRUE(cache->find(k));
  EXPECT_EQ(source->loads.load(), 3);  // each loaded once, though requested 101 times
}

TEST(TileCacheTest, AFailedLoadIsRememberedAndNotRetried) {
  auto source = std::make_shared<FakeSource>();
  source->fail = TileKey{1, 1, 0};
  auto cache = makeCache(source, 4);
  const std::vector<TileKey> wanted{{1, 1, 0}, {0, 0, 0}};
  cache->request(wanted);
  cache->waitUntilIdle();
  cache->request(wanted);
  cache->waitUntilIdle();
  ASSERT_TRUE(cache->failure({1, 1, 0}));
  EXPECT_EQ(*cache->failure({1, 1, 0}), "fake: tile (1, 1) level 0: broken");
  EXPECT_FALSE(cache->failure({0, 0, 0}));
  EXPECT_TRUE(cache->find({0, 0, 0}));
  EXPECT_EQ(source->loads.load(), 2);
  EXPECT_EQ(cache->stats().failed, 1u);
}

TEST(TileCacheTest, BadOptionsGiveClearErrors) {
  auto source = std::make_shared<FakeSource>();
  TileCacheOptions o;
  o.threads = 0;
  EXPECT_FALSE(TileCache::create(source, o));
  o.threads = 2;
  o.capacityBytes = 2 * source->layout().tileBytes();  // two loaders need three tiles
  auto small = TileCache::create(source, o);
  ASSERT_FALSE(small);
  EXPECT_NE(small.error().message.find("2 loader threads need at least 3"), std::string::npos)
      << small.error().message;
  EXPECT_FALSE(TileCache::create(nullptr, {}));
}

TEST(TileWindowTest, FillsMovesByWholeTilesAndNeverWaits) {
  auto source = std::make_shared<FakeSource>();
  auto cache = makeCache(source, 64, 2);
  TileWindowOptions o;
  o.tiles = 4;
  o.prefetch = 1;
  std::atomic<int> prepared{0};
  auto window = TileWindow::create(*cache, o, [&](const WindowContents& w) -> Result<std::shared_ptr<void>> {
    ++prepared;
    return std::shared_ptr<void>(std::make_shared<float>(w.field->at(0, 0)));
  });
  ASSERT_TRUE(window) << window.error().message;
  TileWindow& w = **window;
  const double extent = 16 * 10.0;  // 17 samples at 10 m
  ASSERT_TRUE(w.fill({0.5 * extent, 0.5 * extent}));
  const WindowContents* c = &w.current();
  ASSERT_EQ(c->field->width(), 4 * 16 + 1);
  EXPECT_EQ(c->first, (TileKey{-2, -2, 0}));
  EXPECT_EQ(c->origin_m, glm::dvec2(-2 * extent, -2 * extent));
  EXPECT_EQ(c->field->at(0, 0), -2000.0f - 2.0f);
  EXPECT_EQ(c->field->at(c->field->width() - 1, 20), 1000.0f - 1.0f);  // tile (1, -1)'s last column
  EXPECT_EQ(*std::static_pointer_cast<float>(c->prepared), -2002.0f);
  EXPECT_FALSE(w.update({0.9 * extent, 0.5 * extent}));  // still in the centre tile
  EXPECT_EQ(prepared.load(), 1);

  // One tile east: its tiles are in the prefetch ring, so the next window is prepared off this thread and
  // made current by a later update.
  cache->waitUntilIdle();
  const std::shared_ptr<const Heightfield> old = c->field;
  EXPECT_FALSE(w.update({1.2 * extent, 0.5 * extent}));
  EXPECT_EQ(w.current().field, old);  // unchanged until the worker is done
  w.waitForPending();
  EXPECT_TRUE(w.update({1.2 * extent, 0.5 * extent}));
  EXPECT_EQ(w.current().first, (TileKey{-1, -2, 0}));
  EXPECT_EQ(w.current().origin_m.x, -1 * extent);
  EXPECT_EQ(w.current().field->at(0, 0), -1000.0f - 2.0f);
  EXPECT_EQ(old->at(0, 0), -2002.0f);  // the old window's field lives on in its holder
  EXPECT_EQ(w.shifts(), 1u);
  EXPECT_EQ(prepared.load(), 2);

  // A jump far away: its tiles are not resident, the window stays and every call returns at once.
  cache->waitUntilIdle();  // (the loaders are idle before the gate changes)
  std::promise<void> release;
  source->gate = release.get_future().share();
  for (int frame = 0; frame < 50; ++frame) EXPECT_FALSE(w.update({50.5 * extent, 0.5 * extent}));
  EXPECT_EQ(w.current().first, (TileKey{-1, -2, 0}));
  release.set_value();
  cache->waitUntilIdle();
  EXPECT_FALSE(w.update({50.5 * extent, 0.5 * extent}));  // starts the worker
  w.waitForPending();
  EXPECT_TRUE(w.update({50.5 * extent, 0.5 * extent}));
  EXPECT_EQ(w.current().first, (TileKey{48, -2, 0}));
}

TEST(TileWindowTest, AFailedTileIsTheFillsError) {
  auto source = std::make_shared<FakeSource>();
  source->fail = TileKey{0, 0, 0};
  auto cache = makeCache(source, 64, 2);
  auto window = TileWindow::create(*cache, {4, 1, 0});
  ASSERT_TRUE(window);
  Status s = (*window)->fill({5.0, 5.0});
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "fake: tile (0, 0) level 0: broken");
}

TEST(TileWindowTest, BadOptionsGiveClearErrors) {
  auto cache = makeCache(std::make_shared<FakeSource>(), 20);
  EXPECT_FALSE(TileWindow::create(*cache, {1, 0, 0}));
  EXPECT_FALSE(TileWindow::create(*cache, {4, 0, 5}));
  auto big = TileWindow::create(*cache, {4, 1, 0});  // 36 tiles, the cache holds 20
  ASSERT_FALSE(big);
  EXPECT_NE(big.error().message.find("need 36 tiles"), std::string::npos) << big.error().message;
}

}  // namespace
}  // namespace krajina
