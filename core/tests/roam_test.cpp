// ROAM (roam.h): the diamonds, the error map against brute force and by hand, the force split, the two ways
// to adapt, and the contract of every LOD method (watertight, measured error ≤ τ).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "krajina/core/lod_checks.h"
#include "krajina/core/mesh_stream.h"
#include "krajina/core/roam.h"
#include "krajina/core/views.h"
#include "lod_test_support.h"

namespace krajina {
namespace {

using testing::landscape;
using testing::randomCamera;
using testing::triangleSet;

Heightfield roughField(int size, unsigned seed) {
  Heightfield f(size, size, 2.0f);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-1.0f, 1.0f);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i)
      f.at(i, j) = 20.0f * std::sin(float(i) * 0.3f) * std::cos(float(j) * 0.2f) + 3.0f * noise(rng);
  f.updateRange();
  return f;
}

LodConfig config(LodConfig::RoamMode mode, int segments = 4, float morph = 0.25f) {
  LodConfig c;
  c.roamMode = mode;
  c.roamSegments = segments;
  c.roamMorphFraction = morph;
  return c;
}

TriangleMesh drawn(RoamLod& m, const View& view, float error_px) {
  return testing::drawnMesh(m, view, error_px);
}

// ---- The diamonds ----

TEST(RoamTest, EverySampleButTheCornersIsOneDiamondLinkedToItsParentsAndChildren) {
  const int n = 4, size = 1 << n;
  int diamonds = 0;
  for (int j = 0; j <= size; ++j) {
    for (int i = 0; i <= size; ++i) {
      const RoamDiamond d = roamDiamond(i, j, n);
      const bool corner = (i == 0 || i == size) && (j == 0 || j == size);
      ASSERT_EQ(d.valid, !corner) << i << "," << j;
      if (!d.valid) continue;
      ++diamonds;
      // Its hypotenuse's midpoint is the centre; the apexes lie at h (edge) or h·√2 (square) across it.
      EXPECT_EQ(d.end[0] + d.end[1], 2 * d.centre);
      ASSERT_GE(d.apexes, 1);
      for (int a = 0; a < d.apexes; ++a) {
        const RoamDiamond p = roamDiamond(d.apex[a].x, d.apex[a].y, n);
        if (!p.valid) continue;  // a base triangle's apex: a map corner
        EXPECT_EQ(p.depth, d.depth - 1);
        bool linked = false;
        for (int c = 0; c < p.children; ++c) linked |= p.child[c] == d.centre;
        EXPECT_TRUE(linked) << "parent " << p.centre.x << "," << p.centre.y << " of " << i << "," << j;
      }
      for (int c = 0; c < d.children; ++c) {
        const RoamDiamond ch = roamDiamond(d.child[c].x, d.child[c].y, n);
        ASSERT_TRUE(ch.valid);
        bool linked = false;
        for (int a = 0; a < ch.apexes; ++a) linked |= ch.apex[a] == d.centre;
        EXPECT_TRUE(linked);
      }
      EXPECT_EQ(d.children, d.depth == 2 * n - 1 ? 0 : 2 * d.apexes);
    }
  }
  EXPECT_EQ(diamonds, (size + 1) * (size + 1) - 4);
  EXPECT_EQ(roamDiamond(size / 2, size / 2, n).depth, 0);
}

// ---- The error map ----

// Worked by hand (all heights 0 but h(1,0) = 2, h(2,2) = 4, h(3,3) = 1; e = |δ| + max over the children):
//   (1,0) edge along x, ends (0,0),(2,0): δ = 2                          -> 2
//   (3,2) edge along x, ends (2,2),(4,2): δ = −2                         -> 2
//   (3,3) square, main diagonal (2,2)-(4,4): δ = 1 − 2 = −1; children (2,3) 2, (4,3) 0, (3,2) 2, (3,4) 0 -> 3
//   (1,1) square, main diagonal (0,0)-(2,2): δ = −2; children (1,0) 2, (0,1) 0, (2,1) 2, (1,2) 2           ->
//   4 (3,1) square, other diagonal (4,0)-(2,2): δ = −2; children (2,1) 2, (4,1) 0, (3,0) 0, (3,2) 2 -> 4
//   (2,0) edge of level 1, ends (0,0),(4,0): δ = 0; children (1,1) 4, (3,1) 4                             ->
//   4 (2,2) the root, ends (0,0),(4,4): δ = 4; children (2,0) 4, (0,2) 4, (4,2) 4, (2,4) 4 -> 8
// The root's triangles are flat at 0 and the true error is 4 (at the centre): the bound is conservative, not
// tight.
TEST(RoamTest, ErrorMapOfAFiveByFiveByHand) {
  Heightfield f(5, 5, 1.0f);
  f.at(1, 0) = 2.0f, f.at(2, 2) = 4.0f, f.at(3, 3) = 1.0f;
  f.updateRange();
  Result<RoamErrorMap> map = buildRoamErrorMap(f);
  ASSERT_TRUE(map.ok());
  const float q = map->errorQuantum_m;
  const std::tuple<int, int, float> expected[] = {{1, 0, 2.0f}, {3, 2, 2.0f}, {3, 3, 3.0f}, {1, 1, 4.0f},
                                                  {3, 1, 4.0f}, {2, 0, 4.0f}, {2, 2, 8.0f}, {4, 3, 0.0f}};
  for (const auto& [i, j, e] : expected) {
    EXPECT_GE(map->bound_m(i, j), e) << i << "," << j;
    EXPECT_LE(map->bound_m(i, j), e + 2.0f * q) << i << "," << j;
  }
  // Height intervals: the root's holds the whole map; (1,0)'s its own triangle's corners (0..2).
  EXPECT_LE(map->low_m(2, 2), 0.0f);
  EXPECT_GE(map->high_m(2, 2), 4.0f);
  EXPECT_LE(map->low_m(1, 0), 0.0f);
  EXPECT_GE(map->high_m(1, 0), 2.0f);
  EXPECT_LT(map->high_m(1, 0), 2.1f);
}

// Against brute force: for every diamond's triangles, the largest distance between a sample inside and the
// triangle's plane is within the bound, every sample inside lies within the interval, and each child's bound
// and interval lie within its parents'.
TEST(RoamTest, ErrorMapIsConservativeAndNestedAgainstBruteForce) {
  for (const int size : {9, 17, 33}) {
    const Heightfield f = roughField(size, unsigned(size));
    Result<RoamErrorMap> map = buildRoamErrorMap(f);
    ASSERT_TRUE(map.ok());
    const int n = map->levels;
    double worst_ratio = 0.0;
    for (int j = 0; j < size; ++j) {
      for (int i = 0; i < size; ++i) {
        const RoamDiamond d = roamDiamond(i, j, n);
        if (!d.valid) continue;
        const float bound = map->bound_m(i, j);
        for (int a = 0; a < d.apexes; ++a) {
          const glm::vec2 p0(d.apex[a]), p1(d.end[0]), p2(d.end[1]);
          const float h0 = f.at(d.apex[a].x, d.apex[a].y), h1 = f.at(d.end[0].x, d.end[0].y),
                      h2 = f.at(d.end[1].x, d.end[1].y);
          const float area = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
          for (int y = 0; y < size; ++y) {
            for (int x = 0; x < size; ++x) {
              const glm::vec2 p{float(x), float(y)};
              const float w1 = ((p.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p.y - p0.y)) / area;
              const float w2 = ((p1.x - p0.x) * (p.y - p0.y) - (p.x - p0.x) * (p1.y - p0.y)) / area;
              if (w1 < -1e-6f || w2 < -1e-6f || w1 + w2 > 1.0f + 1e-6f) continue;
              const float plane = (1.0f - w1 - w2) * h0 + w1 * h1 + w2 * h2,
                          err = std::abs(f.at(x, y) - plane);
              EXPECT_LE(err, bound + 1e-4f) << "diamond " << i << "," << j << " at " << x << "," << y;
              EXPECT_GE(f.at(x, y), map->low_m(i, j) - 1e-4f);
              EXPECT_LE(f.at(x, y), map->high_m(i, j) + 1e-4f);
              if (bound > 0.0f) worst_ratio = std::max(worst_ratio, double(err / bound));
            }
          }
        }
        for (int c = 0; c < d.children; ++c) {
          const glm::ivec2 ch = d.child[c];
          EXPECT_LE(map->bound_m(ch.x, ch.y), bound);
          EXPECT_GE(map->low_m(ch.x, ch.y), map->low_m(i, j));
          EXPECT_LE(map->high_m(ch.x, ch.y), map->high_m(i, j));
        }
      }
    }
    // Not vacuous: somewhere the bound is nearly reached.
    EXPECT_GT(worst_ratio, 0.5) << size;
  }
}

// The row-wise builder, with SSE2 and without, against the recurrence written per diamond (roamDiamond,
// finest depth first): the same bounds and intervals, bit for bit (the same float expressions in the same
// order, so vectorising must not change a quantum); the state bytes start at zero.
TEST(RoamTest, ErrorMapRowPassesEqualTheRecurrencePerDiamond) {
  for (const int size : {5, 17, 65, 257}) {
    const Heightfield f = roughField(size, unsigned(size) + 7u);
    Result<RoamErrorMap> map = buildRoamErrorMap(f), scalar = buildRoamErrorMapScalar(f);
    ASSERT_TRUE(map.ok() && scalar.ok());
    const int n = map->levels;
    const auto heights = f.heights();
    const auto [lo_it, hi_it] = std::minmax_element(heights.begin(), heights.end());
    const double hq = std::max(1e-3, double(*hi_it) - double(*lo_it)) / 65000.0;
    const float base = float(double(*lo_it) - 4.0 * hq), inv = float(1.0 / hq);
    std::vector<float> bound(heights.size(), 0.0f);
    std::vector<int> low(heights.size(), 0), high(heights.size(), 0);
    for (int depth = 2 * n - 1; depth >= 0; --depth)
      for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
          const RoamDiamond d = roamDiamond(i, j, n);
          if (!d.valid || d.depth != depth) continue;
          const std::size_t c = map->index(i, j);
          const float delta =
              f.at(i, j) - 0.5f * (f.at(d.end[0].x, d.end[0].y) + f.at(d.end[1].x, d.end[1].y));
          float e = 0.0f;
          int lo = 0xFFFF, hi = 0;
          if (d.children == 0) {
            float mn = std::min({f.at(i, j), f.at(d.end[0].x, d.end[0].y), f.at(d.end[1].x, d.end[1].y)});
            float mx = std::max({f.at(i, j), f.at(d.end[0].x, d.end[0].y), f.at(d.end[1].x, d.end[1].y)});
            for (int a = 0; a < d.apexes; ++a)
              mn = std::min(mn, f.at(d.apex[a].x, d.apex[a].y)),
              mx = std::max(mx, f.at(d.apex[a].x, d.apex[a].y));
            lo = int((mn - base) * inv - 0.05f), hi = int((mx - base) * inv + 0.05f) + 1;
          }
          for (int k = 0; k < d.children; ++k) {
            const std::size_t ch = map->index(d.child[k].x, d.child[k].y);
            e = std::max(e, bound[ch]), lo = std::min(lo, low[ch]), hi = std::max(hi, high[ch]);
          }
          bound[c] = std::abs(delta) + e, low[c] = lo, high[c] = hi;
        }
    const float max_bound = *std::max_element(bound.begin(), bound.end());
    const float inv_eq = float(1.0 / std::max(1e-6, double(max_bound) / 65000.0));
    int compared = 0;
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        if (!roamDiamond(i, j, n).valid) continue;
        const std::size_t c = map->index(i, j);
        const int error = bound[c] > 0.0f ? int(bound[c] * inv_eq + 0.05f) + 1 : 0;
        ASSERT_EQ(map->entries[c].error, error) << size << ": " << i << "," << j;
        ASSERT_EQ(map->entries[c].low, low[c]) << size << ": " << i << "," << j;
        ASSERT_EQ(map->entries[c].high, high[c]) << size << ": " << i << "," << j;
        ASSERT_EQ(scalar->entries[c].error, error) << size << ": " << i << "," << j;
        ASSERT_EQ(scalar->entries[c].low, low[c]) << size << ": " << i << "," << j;
        ASSERT_EQ(scalar->entries[c].high, high[c]) << size << ": " << i << "," << j;
        ASSERT_EQ(map->entries[c].split | map->entries[c].stamp, 0);
        ++compared;
      }
    EXPECT_EQ(compared, size * size - 4);
  }
}

TEST(RoamTest, RefusesMapsThatAreNotASquareOfTwoToTheNPlusOne) {
  for (const auto& [w, h] : {std::pair{6, 6}, std::pair{17, 33}, std::pair{2, 2}, std::pair{100, 100}}) {
    Result<RoamErrorMap> map = buildRoamErrorMap(Heightfield(w, h, 1.0f));
    ASSERT_FALSE(map.ok());
    EXPECT_NE(map.error().message.find(std::to_string(w) + "x" + std::to_string(h)), std::string::npos)
        << map.error().message;
  }
  RoamLod m;
  const Heightfield f = roughField(33, 1);
  LodConfig c;
  for (int bad : {0, 3, 64}) {
    c.roamSegments = bad;
    EXPECT_FALSE(m.build(f, c).ok()) << bad;
  }
  c.roamSegments = 4;
  c.roamMorphFraction = 0.95f;
  EXPECT_FALSE(m.build(f, c).ok());
  c.roamMorphFraction = 0.25f;
  c.roamTriangleTarget = -1;
  EXPECT_FALSE(m.build(f, c).ok());
  c.roamTriangleTarget = 0;
  EXPECT_TRUE(m.build(f, c).ok());
  auto named = makeLodMethod("roam");
  ASSERT_TRUE(named.ok());
  EXPECT_EQ((*named)->name(), "roam");
}

// ---- The bintree ----

TEST(RoamTest, ForceSplitLeavesAConformingMesh) {
  const Heightfield f = roughField(65, 3);
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> coord(0, 64);
  RoamLod m;
  ASSERT_TRUE(m.build(f, config(LodConfig::RoamMode::Rebuild, 1)).ok());
  int deep = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int i = coord(rng), j = coord(rng);
    if (!roamDiamond(i, j, 6).valid) continue;
    m.forceSplit(i, j);
    ASSERT_TRUE(m.isSplit(i, j));
    deep += roamDiamond(i, j, 6).depth > 8;
    // Every split diamond's parents are split.
    for (int y = 0; y <= 64; ++y)
      for (int x = 0; x <= 64; ++x) {
        if (!m.isSplit(x, y)) continue;
        const RoamDiamond d = roamDiamond(x, y, 6);
        for (int a = 0; a < d.apexes; ++a)
          if (roamDiamond(d.apex[a].x, d.apex[a].y, 6).valid) {
            ASSERT_TRUE(m.isSplit(d.apex[a].x, d.apex[a].y));
          }
      }
    TriangleMesh mesh;
    m.writeMesh(mesh);
    const WatertightReport r = checkWatertight(mesh, f);
    ASSERT_TRUE(r.watertight()) << "trial " << trial << ": open " << r.openEdges << ", T " << r.tJunctions;
    EXPECT_EQ(r.degenerate, 0u);
    double area = 0.0;
    for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
      const glm::vec3 a = mesh.positions[mesh.indices[k]], b = mesh.positions[mesh.indices[k + 1]],
                      c = mesh.positions[mesh.indices[k + 2]];
      const double cross = glm::cross(b - a, c - a).y;
      ASSERT_GT(cross, 0.0) << "a triangle faces down";
      area += 0.5 * cross;
    }
    EXPECT_NEAR(area, double(f.extentX()) * f.extentZ(), 1e-3);
  }
  EXPECT_GT(deep, 10);
  // Merging back in reverse order of depth empties the tree; a diamond with a split child refuses.
  bool refused = false;
  for (int y = 0; y <= 64; ++y)
    for (int x = 0; x <= 64; ++x)
      if (m.isSplit(x, y) && roamDiamond(x, y, 6).depth == 0) refused = !m.merge(x, y);
  EXPECT_TRUE(refused);
  for (int depth = 11; depth >= 0; --depth)
    for (int y = 0; y <= 64; ++y)
      for (int x = 0; x <= 64; ++x)
        if (m.isSplit(x, y) && roamDiamond(x, y, 6).depth == depth) {
          EXPECT_TRUE(m.merge(x, y));
        }
  EXPECT_EQ(m.splitDiamonds(), 0u);
  TriangleMesh mesh;
  m.writeMesh(mesh);
  EXPECT_EQ(mesh.indices.size(), 6u);  // the two base triangles of one segment
}

TEST(RoamTest, SegmentsAreTheCoarsestMesh) {
  const Heightfield f(65, 65, 1.0f);  // flat: nothing splits but the segments
  for (int segments : {1, 2, 4, 8}) {
    RoamLod m;
    ASSERT_TRUE(m.build(f, config(LodConfig::RoamMode::Rebuild, segments)).ok());
    const View view = View::fromCamera(defaultCamera(f), 320, 180, false);
    DrawList list;
    m.select(view, 1.0f, list);
    EXPECT_EQ(list.triangles, std::uint64_t(2 * segments * segments)) << segments;
  }
}

// ---- The contract of every LOD method ----

TEST(RoamTest, WatertightOverManyCamerasWithAndWithoutCullingInBothModes) {
  const Heightfield& f = landscape();
  for (const auto mode : {LodConfig::RoamMode::Queues, LodConfig::RoamMode::Rebuild}) {
    RoamLod m;
    ASSERT_TRUE(m.build(f, config(mode)).ok());
    EXPECT_GT(testing::expectWatertightOverRandomCameras(m, f), 50u * 200u);
  }
}

TEST(RoamTest, ScreenSpaceErrorWithinTauWithAndWithoutGeomorph) {
  const Heightfield& f = landscape();
  const std::vector<Camera> cameras = testing::errorTestCameras(f);
  for (const float morph : {0.0f, 0.25f}) {
    RoamLod m;
    ASSERT_TRUE(m.build(f, config(LodConfig::RoamMode::Queues, 4, morph)).ok());
    for (float tau : {1.0f, 2.0f, 4.0f}) {
      const double worst = testing::worstScreenErrorPx(m, f, cameras, tau);
      // The bound holds outright (roam.h); not vacuous: the mesh comes within half of τ somewhere.
      EXPECT_LE(worst, tau) << "tau " << tau << " morph " << morph;
      EXPECT_GT(worst, 0.3 * tau) << "tau " << tau << " morph " << morph;
    }
  }
}

// The queues and the rebuild reach the same mesh (the priorities are monotone, roam.h), frame after frame of
// the flight. With culling the rebuild culls per triangle and the queues' stream per bucket (roam.h), so
// what the rebuild draws is a part of what the queues draw.
TEST(RoamTest, QueuesAndRebuildDrawTheSameMeshAlongTheFlight) {
  const Heightfield& f = landscape();
  RoamLod queues, rebuild;
  ASSERT_TRUE(queues.build(f, config(LodConfig::RoamMode::Queues)).ok());
  ASSERT_TRUE(rebuild.build(f, config(LodConfig::RoamMode::Rebuild)).ok());
  std::uint64_t changes = 0, checks = 0, split = 0, culled = 0, drawnByQueues = 0;
  for (int frame = 0; frame < 120; ++frame) {
    const Camera cam = flightCamera(f, frame, 3000);
    const bool cull = frame % 2 == 1;
    const View view = View::fromCamera(cam, 640, 360, cull);
    const auto a = triangleSet(drawn(queues, view, 2.0f)), b = triangleSet(drawn(rebuild, view, 2.0f));
    if (cull) {
      ASSERT_TRUE(std::includes(a.begin(), a.end(), b.begin(), b.end())) << "frame " << frame;
      culled += a.size() - b.size(), drawnByQueues += a.size();
    } else {
      ASSERT_EQ(a, b) << "frame " << frame;
    }
    if (frame > 0)
      changes += queues.lastChanges(), checks += queues.lastChecks(), split += queues.splitDiamonds();
  }
  EXPECT_GT(changes, 0u);
  // Frame to frame the queues look at far fewer diamonds than they hold (each split diamond has up to four
  // children in the split queue).
  EXPECT_LT(checks, split / 4) << "changes " << changes;
  // The buckets cull nearly as well as per triangle (roam.h).
  EXPECT_LT(double(culled), 0.6 * double(drawnByQueues - culled));
  std::printf(
      "[ roam culling ] the queues' buckets draw %.1f %% more triangles than the rebuild's per-triangle "
      "culling\n",
      100.0 * double(culled) / double(std::max<std::uint64_t>(1, drawnByQueues - culled)));
}

TEST(RoamTest, AStillCameraCostsTheQueuesNothing) {
  const Heightfield& f = landscape();
  RoamLod m;
  ASSERT_TRUE(m.build(f, config(LodConfig::RoamMode::Queues)).ok());
  const View view = View::fromCamera(defaultCamera(f), 640, 360);
  DrawList first, second;
  m.select(view, 2.0f, first);
  EXPECT_GT(m.lastChanges(), 0u);
  const TriangleMesh first_mesh = [&] {
    TriangleMesh mesh;
    m.drawnTriangles(view, first, mesh);
    return mesh;
  }();
  m.select(view, 2.0f, second);
  EXPECT_EQ(m.lastChanges(), 0u);
  // The same stream, nothing written, the same pages drawn.
  ASSERT_NE(second.stream.generation, 0u);
  EXPECT_EQ(first.stream.generation, second.stream.generation);
  EXPECT_TRUE(second.stream.vertexPages.empty() && second.stream.indexPages.empty());
  TriangleMesh second_mesh;
  m.drawnTriangles(view, second, second_mesh);
  EXPECT_EQ(first_mesh.indices, second_mesh.indices);
  EXPECT_EQ(first_mesh.positions, second_mesh.positions);
}

// The stream's geomorph runs on the GPU from per-vertex attributes (roam.h); its CPU twin
// (roamStreamHeight) gives, frame after frame of a slow flight along which the stream is only patched, the
// heights that the CPU morph gives (the rebuild's writer, which the band of earlier versions computed the
// same way): the same floats, bit for bit, with many vertices partly morphed.
TEST(RoamTest, TheStreamsGeomorphTwinGivesTheCpuMorphsHeights) {
  const Heightfield& f = landscape();
  RoamLod queues, rebuild;
  ASSERT_TRUE(queues.build(f, config(LodConfig::RoamMode::Queues)).ok());
  ASSERT_TRUE(rebuild.build(f, config(LodConfig::RoamMode::Rebuild)).ok());
  std::uint64_t generation = 0, morphing = 0, vertices = 0;
  for (int frame = 0; frame < 100; ++frame) {
    const View view = View::fromCamera(flightCamera(f, frame, 8000), 640, 360, /*cull=*/false);
    DrawList list;
    queues.select(view, 2.0f, list);
    ASSERT_NE(list.stream.generation, 0u) << "frame " << frame;
    if (frame == 0) generation = list.stream.generation;
    ASSERT_EQ(list.stream.generation, generation) << "frame " << frame << ": the stream was written again";
    TriangleMesh twin;
    queues.drawnTriangles(view, list, twin);
    ASSERT_EQ(triangleSet(twin), triangleSet(drawn(rebuild, view, 2.0f))) << "frame " << frame;
    for (const StreamVertex& v : list.stream.vertices) {
      const float y = roamStreamHeight(v, list.stream.morph);
      morphing += y != v.a.y && y != v.a.w;
    }
    vertices += list.vertices;
  }
  EXPECT_GT(morphing, vertices / 50) << "too few vertices in the band for the test to mean anything";
}

// The rebuild finds a sample's vertex in this frame's list by a 16-bit stamp of the write (roam_lod.cpp,
// WalkRecord): after 2^16 writes the counter wraps, and the frames around it and after it must draw what
// the first ones drew (a stamp left from before the wrap, or a sample never written, must not pass for
// this write's).
TEST(RoamTest, TheRebuildsVertexStampsSurviveTheirCounterWrapping) {
  const Heightfield f = roughField(33, 11);
  RoamLod m;
  ASSERT_TRUE(m.build(f, config(LodConfig::RoamMode::Rebuild, 1)).ok());
  const View view = View::fromCamera(defaultCamera(f), 320, 180, /*cull=*/false);
  const float taus[2] = {64.0f, 256.0f};
  DrawList first[2], list;
  for (int k = 0; k < 2; ++k) {
    m.select(view, taus[k], first[k]);
    // Some diamonds stay unsplit at both thresholds: their samples are never written, so their stamps
    // stay as they were built.
    ASSERT_GT(first[k].triangles, 32u);
    ASSERT_LT(first[k].triangles, 2u * 32u * 32u * 3u / 4u);
  }
  ASSERT_NE(first[0].indices, first[1].indices);
  for (int frame = 2; frame < 70000; ++frame) {
    m.select(view, taus[frame % 2], list);
    if (list.indices != first[frame % 2].indices || list.positions != first[frame % 2].positions)
      FAIL() << "frame " << frame << " drew another mesh (" << list.triangles << " triangles, not "
             << first[frame % 2].triangles << ")";
  }
}

// A random walk that comes back to where it started gives back the mesh it started with.
TEST(RoamTest, SplitsAndMergesAreReversible) {
  const Heightfield& f = landscape();
  RoamLod m;
  ASSERT_TRUE(m.build(f, config(LodConfig::RoamMode::Queues)).ok());
  std::mt19937 rng(9);
  std::normal_distribution<double> step(0.0, 15.0);
  const Camera start = flightCamera(f, 0, 8);
  const View start_view = View::fromCamera(start, 640, 360);
  const auto before = triangleSet(drawn(m, start_view, 2.0f));
  Camera cam = start;
  std::uint64_t changes = 0;
  for (int k = 0; k < 60; ++k) {
    cam.position_m += glm::dvec3(step(rng), 0.3 * step(rng), step(rng));
    cam.yaw_deg += step(rng);
    drawn(m, View::fromCamera(cam, 640, 360), 2.0f);
    changes += m.lastChanges();
  }
  // Back by a straight line in a few steps.
  const glm::dvec3 away = cam.position_m;
  for (int k = 1; k <= 5; ++k) {
    cam.position_m = away + (start.position_m - away) * (double(k) / 5.0);
    drawn(m, View::fromCamera(cam, 640, 360), 2.0f);
  }
  EXPECT_GT(changes, 100u);
  EXPECT_EQ(triangleSet(drawn(m, start_view, 2.0f)), before);
}

// The queues' stream (roam.h) is patched where they split or merge (and written again after a jump): after
// every step of a random walk it holds exactly the mesh that the split flags give when written from
// scratch (writeMesh), each triangle once, wound the same way.
TEST(RoamTest, ThePatchedStreamEqualsTheMeshWrittenFromScratch) {
  const Heightfield& f = landscape();
  RoamLod m;
  ASSERT_TRUE(m.build(f, config(LodConfig::RoamMode::Queues, 4, 0.0f)).ok());
  std::mt19937 rng(5);
  std::normal_distribution<double> step(0.0, 25.0);
  Camera cam = flightCamera(f, 0, 8);
  std::uint64_t changes = 0;
  for (int k = 0; k < 80; ++k) {
    cam.position_m += glm::dvec3(step(rng), 0.3 * step(rng), step(rng));
    cam.yaw_deg += step(rng);
    if (k % 20 == 19) cam = flightCamera(f, k / 20 + 2, 8);  // a jump: the stream is written again
    const auto patched = triangleSet(drawn(m, View::fromCamera(cam, 640, 360, /*cull=*/false), 2.0f));
    if (k > 0) changes += m.lastChanges();
    TriangleMesh whole;
    m.writeMesh(whole);
    const auto expected = triangleSet(whole);
    ASSERT_EQ(patched, expected) << "step " << k;
  }
  EXPECT_GT(changes, 1000u);
}

// The GL drawer's mirrors of the stream (StreamMirrors, three regions written in turn, each patched with
// the pages changed since it was last written), modelled in plain memory: along a random walk with jumps (the
// fallback's frames use a region for something else), a frame passed over, and a new buffer, the region a
// frame writes holds the stream byte for byte, and the triangles drawn from it are the stream's.
TEST(RoamTest, PatchedMirrorsHoldTheWholeStreamEveryFrame) {
  const Heightfield& f = landscape();
  RoamLod m;
  ASSERT_TRUE(m.build(f, config(LodConfig::RoamMode::Queues)).ok());
  constexpr int kRegions = 3;
  StreamMirrors mirrors(kRegions);
  std::vector<StreamVertex> vertices[kRegions];
  std::vector<std::uint32_t> indices[kRegions];
  std::mt19937 rng(21);
  std::normal_distribution<double> step(0.0, 6.0);
  Camera cam = flightCamera(f, 0, 8);
  std::size_t patched = 0, whole = 0, fallback = 0, patch_bytes = 0, stream_bytes = 0;
  for (int k = 0; k < 160; ++k) {
    cam.position_m += glm::dvec3(step(rng), 0.3 * step(rng), step(rng));
    cam.yaw_deg += step(rng);
    if (k % 40 == 39) cam = flightCamera(f, k / 40 + 2, 8);  // a jump: the fallback, then a new stream
    const View view = View::fromCamera(cam, 640, 360, k % 3 == 0);
    DrawList list;
    m.select(view, 2.0f, list);
    if (k == 70) continue;  // a frame the drawer never sees
    const int region = k % kRegions;
    if (list.stream.generation == 0) {
      mirrors.invalidate(region);
      ++fallback;
      continue;
    }
    const MeshStream& s = list.stream;
    if (k == 100 || vertices[region].size() < s.vertices.size() ||
        indices[region].size() < s.indices.size()) {
      // A new buffer: all regions lose what they held (the drawer grows it).
      for (int r = 0; r < kRegions; ++r) {
        vertices[r].assign(s.vertices.size() + 4096, StreamVertex{glm::vec4(-1.0f), glm::vec4(-1.0f)});
        indices[r].assign(s.indices.size() + 4096, 0xDEADu);
      }
      mirrors.invalidateAll();
    }
    const StreamMirrors::Written w =
        mirrors.update(s, region, {vertices[region].data(), indices[region].data()});
    (w.whole ? whole : patched) += 1;
    if (!w.whole) patch_bytes += w.bytes, stream_bytes += s.vertices.size_bytes() + s.indices.size_bytes();
    ASSERT_EQ(0, std::memcmp(vertices[region].data(), s.vertices.data(), s.vertices.size_bytes()))
        << "step " << k;
    ASSERT_EQ(0, std::memcmp(indices[region].data(), s.indices.data(), s.indices.size_bytes()))
        << "step " << k;
    // What the GPU draws from the region: the stream's triangles.
    DrawList from_mirror = list;
    from_mirror.stream.vertices = std::span(vertices[region].data(), s.vertices.size());
    from_mirror.stream.indices = std::span(indices[region].data(), s.indices.size());
    TriangleMesh a, b;
    m.drawnTriangles(view, list, a);
    m.drawnTriangles(view, from_mirror, b);
    ASSERT_EQ(a.indices, b.indices) << "step " << k;
    ASSERT_EQ(a.positions, b.positions) << "step " << k;
  }
  EXPECT_GT(fallback, 0u);
  EXPECT_GT(whole, 4u);
  EXPECT_GT(patched, 100u);
  // The patches are a small part of what a whole copy would write.
  EXPECT_LT(double(patch_bytes), 0.2 * double(stream_bytes));
  std::printf("[ roam stream ] patches write %.1f %% of the stream per frame (%zu patched, %zu whole)\n",
              100.0 * double(patch_bytes) / double(std::max<std::size_t>(1, stream_bytes)), patched, whole);
}

// The drawn height at every heightmap sample under the mesh (NaN where none), by barycentric interpolation.
std::vector<float> drawnHeights(const TriangleMesh& mesh, const Heightfield& f) {
  std::vector<float> out(f.sampleCount(), std::numeric_limits<float>::quiet_NaN());
  const float s = f.spacing();
  for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
    const glm::vec3 a = mesh.positions[mesh.indices[k]], b = mesh.positions[mesh.indices[k + 1]],
                    c = mesh.positions[mesh.indices[k + 2]];
    const float area = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
    const int i0 = int(std::floor(std::min({a.x, b.x, c.x}) / s)),
              i1 = int(std::ceil(std::max({a.x, b.x, c.x}) / s));
    const int j0 = int(std::floor(std::min({a.z, b.z, c.z}) / s)),
              j1 = int(std::ceil(std::max({a.z, b.z, c.z}) / s));
    for (int j = std::max(j0, 0); j <= std::min(j1, f.height() - 1); ++j)
      for (int i = std::max(i0, 0); i <= std::min(i1, f.width() - 1); ++i) {
        const float x = float(i) * s, z = float(j) * s;
        const float wb = ((x - a.x) * (c.z - a.z) - (c.x - a.x) * (z - a.z)) / area;
        const float wc = ((b.x - a.x) * (z - a.z) - (x - a.x) * (b.z - a.z)) / area;
        if (wb < -1e-5f || wc < -1e-5f || wb + wc > 1.0f + 1e-5f) continue;
        out[std::size_t(j) * std::size_t(f.width()) + std::size_t(i)] =
            a.y + wb * (b.y - a.y) + wc * (c.y - a.y);
      }
  }
  return out;
}

// Popping: frame to frame of a slow flight (0.4 m per frame), the largest change of the drawn surface at any
// sample. Without the geomorph a split moves its vertex from the parents' surface to its height at once; with
// it the vertex rises over the band, so the largest step is several times smaller.
TEST(RoamTest, GeomorphTurnsPopsIntoSmallSteps) {
  const Heightfield& f = landscape();
  double worst[2] = {0.0, 0.0};
  for (int m = 0; m < 2; ++m) {
    RoamLod roam;
    ASSERT_TRUE(roam.build(f, config(LodConfig::RoamMode::Queues, 4, m == 0 ? 0.0f : 0.25f)).ok());
    std::vector<float> previous;
    for (int frame = 0; frame < 60; ++frame) {
      const View view = View::fromCamera(flightCamera(f, frame, 12000), 640, 360, /*cull=*/false);
      const std::vector<float> now = drawnHeights(drawn(roam, view, 1.0f), f);
      if (!previous.empty())
        for (std::size_t k = 0; k < now.size(); ++k)
          if (!std::isnan(now[k]) && !std::isnan(previous[k]))
            worst[m] = std::max(worst[m], double(std::abs(now[k] - previous[k])));
      previous = now;
    }
  }
  EXPECT_GT(worst[0], 0.5) << "no pops to remove: the test would pass for any method";
  EXPECT_LT(worst[1], worst[0] / 3.0) << "without " << worst[0] << " m, with " << worst[1] << " m";
  std::printf(
      "[ roam popping ] largest step of the drawn surface between frames: %.3f m without geomorph, "
      "%.3f m with the default band of 0.25 τ\n",
      worst[0], worst[1]);
}

TEST(RoamTest, AdaptModelSettlesNearItsTriangleTarget) {
  const Heightfield& f = landscape();
  for (const int target : {2000, 8000}) {
    LodConfig c = config(LodConfig::RoamMode::Queues);
    c.roamTriangleTarget = target;
    RoamLod m;
    ASSERT_TRUE(m.build(f, c).ok());
    const View view = View::fromCamera(defaultCamera(f), 640, 360, /*cull=*/false);
    DrawList list;
    for (int frame = 0; frame < 40; ++frame) m.select(view, 2.0f, list);
    EXPECT_NEAR(double(list.triangles), double(target), 0.1 * target) << "tau " << m.lastThresholdPx();
  }
}

}  // namespace
}  // namespace krajina
