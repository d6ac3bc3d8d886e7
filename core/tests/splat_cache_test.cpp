// The splat cache's layout (core/splat_cache.h): the toroidal windows' stale rectangles and the schedule,
// checked against a brute-force cache that records which world texel each address holds.
#include "krajina/core/splat_cache.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>

namespace krajina {
namespace {

// One slot's addresses, each holding the world texel last written there (or none).
struct BruteSlot {
  int n;
  std::vector<glm::ivec2> world;
  std::vector<bool> written;
  explicit BruteSlot(int size)
      : n(size),
        world(std::size_t(size) * std::size_t(size)),
        written(std::size_t(size) * std::size_t(size)) {}
  std::size_t at(glm::ivec2 a) const { return std::size_t(a.y) * std::size_t(n) + std::size_t(a.x); }
  // Writes a world rectangle through its toroidal pieces; returns the addresses written.
  std::size_t write(const TexelRect& r) {
    std::vector<ToroidalPiece> pieces;
    splatCacheToroidal(n, r, pieces);
    EXPECT_LE(pieces.size(), 4u);
    std::size_t count = 0;
    for (const ToroidalPiece& p : pieces) {
      EXPECT_GE(p.address.lo.x, 0);
      EXPECT_GE(p.address.lo.y, 0);
      EXPECT_LE(p.address.hi.x, n);
      EXPECT_LE(p.address.hi.y, n);
      for (int y = p.address.lo.y; y < p.address.hi.y; ++y)
        for (int x = p.address.lo.x; x < p.address.hi.x; ++x) {
          world[at({x, y})] = glm::ivec2(x, y) - p.address.lo + p.world_lo;
          written[at({x, y})] = true;
          ++count;
        }
    }
    return count;
  }
  // Every texel of the window at `o` is where toroidal addressing puts it.
  bool holds(glm::ivec2 o) const {
    for (int y = o.y; y < o.y + n; ++y)
      for (int x = o.x; x < o.x + n; ++x) {
        const glm::ivec2 a(x & (n - 1), y & (n - 1));
        if (!written[at(a)] || world[at(a)] != glm::ivec2(x, y)) return false;
      }
    return true;
  }
};

TEST(SplatCacheTest, BadParametersAreRejected) {
  EXPECT_TRUE(SplatCacheLayout::make({}).ok());
  EXPECT_FALSE(SplatCacheLayout::make({1000, 9, 0.01, 8}).ok());  // not a power of two
  EXPECT_FALSE(SplatCacheLayout::make({8, 9, 0.01, 1}).ok());     // too small
  EXPECT_FALSE(SplatCacheLayout::make({8192, 9, 0.01, 8}).ok());  // too large
  EXPECT_FALSE(SplatCacheLayout::make({1024, 0, 0.01, 8}).ok());
  EXPECT_FALSE(SplatCacheLayout::make({1024, 17, 0.01, 8}).ok());
  EXPECT_FALSE(SplatCacheLayout::make({1024, 9, 0.0, 8}).ok());
  EXPECT_FALSE(SplatCacheLayout::make({1024, 9, -1.0, 8}).ok());
  EXPECT_FALSE(SplatCacheLayout::make({1024, 9, std::nan(""), 8}).ok());
  EXPECT_FALSE(SplatCacheLayout::make({1024, 9, 0.01, 3}).ok());    // snap not a power of two
  EXPECT_FALSE(SplatCacheLayout::make({1024, 9, 0.01, 512}).ok());  // snap over n / 4
  const auto bad = SplatCacheLayout::make({1000, 9, 0.01, 8});
  EXPECT_NE(bad.error().message.find("texels 1000"), std::string::npos) << bad.error().message;
}

TEST(SplatCacheTest, WindowsAreCentredOnTheCameraAndSnapped) {
  const auto l = SplatCacheLayout::make({64, 4, 0.5, 4});
  ASSERT_TRUE(l.ok());
  EXPECT_DOUBLE_EQ(l->texel_m(3), 4.0);
  // Camera at 10.3 m: level 0 texel 20, snapped down to 20, minus n/2.
  EXPECT_EQ(l->origin(0, {10.3, -10.3}), glm::ivec2(20 - 32, -24 - 32));
  // Level 1 (1 m): texel 10 -> 8.
  EXPECT_EQ(l->origin(1, {10.3, 0.0}).x, 8 - 32);
  for (double c : {-1000.7, -3.2, 0.0, 0.1, 77.7, 12345.6})
    for (int level = 0; level < 4; ++level) {
      const glm::ivec2 o = l->origin(level, {c, c});
      const double t = l->texel_m(level);
      // The camera lies within snap texels of the window's centre.
      EXPECT_GE(c / t, o.x + 32 - 1e-9);
      EXPECT_LT(c / t, o.x + 32 + 4);
      EXPECT_EQ(o.x % 4, 0);
    }
}

TEST(SplatCacheTest, TheActiveLevelsFollowTheCamerasHeight) {
  const auto l = SplatCacheLayout::make({1024, 9, 1.0 / 128.0, 8});
  ASSERT_TRUE(l.ok());
  const double k = 0.0016;                // a 720p pixel at 60° of field
  EXPECT_EQ(l->firstLevel(1.8, k), 0);    // 3 mm footprint: the finest level
  EXPECT_EQ(l->firstLevel(200.0, k), 5);  // 0.32 m: 0.25 m texels
  EXPECT_EQ(l->firstLevel(-5.0, k), 0);
  EXPECT_EQ(l->firstLevel(std::nan(""), k), 0);
  // Looking no steeper than 30° down from 200 m: the nearest ground's footprint is 4× the one below.
  EXPECT_EQ(l->firstLevel(200.0, k, 0.5235987755982988), 7);
  // Looking up: as if at 10° down, not infinitely coarse.
  EXPECT_EQ(l->firstLevel(1.8, k, -0.3), l->firstLevel(1.8, k, 0.17453292519943295));
  EXPECT_EQ(l->firstLevel(200.0, k, 3.0), 5);  // past straight down: straight down
  // With hysteresis: a camera hovering across level 5's lower boundary (a 0.25 m footprint, at 156 m) keeps
  // level 5 within the margin, where the plain level flips; a larger descent or climb moves it.
  const double down = 1.5707963267948966;
  const double at_5 = 0.25 / k;
  int kept = 5, flips = 0, plain_flips = 0;
  for (int i = 0; i < 40; ++i) {
    const double h = at_5 * (i % 2 == 0 ? 0.9 : 1.1);  // levels 4.85 and 5.14
    const int next = l->firstLevel(h, k, down, kept, 0.3);
    flips += next != kept;
    kept = next;
    plain_flips += l->firstLevel(h, k, down) != l->firstLevel(at_5 * (i % 2 == 0 ? 1.1 : 0.9), k, down);
  }
  EXPECT_EQ(flips, 0);
  EXPECT_EQ(kept, 5);
  EXPECT_EQ(plain_flips, 40);
  EXPECT_EQ(l->firstLevel(at_5 * 0.7, k, down, 5, 0.3), 4);  // level 4.49: past the margin
  EXPECT_EQ(l->firstLevel(at_5 * 2.6, k, down, 5, 0.3), 6);  // level 6.38
  EXPECT_EQ(l->firstLevel(200.0, k, down, -1, 0.3), l->firstLevel(200.0, k));
  // Level 8's half window, 512 · 2 m, reaches 1 km; no more than slots levels.
  EXPECT_EQ(l->lastLevel(0, 1000.0), 8);
  EXPECT_EQ(l->lastLevel(5, 1000.0), 8);
  EXPECT_EQ(l->lastLevel(0, 1e6), 8);
  EXPECT_EQ(l->lastLevel(9, 1000.0), 9);
}

// After any sequence of moves, the stale rectangles rewrite exactly the addresses whose world texel changed,
// and the slot then holds the new window (a brute-force rebuild of the window agrees texel for texel).
TEST(SplatCacheTest, StaleRectanglesCoverExactlyTheTexelsThatChanged) {
  const int n = 16;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> small(-5, 5), big(-40, 40), kind(0, 5);
  BruteSlot slot(n);
  glm::ivec2 o(-3, 5);
  slot.write({o, o + n});
  ASSERT_TRUE(slot.holds(o));
  for (int step = 0; step < 400; ++step) {
    const int k = kind(rng);
    const glm::ivec2 to = o + (k == 0   ? glm::ivec2(big(rng), big(rng))
                               : k == 1 ? glm::ivec2(small(rng), 0)
                               : k == 2 ? glm::ivec2(0, small(rng))
                                        : glm::ivec2(small(rng), small(rng)));
    // Brute force: the addresses whose world texel differs between the windows.
    std::set<std::tuple<int, int>> changed;
    for (int y = to.y; y < to.y + n; ++y)
      for (int x = to.x; x < to.x + n; ++x) {
        const glm::ivec2 a(x & (n - 1), y & (n - 1));
        const glm::ivec2 was = slot.world[slot.at(a)];
        if (was != glm::ivec2(x, y)) changed.insert({a.x, a.y});
      }
    std::vector<TexelRect> rects;
    splatCacheStaleRects(n, o, to, rects);
    EXPECT_LE(rects.size(), 2u);
    std::set<std::tuple<int, int>> written;
    std::size_t count = 0;
    for (const TexelRect& r : rects) {
      std::vector<ToroidalPiece> pieces;
      splatCacheToroidal(n, r, pieces);
      for (const ToroidalPiece& p : pieces)
        for (int y = p.address.lo.y; y < p.address.hi.y; ++y)
          for (int x = p.address.lo.x; x < p.address.hi.x; ++x) written.insert({x, y});
      count += slot.write(r);
    }
    EXPECT_EQ(written, changed) << "step " << step;
    EXPECT_EQ(count, changed.size()) << "step " << step << ": a texel written twice";
    o = to;
    ASSERT_TRUE(slot.holds(o)) << "step " << step;
  }
}

// The schedule, run along random flights with and without a budget: a slot it calls valid holds exactly its
// window, the texels it plans never exceed the budget, the coarse levels come first, and a camera that
// stops is caught up with.
TEST(SplatCacheTest, TheScheduleKeepsEveryValidSlotExactAndWithinItsBudget) {
  const auto layout = SplatCacheLayout::make({32, 4, 0.25, 2});
  ASSERT_TRUE(layout.ok());
  for (std::size_t budget : {std::size_t(0), std::size_t(200), std::size_t(40)}) {
    SCOPED_TRACE(budget);
    SplatCacheSchedule schedule(*layout);
    std::vector<BruteSlot> brute(4, BruteSlot(32));
    std::vector<int> brute_level(4, -1);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> step(-3.0, 3.0), jump(-60.0, 60.0);
    std::uniform_int_distribution<int> first_dist(0, 3), kind(0, 9);
    glm::dvec2 c(5.0, -7.0);
    int first = 0;
    for (int frame = 0; frame < 600; ++frame) {
      const int k = kind(rng);
      if (frame < 300) {
        c += k == 0 ? glm::dvec2(jump(rng), jump(rng)) : glm::dvec2(step(rng), step(rng));
        if (k == 1) first = first_dist(rng);
      }
      std::vector<SplatCacheSchedule::Fill> fills;
      const std::size_t planned = schedule.plan(c, first, first + 3, budget, fills);
      std::size_t sum = 0;
      int previous_level = 1 << 20;
      for (const auto& f : fills) {
        EXPECT_LE(f.level, previous_level);  // coarse first
        previous_level = f.level;
        EXPECT_EQ(f.slot, f.level % 4);
        EXPECT_LE(f.world.hi.x - f.world.lo.x, 32);
        EXPECT_LE(f.world.hi.y - f.world.lo.y, 32);
        if (brute_level[std::size_t(f.slot)] != f.level) {
          brute[std::size_t(f.slot)] = BruteSlot(32);
          brute_level[std::size_t(f.slot)] = f.level;
        }
        sum += brute[std::size_t(f.slot)].write(f.world);
      }
      EXPECT_EQ(sum, planned);
      if (budget > 0) {
        EXPECT_LE(planned, std::max<std::size_t>(budget, 32));
      }
      for (int s = 0; s < 4; ++s) {
        const auto& sl = schedule.slot(s);
        if (!sl.valid) continue;
        EXPECT_EQ(brute_level[std::size_t(s)], sl.level);
        EXPECT_TRUE(brute[std::size_t(s)].holds(sl.origin)) << "frame " << frame << " slot " << s;
      }
    }
    // The camera stood still for 300 frames: every active level is valid, at its window around it.
    for (int level = first; level < first + 4; ++level) {
      const auto& sl = schedule.slot(level % 4);
      EXPECT_TRUE(sl.valid) << level;
      EXPECT_EQ(sl.level, level);
      EXPECT_EQ(sl.origin, layout->origin(level, c));
    }
    // Invalidated: nothing valid, and the next plan refills.
    schedule.invalidate();
    for (int s = 0; s < 4; ++s) EXPECT_FALSE(schedule.slot(s).valid);
  }
}

TEST(SplatCacheTest, AnUnlimitedPlanFillsEveryLevelAtOnceAndAStillCameraCostsNothing) {
  const auto layout = SplatCacheLayout::make({64, 5, 0.5, 4});
  ASSERT_TRUE(layout.ok());
  SplatCacheSchedule schedule(*layout);
  std::vector<SplatCacheSchedule::Fill> fills;
  EXPECT_EQ(schedule.plan({100.0, 100.0}, 1, 3, 0, fills), 3u * 64u * 64u);
  for (int level = 1; level <= 3; ++level) EXPECT_TRUE(schedule.slot(level % 5).valid);
  EXPECT_FALSE(schedule.slot(0).valid);
  fills.clear();
  EXPECT_EQ(schedule.plan({100.0, 100.0}, 1, 3, 0, fills), 0u);
  EXPECT_TRUE(fills.empty());
  // 4 m east: one snap step (4 texels) at levels 1 (1 m: 100 -> 104) and 2 (2 m: texel 50 -> 52, snapped
  // 48 -> 52); none at level 3 (4 m: 25 -> 26, snapped 24 both).
  EXPECT_EQ(schedule.plan({104.0, 100.0}, 1, 3, 0, fills), 2u * 4u * 64u);
  ASSERT_EQ(fills.size(), 2u);
  EXPECT_EQ(fills[0].level, 2);
  EXPECT_EQ(fills[1].level, 1);
}

TEST(SplatCacheTest, ALevelTheCameraOutrunsIsNotFilledUntilItSlowsDown) {
  // 64 texels a side, levels of 0.5, 1, 2, 4 and 8 m; a budget of 44 rows a frame. At 40 m a frame the
  // three coarse levels move 20, 10 and 5 texels a frame (at most 44 rows together) and stay valid; the two
  // finest (80 and 40 texels a frame) cannot keep up: each must be refilled whole, in more frames than the
  // camera takes to leave it, so they are left invalid and get nothing.
  const auto layout = SplatCacheLayout::make({64, 5, 0.5, 4});
  ASSERT_TRUE(layout.ok());
  const std::size_t budget = 64 * 44;
  SplatCacheSchedule schedule(*layout);
  std::vector<SplatCacheSchedule::Fill> fills;
  glm::dvec2 c(1000.0, 500.0);
  for (int frame = 0; frame < 20; ++frame) {  // still: everything fills
    fills.clear();
    schedule.plan(c, 0, 4, budget, fills);
  }
  for (int level = 0; level <= 4; ++level) EXPECT_TRUE(schedule.slot(level).valid) << level;
  for (int frame = 0; frame < 60; ++frame) {
    c.x += 40.0;
    fills.clear();
    const std::size_t planned = schedule.plan(c, 0, 4, budget, fills);
    if (frame < 10) continue;
    // Only the coarse levels' moves (20 + 12 + 8 columns at most): the rest of the budget is not spent.
    EXPECT_LE(planned, std::size_t(64 * 40)) << "frame " << frame;
    for (const auto& f : fills) EXPECT_GE(f.level, 2) << "frame " << frame;
    for (int level = 2; level <= 4; ++level) {
      const auto& sl = schedule.slot(level);
      EXPECT_TRUE(sl.valid) << "frame " << frame << " level " << level;
      EXPECT_EQ(sl.origin, layout->origin(level, c)) << "frame " << frame << " level " << level;
    }
    for (int level = 0; level <= 1; ++level) EXPECT_FALSE(schedule.slot(level).valid) << level;
  }
  // Stopped: the finest levels come back within a few frames, at the camera's window.
  for (int frame = 0; frame < 10; ++frame) {
    fills.clear();
    schedule.plan(c, 0, 4, budget, fills);
  }
  for (int level = 0; level <= 4; ++level) {
    EXPECT_TRUE(schedule.slot(level).valid) << level;
    EXPECT_EQ(schedule.slot(level).origin, layout->origin(level, c)) << level;
  }
}

TEST(SplatCacheTest, ALevelTheCameraDoesNotOutrunFillsAndStaysValidAtSpeed) {
  // The same cache at 3.9 m a frame, from nothing: the finest level's refill (two frames of the budget's 44
  // rows) ends 15.6 texels off the camera, within n/4 = 16, so it is started and, though the coarser levels
  // take part of each frame's rows and the windows move in snapped steps, finished; then every level moves
  // with the camera (at most 16 rows a frame together) and stays valid.
  const auto layout = SplatCacheLayout::make({64, 5, 0.5, 4});
  ASSERT_TRUE(layout.ok());
  SplatCacheSchedule schedule(*layout);
  std::vector<SplatCacheSchedule::Fill> fills;
  glm::dvec2 c(1000.0, 500.0);
  int all_valid_from = -1;
  for (int frame = 0; frame < 60; ++frame) {
    c += glm::dvec2(3.9, 0.7);
    fills.clear();
    schedule.plan(c, 0, 4, 64 * 44, fills);
    bool all = true;
    for (int level = 0; level <= 4; ++level) all = all && schedule.slot(level).valid;
    if (all && all_valid_from < 0) all_valid_from = frame;
    if (all_valid_from >= 0) {
      EXPECT_TRUE(all) << "frame " << frame;
    }
  }
  EXPECT_GE(all_valid_from, 0);
  EXPECT_LE(all_valid_from, 12);  // 5 × 64 rows at 44 a frame, plus the moves
}

}  // namespace
}  // namespace krajina
