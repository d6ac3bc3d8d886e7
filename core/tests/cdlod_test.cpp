// CDLOD (Strugar 2009): the shared grid, the min/max quadtree, the level errors and ranges, the morph at the
// level boundaries, and the contract every LOD method meets — watertight, within τ, no popping, culling.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "krajina/core/cdlod.h"
#include "krajina/core/generator.h"
#include "krajina/core/lod_checks.h"
#include "krajina/core/views.h"
#include "lod_test_support.h"

namespace krajina {
namespace {

using testing::landscape;
using testing::randomCamera;

// A rough field of the given size (not a power of two plus one) with 2 m spacing.
Heightfield roughField(int w, int h, unsigned seed) {
  Heightfield f(w, h, 2.0f);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-1.0f, 1.0f);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      f.at(i, j) = 20.0f * std::sin(float(i) * 0.05f) * std::cos(float(j) * 0.07f) + 2.0f * noise(rng);
  f.updateRange();
  return f;
}

LodConfig config(int grid_quads = 16) {
  LodConfig c;
  c.cdlodGridQuads = grid_quads;
  return c;
}

struct Built {
  CdlodLod method;
  Built(const Heightfield& f, const LodConfig& c) { EXPECT_TRUE(method.build(f, c).ok()); }
};

TriangleMesh drawn(CdlodLod& m, const View& view, float error_px, DrawList* list_out = nullptr) {
  DrawList list;
  m.select(view, error_px, list);
  TriangleMesh mesh;
  m.drawnTriangles(view, list, mesh);
  if (list_out) *list_out = list;
  return mesh;
}

// ---- The shared grid ----

TEST(CdlodTest, StaticMeshIsTheSharedGridInFourQuadrantRanges) {
  const Heightfield f = roughField(65, 65, 1);
  Built b(f, config(8));
  const StaticMesh& mesh = *b.method.staticMesh();
  const int n = 8, half = 4;
  ASSERT_EQ(mesh.positions.size(), std::size_t((n + 1) * (n + 1)));
  ASSERT_EQ(mesh.indices.size(), std::size_t(6 * n * n));
  EXPECT_EQ(mesh.positions[std::size_t(2 * (n + 1) + 3)], glm::vec3(3.0f / n, 0.0f, 2.0f / n));
  const std::size_t per_quadrant = std::size_t(6 * half * half);
  for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
    const glm::vec3 a = mesh.positions[mesh.indices[k]], p1 = mesh.positions[mesh.indices[k + 1]],
                    p2 = mesh.positions[mesh.indices[k + 2]];
    EXPECT_GT(glm::cross(p1 - a, p2 - a).y, 0.0f) << "triangle " << k / 3 << " faces down";
    // Every vertex of a triangle in quadrant q lies in quadrant q (NW, NE, SW, SE).
    const int quadrant = int(k / per_quadrant);
    for (const glm::vec3& p : {a, p1, p2}) {
      const float i = p.x * n, j = p.z * n;
      const float i0 = float((quadrant & 1) * half), j0 = float((quadrant >> 1) * half);
      EXPECT_TRUE(i >= i0 && i <= i0 + half && j >= j0 && j <= j0 + half) << "triangle " << k / 3;
    }
  }
  EXPECT_EQ(b.method.verticesFor(0xF), 81u);
  EXPECT_EQ(b.method.verticesFor(0x1), 25u);
  EXPECT_EQ(b.method.verticesFor(0x3), 45u);  // NW + NE share a column of 5
  EXPECT_EQ(b.method.verticesFor(0x9), 49u);  // NW + SE share the centre
  EXPECT_EQ(b.method.stats().triangles, 128u);
}

// ---- The min/max quadtree ----

TEST(CdlodTest, QuadtreeBoundsContainEverySampleOfTheNode) {
  const Heightfield f = roughField(300, 200, 2);  // leaves cut at the border
  CdlodQuadtree tree;
  tree.build(f, 8);
  ASSERT_EQ(tree.levelCount(), 7);  // 8·2^6 = 512 >= 299
  EXPECT_EQ(tree.nodesX(0), 38);
  EXPECT_EQ(tree.nodesZ(0), 25);
  EXPECT_EQ(tree.nodesX(6), 1);
  EXPECT_EQ(tree.nodesZ(6), 1);
  const float step = (f.maxHeight() - f.minHeight()) / 65000.0f;
  for (int l = 0; l < tree.levelCount(); ++l)
    for (int z = 0; z < tree.nodesZ(l); ++z)
      for (int x = 0; x < tree.nodesX(l); ++x) {
        const int q = tree.nodeQuads(l);
        float lo = INFINITY, hi = -INFINITY;
        for (int j = z * q; j <= std::min((z + 1) * q, f.height() - 1); ++j)
          for (int i = x * q; i <= std::min((x + 1) * q, f.width() - 1); ++i)
            lo = std::min(lo, f.at(i, j)), hi = std::max(hi, f.at(i, j));
        ASSERT_LE(tree.minHeight(l, x, z), lo) << l << " " << x << " " << z;
        ASSERT_GE(tree.maxHeight(l, x, z), hi) << l << " " << x << " " << z;
        ASSERT_GT(tree.minHeight(l, x, z), lo - 2 * step);  // and tight: within two quantisation steps
        ASSERT_LT(tree.maxHeight(l, x, z), hi + 2 * step);
      }
}

TEST(CdlodTest, QuadtreeMemoryIsFourBytesPerNode) {
  const Heightfield f = roughField(513, 513, 3);
  CdlodQuadtree tree;
  tree.build(f, 32);
  EXPECT_EQ(tree.nodeCount(), std::size_t(16 * 16 + 8 * 8 + 4 * 4 + 2 * 2 + 1));
  EXPECT_EQ(tree.bytes(), 4 * tree.nodeCount());
  EXPECT_EQ(CdlodQuadtree::bytesFor(513, 513, 32), tree.bytes());
  // 16385² at N = 32: 512² + 256² + ... + 1 = 349 525 nodes, 1.4 MB, 0.0052 B per sample.
  const std::size_t big = CdlodQuadtree::bytesFor(16385, 16385, 32);
  EXPECT_EQ(big, std::size_t(4 * 349525));
  EXPECT_LT(double(big) / (16385.0 * 16385.0), 0.006);
  // The method's stated bytes include the tree and the shared grid.
  Built b(f, config(32));
  EXPECT_EQ(b.method.stats().meshBytes,
            b.method.staticMesh()->bytes() + tree.bytes() + 5 * sizeof(CdlodLevel));
}

// ---- Level errors and ranges ----

TEST(CdlodTest, LevelErrorsOfASpike) {
  Heightfield f(9, 9, 1.0f);
  f.at(2, 2) = 8.0f;  // a vertex of level 1, inside a cell of level 2
  f.updateRange();
  const std::vector<float> e = cdlodLevelErrors(f, 4);
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0], 0.0f);
  // Level 1: the spike's edge neighbours (2,1), (1,2), (3,2), (2,3) lie on level-1 edges from the spike to a
  // zero corner: 4. The diagonal neighbours (1,1) and (3,3) lie on diagonals between zeros: 0.
  EXPECT_FLOAT_EQ(e[1], 4.0f);
  EXPECT_FLOAT_EQ(e[2], 8.0f);  // the spike is on the level-2 diagonal from (4,0) to (0,4), all zero
  EXPECT_FLOAT_EQ(e[3], 8.0f);

  f.at(2, 2) = 0.0f;
  f.at(1, 1) = -3.0f;  // odd: dropped by level 1 already
  f.updateRange();
  const std::vector<float> e2 = cdlodLevelErrors(f, 3);
  EXPECT_FLOAT_EQ(e2[1], 3.0f);
  EXPECT_FLOAT_EQ(e2[2], 3.0f);
}

TEST(CdlodTest, RangesDoublePerLevelAndMeetTheErrorAndCrackBounds) {
  const Heightfield& f = landscape();
  Built b(f, config());
  const CdlodLod& m = b.method;
  Camera cam;
  const View view = View::fromCamera(cam, 1280, 720);
  const float k = cdlodPixelsPerMetre(view);
  // On the view axis the contract's δ·H/(2·d·tan(fov/2)); the corners of a 16:9 view at 60° add ~1.78.
  EXPECT_NEAR(k / (360.0f / std::tan(0.5f * view.fovY_rad)), 1.784f, 0.01f);
  const int levels = m.quadtree().levelCount();
  ASSERT_GE(levels, 4);
  const float f_morph = 0.3f;
  for (float tau : {1.0f, 2.0f, 4.0f}) {
    const CdlodRanges r = m.ranges(view, tau);
    bool some_bound_is_tight = false;
    for (int l = 0; l + 1 < levels; ++l) {
      const auto L = std::size_t(l);
      if (l > 0) {
        EXPECT_FLOAT_EQ(r.range_m[L], 2.0f * r.range_m[L - 1]);
      }
      const float previous = l == 0 ? 0.0f : r.range_m[L - 1];
      EXPECT_FLOAT_EQ(r.morphStart_m[L], r.range_m[L] - f_morph * (r.range_m[L] - previous));
      EXPECT_FLOAT_EQ(r.morphEnd_m[L], 0.99f * r.range_m[L]);
      // Error: the next level's δ, seen from where the morph towards it is complete, is within τ.
      const float error_px = m.levelErrors()[L + 1] * k / r.morphEnd_m[L];
      EXPECT_LE(error_px, tau * 1.0001f) << "level " << l;
      // Cracks: a level-L node within R_L reaches no farther than morphStart_{L+1}.
      const double side = double(m.quadtree().nodeQuads(l)) * f.spacing();
      const double diagonal = std::sqrt(2 * side * side + std::pow(m.quadtree().maxHeightRange(l), 2.0));
      EXPECT_LE(r.range_m[L] + diagonal, r.morphStart_m[L + 1]) << "level " << l;
      // Folds: neighbouring targets (2 quads apart, g_{L+1} apart in height) differ in k by less than 0.5.
      const double target_step =
          std::hypot(2.0 * std::ldexp(double(f.spacing()), l), m.levels()[L + 1].rise_m);
      EXPECT_LT(target_step / (r.morphEnd_m[L] - r.morphStart_m[L]), 0.5) << "level " << l;
      some_bound_is_tight |= error_px > tau * 0.999f || r.range_m[L] < 1.02 * diagonal / (1 - f_morph);
    }
    EXPECT_TRUE(some_bound_is_tight) << "R_0 is larger than either bound needs";
    EXPECT_TRUE(std::isinf(r.range_m.back()));
  }
  EXPECT_GE(m.ranges(view, 1.0f).range_m[0], m.ranges(view, 4.0f).range_m[0]);
}

TEST(CdlodTest, MorphFactorAtTheBoundariesOfItsBand) {
  EXPECT_EQ(cdlodMorphK(700.0f, 700.0f, 990.0f), 0.0f);
  EXPECT_EQ(cdlodMorphK(990.0f, 700.0f, 990.0f), 1.0f);
  EXPECT_EQ(cdlodMorphK(10.0f, 700.0f, 990.0f), 0.0f);
  EXPECT_EQ(cdlodMorphK(5000.0f, 700.0f, 990.0f), 1.0f);
  EXPECT_FLOAT_EQ(cdlodMorphK(845.0f, 700.0f, 990.0f), 0.5f);
  EXPECT_EQ(cdlodMorphK(1e9f, 1e30f, 2e30f), 0.0f);  // the top level never morphs

  EXPECT_EQ(cdlodMorphK(988.6f, 700.0f, 990.0f), 1.0f);  // k >= 0.995 snaps to 1
  EXPECT_LT(cdlodMorphK(987.0f, 700.0f, 990.0f), 0.995f);

  // A vertex whose target (the even vertex it slides onto) is exactly morphStart / morphEnd from the camera.
  Heightfield flat(65, 65, 1.0f);
  GridInstance node;
  node.size_m = 16.0f;
  const glm::vec3 camera(0.0f, 0.0f, 0.0f);
  float k = -1.0f;
  node.morphStart_m = 4.0f, node.morphEnd_m = 6.0f;  // vertex (5, 0) of a 16-quad node; its target (4, 0)
  EXPECT_EQ(cdlodGridVertex(flat, node, 16, 5, 0, camera, &k), glm::vec3(5.0f, 0.0f, 0.0f));
  EXPECT_EQ(k, 0.0f);
  node.morphStart_m = 3.0f, node.morphEnd_m = 5.0f;
  EXPECT_EQ(cdlodGridVertex(flat, node, 16, 5, 0, camera, &k), glm::vec3(4.5f, 0.0f, 0.0f));
  EXPECT_EQ(k, 0.5f);
  node.morphStart_m = 2.0f, node.morphEnd_m = 4.0f;
  EXPECT_EQ(cdlodGridVertex(flat, node, 16, 5, 0, camera, &k), glm::vec3(4.0f, 0.0f, 0.0f));  // slid onto it
  EXPECT_EQ(k, 1.0f);
  // Even vertices never move; an odd one shares k with the other vertices sliding onto the same target.
  EXPECT_EQ(cdlodGridVertex(flat, node, 16, 4, 2, camera, &k), glm::vec3(4.0f, 0.0f, 2.0f));
  float k_odd_odd = -1.0f, k_odd_even = -1.0f;
  cdlodGridVertex(flat, node, 16, 7, 3, camera, &k_odd_odd);
  cdlodGridVertex(flat, node, 16, 7, 2, camera, &k_odd_even);
  EXPECT_EQ(k_odd_odd, k_odd_even);

  // On or beyond the terrain's edge (x = 64 here) a vertex stays on the edge and does not morph along it.
  GridInstance border = node;
  border.origin_m = {48.0f, 0.0f};
  border.size_m = 32.0f;                                   // 2 m quads: grid line 9 is at x = 66, beyond
  border.morphStart_m = -2.0f, border.morphEnd_m = -1.0f;  // k = 1
  EXPECT_EQ(cdlodGridVertex(flat, border, 16, 9, 3, camera), glm::vec3(64.0f, 0.0f, 4.0f));
  EXPECT_EQ(cdlodGridVertex(flat, border, 16, 8, 3, camera), glm::vec3(64.0f, 0.0f, 4.0f));
  EXPECT_EQ(cdlodGridVertex(flat, border, 16, 7, 3, camera), glm::vec3(60.0f, 0.0f, 4.0f));
}

TEST(CdlodTest, AFullyMorphedNodeIsTheCoarserGrid) {
  const Heightfield f = roughField(65, 65, 4);
  Built b(f, config(8));
  GridInstance fine;
  fine.origin_m = {16.0f, 32.0f};
  fine.size_m = 16.0f;                                 // 8 quads of 2 m
  fine.morphStart_m = -2.0f, fine.morphEnd_m = -1.0f;  // k = 1 everywhere
  DrawList list;
  list.instances.push_back(fine);
  TriangleMesh mesh;
  const View view = View::fromCamera(Camera{}, 64, 64, false);
  b.method.drawnTriangles(view, list, mesh);
  // What is left are the 2·4² triangles of the same square at 4 m steps, with the shared grid's diagonals.
  std::set<std::tuple<float, float, float, float, float, float>> expected, got;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const float x0 = 16.0f + 4.0f * float(i), z0 = 32.0f + 4.0f * float(j), x1 = x0 + 4.0f, z1 = z0 + 4.0f;
      expected.insert({x0, z0, x0, z1, x1, z0});
      expected.insert({x1, z0, x0, z1, x1, z1});
    }
  for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
    const glm::vec3 a = mesh.positions[mesh.indices[k]], p1 = mesh.positions[mesh.indices[k + 1]],
                    p2 = mesh.positions[mesh.indices[k + 2]];
    for (const glm::vec3& p : {a, p1, p2}) EXPECT_EQ(p.y, f.sampleBilinear(p.x, p.z));
    got.insert({a.x, a.z, p1.x, p1.z, p2.x, p2.z});
  }
  EXPECT_EQ(mesh.indices.size(), 3u * 32u);
  EXPECT_EQ(got, expected);
}

// For every pair of drawn quadrants of different instances that share a stretch of edge: their levels differ
// by at most one, and where they differ the finer side's vertices on the stretch are fully morphed (k = 1)
// and the coarser side's are not morphing (k = 0).
TEST(CdlodTest, NodesAtALevelBoundaryMeetWithFullyMorphedVertices) {
  const Heightfield& f = landscape();
  Built b(f, config());
  const int n = 16, half = 8;
  std::mt19937 rng(5);
  int boundaries = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Camera cam = randomCamera(f, rng);
    const View view = View::fromCamera(cam, 640, 360, trial % 2 == 0);
    DrawList list;
    b.method.select(view, 1.0f + float(trial % 3), list);
    struct Quad {
      const GridInstance* node;
      int i0, j0;  // grid indices of the quadrant's north-west corner
      float x0, z0, x1, z1;
    };
    std::vector<Quad> quads;
    for (const GridInstance& node : list.instances)
      for (int q = 0; q < 4; ++q)
        if (node.quadrantMask >> q & 1) {
          const float hs = 0.5f * node.size_m;
          const float x0 = node.origin_m.x + float(q & 1) * hs, z0 = node.origin_m.y + float(q >> 1) * hs;
          quads.push_back({&node, (q & 1) * half, (q >> 1) * half, x0, z0, x0 + hs, z0 + hs});
        }
    const glm::vec3 camera(view.position_m);
    // The morph factors of a quadrant's vertices on its side `side` (0 west, 1 east, 2 north, 3 south) within
    // [lo, hi] along it.
    auto edge_ks = [&](const Quad& q, int side, float lo, float hi) {
      std::vector<float> ks;
      for (int t = 0; t <= half; ++t) {
        const int i = side < 2 ? q.i0 + (side == 1 ? half : 0) : q.i0 + t;
        const int j = side < 2 ? q.j0 + t : q.j0 + (side == 3 ? half : 0);
        const float qs = q.node->size_m / float(n);
        const float along =
            side < 2 ? q.node->origin_m.y + float(j) * qs : q.node->origin_m.x + float(i) * qs;
        if (along < lo || along > hi) continue;
        float k = 0.0f;
        cdlodGridVertex(f, *q.node, n, i, j, camera, &k);
        ks.push_back(k);
      }
      return ks;
    };
    for (const Quad& a : quads)
      for (const Quad& c : quads) {
        if (a.node == c.node || a.node->level >= c.node->level) continue;  // a is the finer one
        int side_a = -1, side_c = -1;
        float lo = 0, hi = 0;
        if (a.x1 == c.x0 || a.x0 == c.x1) {
          side_a = a.x1 == c.x0 ? 1 : 0, side_c = 1 - side_a;
          lo = std::max(a.z0, c.z0), hi = std::min(a.z1, c.z1);
        } else if (a.z1 == c.z0 || a.z0 == c.z1) {
          side_a = a.z1 == c.z0 ? 3 : 2, side_c = 5 - side_a;
          lo = std::max(a.x0, c.x0), hi = std::min(a.x1, c.x1);
        }
        if (side_a < 0 || hi <= lo) continue;
        ++boundaries;
        EXPECT_EQ(c.node->level, a.node->level + 1) << "levels more than one apart";
        for (float k : edge_ks(a, side_a, lo, hi)) EXPECT_EQ(k, 1.0f) << "finer vertex not fully morphed";
        for (float k : edge_ks(c, side_c, lo, hi)) EXPECT_EQ(k, 0.0f) << "coarser vertex already morphing";
      }
  }
  EXPECT_GT(boundaries, 50);  // the test saw level boundaries
}

// ---- The contract of every LOD method ----

TEST(CdlodTest, WatertightOverManyCamerasWithAndWithoutCulling) {
  const Heightfield& f = landscape();
  Built b(f, config());
  std::mt19937 rng(1);
  std::uint64_t degenerate = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Camera cam = randomCamera(f, rng);
    const float error_px = trial % 3 == 0 ? 1.0f : 3.0f;
    for (bool cull : {true, false}) {
      const View view = View::fromCamera(cam, 480, 270, cull);
      DrawList list;
      const TriangleMesh mesh = drawn(b.method, view, error_px, &list);
      if (!cull) {
        ASSERT_GT(list.instances.size(), 0u);
      }
      const WatertightReport r = checkWatertight(mesh, f, /*cull_outline_ok=*/cull);
      EXPECT_TRUE(r.watertight()) << "trial " << trial << " cull " << cull << ": open " << r.openEdges
                                  << ", non-manifold " << r.nonManifoldEdges << ", T " << r.tJunctions;
      degenerate += r.degenerate;
    }
  }
  EXPECT_EQ(degenerate, 0u);
}

TEST(CdlodTest, ATerrainNotAMultipleOfTheNodeSizeIsCoveredExactly) {
  const Heightfield f = roughField(300, 201, 6);
  Built b(f, config(16));
  std::mt19937 rng(2);
  for (int trial = 0; trial < 6; ++trial) {
    const View view = View::fromCamera(randomCamera(f, rng), 480, 270, /*cull=*/false);
    const TriangleMesh mesh = drawn(b.method, view, 2.0f);
    const WatertightReport r = checkWatertight(mesh, f);
    EXPECT_TRUE(r.watertight()) << "trial " << trial << ": open " << r.openEdges << ", non-manifold "
                                << r.nonManifoldEdges << ", T " << r.tJunctions;
    double area = 0.0;
    for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
      const glm::vec3 a = mesh.positions[mesh.indices[k]], p1 = mesh.positions[mesh.indices[k + 1]],
                      p2 = mesh.positions[mesh.indices[k + 2]];
      const double cross = glm::cross(p1 - a, p2 - a).y;
      EXPECT_GT(cross, 0.0) << "a triangle folded over";
      area += 0.5 * cross;
      for (const glm::vec3& p : {a, p1, p2}) ASSERT_TRUE(p.x <= f.extentX() && p.z <= f.extentZ());
    }
    EXPECT_NEAR(area, double(f.extentX()) * f.extentZ(), 1e-4 * double(f.extentX()) * f.extentZ());
  }
}

TEST(CdlodTest, ScreenSpaceErrorWithinTau) {
  const Heightfield& f = landscape();
  Built b(f, config());
  std::mt19937 rng(3);
  std::vector<Camera> cameras;
  for (int k = 0; k < 4; ++k) cameras.push_back(randomCamera(f, rng));
  for (int k = 0; k < 4; ++k) cameras.push_back(flightCamera(f, k, 4));  // looking across the terrain
  for (float tau : {1.0f, 2.0f, 4.0f}) {
    double worst = 0.0;
    std::uint64_t samples = 0;
    for (const Camera& cam : cameras) {
      const View view = View::fromCamera(cam, 640, 360);
      const TriangleMesh mesh = drawn(b.method, view, tau);
      const ScreenErrorReport r = measureScreenSpaceError(f, mesh, view, 2);
      worst = std::max(worst, r.maxErrorPx);
      samples += r.samples;
      EXPECT_EQ(r.uncovered, 0u);
    }
    EXPECT_GT(samples, 1000u);
    // Morph tolerance: a morphing vertex lies between two levels' places, where neither level's δ bounds the
    // mesh exactly (cdlod.h): 25 % of τ. Measured on these cameras: 0.16, 1.04 and 2.25 px for τ = 1, 2, 4
    // (δ is the worst over the whole terrain, so most places have far less).
    EXPECT_LE(worst, 1.25 * tau) << "tau " << tau;
  }
}

// The drawn height at x/z points, by barycentric interpolation in the triangle above each (NaN if none).
std::vector<float> heightsAt(const TriangleMesh& mesh, const std::vector<glm::vec2>& points, float extent) {
  const int cells = 64;
  const float cell = extent / float(cells);
  std::vector<std::vector<std::uint32_t>> grid(std::size_t(cells * cells));
  auto index = [&](float v) {
    return std::clamp(int(v / cell), 0, cells - 1);
  };
  for (std::uint32_t t = 0; t < mesh.indices.size() / 3; ++t) {
    float x0 = INFINITY, x1 = -INFINITY, z0 = INFINITY, z1 = -INFINITY;
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& p = mesh.positions[mesh.indices[3 * t + std::uint32_t(k)]];
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), z0 = std::min(z0, p.z), z1 = std::max(z1, p.z);
    }
    for (int j = index(z0); j <= index(z1); ++j)
      for (int i = index(x0); i <= index(x1); ++i) grid[std::size_t(j * cells + i)].push_back(t);
  }
  std::vector<float> out;
  for (const glm::vec2& p : points) {
    float h = NAN;
    for (std::uint32_t t : grid[std::size_t(index(p.y) * cells + index(p.x))]) {
      const glm::vec3 &a = mesh.positions[mesh.indices[3 * t]], &b = mesh.positions[mesh.indices[3 * t + 1]],
                      &c = mesh.positions[mesh.indices[3 * t + 2]];
      const float d = (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x);
      const float u = ((p.x - a.x) * (c.z - a.z) - (p.y - a.z) * (c.x - a.x)) / d;
      const float v = ((b.x - a.x) * (p.y - a.z) - (b.z - a.z) * (p.x - a.x)) / d;
      if (u < -1e-5f || v < -1e-5f || u + v > 1.0f + 1e-5f) continue;
      h = a.y + u * (b.y - a.y) + v * (c.y - a.y);
      break;
    }
    out.push_back(h);
  }
  return out;
}

TEST(CdlodTest, NoPoppingWhenTheCameraTakesASmallStep) {
  const Heightfield& f = landscape();
  Built b(f, config());
  const CdlodLod& m = b.method;
  std::vector<glm::vec2> points;
  for (int j = 2; j < 256; j += 5)
    for (int i = 3; i < 256; i += 5)
      points.push_back({float(i) * f.spacing() + 1.3f, float(j) * f.spacing() + 2.9f});
  // Largest slope of the terrain, to bound how far a height moves when a vertex slides.
  float slope = 0.0f;
  for (int j = 0; j + 1 < f.height(); ++j)
    for (int i = 0; i + 1 < f.width(); ++i)
      slope = std::max({slope, std::abs(f.at(i + 1, j) - f.at(i, j)), std::abs(f.at(i, j + 1) - f.at(i, j))});
  slope /= f.spacing();
  std::mt19937 rng(4);
  const double step_m = 0.5;
  for (int trial = 0; trial < 8; ++trial) {
    Camera cam = randomCamera(f, rng);
    const View before = View::fromCamera(cam, 640, 360, false);
    cam.position_m += step_m * glm::normalize(glm::dvec3(0.3 + trial, -0.2, 1.0 - trial));
    const View after = View::fromCamera(cam, 640, 360, false);
    const float tau = 1.0f + float(trial % 2);
    const std::vector<float> h0 = heightsAt(drawn(b.method, before, tau), points, f.extentX());
    const std::vector<float> h1 = heightsAt(drawn(b.method, after, tau), points, f.extentX());
    // A step changes every target's distance by <= step_m, so a morph factor by <= step_m / band (+ 0.005
    // where it snaps to 1) and a vertex's place by <= that times a quad side along each axis; a height under
    // a sliding triangle moves by at most 2·√2·slope times the vertex's move (the vertex's own height, then
    // the triangle's plane). A pop instead would move heights by up to the level errors δ.
    const CdlodRanges r = m.ranges(before, tau);
    double bound = 0.0, pop = 0.0;
    for (int l = 0; l + 1 < m.quadtree().levelCount(); ++l) {
      const auto L = std::size_t(l);
      const double quad = std::ldexp(double(f.spacing()), l);
      const double dk = step_m / (r.morphEnd_m[L] - r.morphStart_m[L]) + (1.0 - 0.995);  // + the snap
      const double vertex_move = std::sqrt(2.0) * quad * dk;
      bound = std::max(bound, 2.0 * std::sqrt(2.0) * slope * vertex_move);
      pop = std::max(pop, double(m.levelErrors()[L + 1]));
    }
    ASSERT_LT(bound, 0.1 * pop) << "the bound would not tell a pop from a slide";
    double moved = 0.0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      ASSERT_FALSE(std::isnan(h0[k]) || std::isnan(h1[k])) << "point " << k << " not covered";
      moved = std::max(moved, double(std::abs(h1[k] - h0[k])));
    }
    EXPECT_LE(moved, bound) << "trial " << trial;
    // The worst-case bound above is loose (the largest slope everywhere); what the steps really move is under
    // 1 cm here, while switching levels without the morph (k stepping from 0 to 1 at 0.5) moves heights by
    // 0.1-0.17 m on the same cameras. 5 cm tells the two apart.
    EXPECT_LE(moved, 0.05) << "trial " << trial;
  }
}

TEST(CdlodTest, CullingDropsNodesBehindTheCamera) {
  const Heightfield& f = landscape();
  Built b(f, config());
  Camera cam;
  cam.position_m = {0.5 * f.extentX(), double(f.maxHeight()) + 50.0, 0.5 * f.extentZ()};  // the centre, north
  cam.pitch_deg = -20.0;
  DrawList culled, all;
  b.method.select(View::fromCamera(cam, 640, 360, true), 2.0f, culled);
  b.method.select(View::fromCamera(cam, 640, 360, false), 2.0f, all);
  EXPECT_GT(culled.triangles, 0u);
  EXPECT_LT(culled.triangles, all.triangles * 6 / 10);
  // Nothing drawn lies wholly behind the camera (south of it, as it looks north).
  for (const GridInstance& node : culled.instances)
    EXPECT_LT(double(node.origin_m.y), cam.position_m.z) << "a node behind the camera was kept";
}

TEST(CdlodTest, TrianglesAndVerticesCountWhatIsDrawn) {
  const Heightfield& f = landscape();
  Built b(f, config());
  std::mt19937 rng(9);
  const View view = View::fromCamera(randomCamera(f, rng), 640, 360, false);
  DrawList list;
  b.method.select(view, 2.0f, list);
  std::uint64_t triangles = 0, vertices = 0;
  for (const GridInstance& node : list.instances) {
    ASSERT_NE(node.quadrantMask, 0u);
    triangles += std::uint64_t(std::popcount(node.quadrantMask)) * 2 * 8 * 8;
    vertices += b.method.verticesFor(node.quadrantMask);
    EXPECT_EQ(node.size_m, float(16 << node.level) * f.spacing());
    EXPECT_EQ(std::fmod(node.origin_m.x, node.size_m), 0.0f);
  }
  EXPECT_EQ(list.triangles, triangles);
  EXPECT_EQ(list.vertices, vertices);
  EXPECT_GT(b.method.stats().lastSelectMs, 0.0);
}

TEST(CdlodTest, RegisteredAndRejectsBadSettings) {
  auto m = makeLodMethod("cdlod");
  ASSERT_TRUE(m.ok());
  EXPECT_EQ((*m)->name(), "cdlod");
  const auto names = lodMethodNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "cdlod"), names.end());
  const Heightfield f = roughField(65, 65, 7);
  LodConfig c;
  c.cdlodGridQuads = 24;
  EXPECT_FALSE((*m)->build(f, c).ok());
  c.cdlodGridQuads = 32;
  c.cdlodMorphFraction = 1.0f;
  EXPECT_FALSE((*m)->build(f, c).ok());
  c.cdlodMorphFraction = 0.3f;
  EXPECT_TRUE((*m)->build(f, c).ok());
  // A terrain smaller than one node: a single level, always drawn whole.
  const Heightfield small = roughField(33, 33, 8);
  EXPECT_TRUE((*m)->build(small, c).ok());
  DrawList list;
  (*m)->select(View::fromCamera(Camera{}, 64, 64, false), 1.0f, list);
  ASSERT_EQ(list.instances.size(), 1u);
  EXPECT_EQ(list.instances[0].quadrantMask, 0xFu);
}

}  // namespace
}  // namespace krajina
