// CDLOD (Strugar 2009): the shared grid, the min/max quadtree, the level errors and ranges, the morph at the
// level boundaries, and the contract every LOD method meets — watertight, within τ, no popping, culling.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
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

TEST(CdlodTest, StaticMeshIsTheSharedGridInSubBlockRuns) {
  const Heightfield f = roughField(65, 65, 1);
  Built b(f, config(8));
  const StaticMesh& mesh = *b.method.staticMesh();
  const int n = 8, half = 4;
  ASSERT_EQ(mesh.positions.size(), std::size_t((n + 1) * (n + 1)));
  // 16 fine sub-block runs (4 per quadrant: the quadrants' runs follow each other), then the 16 coarse ones
  // (a quarter of the indices each).
  const std::size_t per_sub = std::size_t(6 * 2 * 2), fine = 16 * per_sub;
  ASSERT_EQ(mesh.indices.size(), fine + fine / 4);
  EXPECT_EQ(mesh.positions[std::size_t(2 * (n + 1) + 3)], glm::vec3(3.0f / n, 0.0f, 2.0f / n));
  for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
    const glm::vec3 a = mesh.positions[mesh.indices[k]], p1 = mesh.positions[mesh.indices[k + 1]],
                    p2 = mesh.positions[mesh.indices[k + 2]];
    EXPECT_GT(glm::cross(p1 - a, p2 - a).y, 0.0f) << "triangle " << k / 3 << " faces down";
    // Every vertex of a triangle in sub-block s lies in it (quadrant s/4, its sub-quadrant s%4, both NW, NE,
    // SW, SE); a coarse run's vertices are the even ones, its triangles two quads a side.
    const bool coarse = k >= fine;
    const int sub = coarse ? int((k - fine) / (per_sub / 4)) : int(k / per_sub);
    const CdlodRun run = cdlodSubBlockRun(n, sub, coarse);
    EXPECT_TRUE(k >= run.first && k < run.first + run.count);
    const int quadrant = sub / 4, i0 = (quadrant & 1) * half + (sub & 1) * 2,
              j0 = (quadrant >> 1) * half + (sub >> 1 & 1) * 2;
    EXPECT_EQ(cdlodSubBlockI(n, sub), i0);
    EXPECT_EQ(cdlodSubBlockJ(n, sub), j0);
    for (const glm::vec3& p : {a, p1, p2}) {
      const float i = p.x * n, j = p.z * n;
      EXPECT_TRUE(i >= float(i0) && i <= float(i0 + 2) && j >= float(j0) && j <= float(j0 + 2))
          << "triangle " << k / 3;
      if (coarse) {
        EXPECT_EQ(std::fmod(i, 2.0f), 0.0f) << "triangle " << k / 3;
        EXPECT_EQ(std::fmod(j, 2.0f), 0.0f) << "triangle " << k / 3;
      }
    }
    const float side = coarse ? 2.0f / n : 1.0f / n;
    EXPECT_FLOAT_EQ(glm::cross(p1 - a, p2 - a).y, side * side) << "triangle " << k / 3;
  }
  EXPECT_EQ(b.method.verticesFor(0xF), 81u);
  EXPECT_EQ(b.method.verticesFor(0x1), 25u);
  EXPECT_EQ(b.method.verticesFor(0x3), 45u);  // NW + NE share a column of 5
  EXPECT_EQ(b.method.verticesFor(0x9), 49u);  // NW + SE share the centre
  EXPECT_EQ(b.method.verticesFor(0xF, 0xFFFF), 25u);
  EXPECT_EQ(b.method.verticesFor(0x1, 0x000F), 9u);
  EXPECT_EQ(b.method.verticesFor(0x3, 0x000F), 9u + 25u - 3u);  // the shared column's even vertices
  // The NW sub-block coarse: of its 4 vertices that no other sub-block of the quadrant uses, 1 is even.
  EXPECT_EQ(b.method.verticesFor(0x1, 0x0001), 25u - 3u);
  // Against a count of the distinct vertices the runs reference, for every quadrant mask and a sample of
  // coarse masks.
  std::mt19937 rng(4);
  for (std::uint32_t mask = 1; mask < 16; ++mask)
    for (int trial = 0; trial < 20; ++trial) {
      std::uint32_t coarse = rng() & 0xFFFF;
      for (int q = 0; q < 4; ++q)
        if (!(mask >> q & 1)) coarse &= ~(0xFu << (4 * q));
      std::set<std::uint32_t> used;
      for (int sub = 0; sub < 16; ++sub) {
        if (!(mask >> (sub / 4) & 1)) continue;
        const CdlodRun run = cdlodSubBlockRun(n, sub, coarse >> sub & 1);
        used.insert(mesh.indices.begin() + run.first, mesh.indices.begin() + run.first + run.count);
      }
      EXPECT_EQ(b.method.verticesFor(mask, coarse), used.size()) << "mask " << mask << " coarse " << coarse;
    }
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
  // The method's stated bytes include the tree, the per-node ranges (20 B per node and 4 B per level), the
  // shared grid and the vertex-count table (17^4 entries of 4 B).
  Built b(f, config(32));
  EXPECT_EQ(b.method.nodeRanges().bytes(), 20 * tree.nodeCount() + 4 * std::size_t(tree.levelCount()));
  EXPECT_EQ(b.method.stats().meshBytes,
            b.method.staticMesh()->bytes() + tree.bytes() + b.method.nodeRanges().bytes() + 4 * 83521);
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

// The level-l grid's surface at sample (i, j), from its definition (a vertex every 2^l samples and on the
// last one; cells split NE to SW): independent of the row-by-row evaluation the method uses.
float gridSurface(const Heightfield& f, int l, int i, int j) {
  const int step = 1 << l;
  const int i0 = std::min(i / step * step, (f.width() - 2) / step * step);
  const int j0 = std::min(j / step * step, (f.height() - 2) / step * step);
  const int i1 = std::min(i0 + step, f.width() - 1), j1 = std::min(j0 + step, f.height() - 1);
  const float u = float(i - i0) / float(i1 - i0), v = float(j - j0) / float(j1 - j0);
  const float h00 = f.at(i0, j0), h10 = f.at(i1, j0), h01 = f.at(i0, j1), h11 = f.at(i1, j1);
  if (u + v <= 1.0f) return h00 + u * (h10 - h00) + v * (h01 - h00);
  return h11 + (1.0f - u) * (h01 - h11) + (1.0f - v) * (h10 - h11);
}

TEST(CdlodTest, NodeErrorsAreConservativeNestedAndTightAgainstBruteForce) {
  for (const auto& [w, h, grid] : {std::tuple{97, 81, 8}, std::tuple{129, 129, 16}, std::tuple{70, 45, 4}}) {
    const Heightfield f = roughField(w, h, unsigned(w));
    Built b(f, config(grid));
    const CdlodQuadtree& tree = b.method.quadtree();
    const CdlodNodeRanges& r = b.method.nodeRanges();
    const std::vector<std::vector<float>> raw = cdlodNodeErrors(f, tree);
    for (int l = 0; l < tree.levelCount(); ++l)
      for (int z = 0; z < tree.nodesZ(l); ++z)
        for (int x = 0; x < tree.nodesX(l); ++x) {
          const int q = tree.nodeQuads(l);
          float brute = 0.0f;
          for (int j = z * q; j <= std::min((z + 1) * q, h - 1); ++j)
            for (int i = x * q; i <= std::min((x + 1) * q, w - 1); ++i)
              brute = std::max(brute, std::abs(f.at(i, j) - gridSurface(f, l + 1, i, j)));
          const float e = raw[std::size_t(l)][std::size_t(z * tree.nodesX(l) + x)];
          ASSERT_GE(e, brute - 1e-4f) << w << " level " << l << " node " << x << "," << z;  // conservative
          ASSERT_LE(e, brute + 1e-4f) << w << " level " << l << " node " << x << "," << z;  // and exact
          ASSERT_GE(r.error(l, x, z), e);
          if (l > 0) {  // nested
            for (int cz = 2 * z; cz <= std::min(2 * z + 1, tree.nodesZ(l - 1) - 1); ++cz)
              for (int cx = 2 * x; cx <= std::min(2 * x + 1, tree.nodesX(l - 1) - 1); ++cx)
                ASSERT_GE(r.error(l, x, z), r.error(l - 1, cx, cz));
          }
        }
    // The per-level δ are the nodes' maxima: the running maximum of the whole-terrain pass.
    const std::vector<float> whole = cdlodLevelErrors(f, tree.levelCount());
    float running = 0.0f;
    for (int l = 1; l < tree.levelCount(); ++l) {
      running = std::max(running, whole[std::size_t(l)]);
      EXPECT_NEAR(b.method.levelErrors()[std::size_t(l)], running, 1e-4f) << "level " << l;
    }
  }
}

// The bounds of cdlod.h's "Per-node error bounds and ranges", node by node, for several τ.
TEST(CdlodTest, NodeRangesMeetTheErrorNestingBandFoldAndSmoothnessBounds) {
  const Heightfield odd = testing::oddSizedTerrain();  // nodes cut by the terrain's edge
  for (const Heightfield* field : {&landscape(), &odd}) {
    const Heightfield& f = *field;
    Built b(f, config());
    const CdlodQuadtree& tree = b.method.quadtree();
    const CdlodNodeRanges& r = b.method.nodeRanges();
    const int n = tree.leafQuads();
    ASSERT_GE(tree.levelCount(), 4);
    const View view = View::fromCamera(Camera{}, 1280, 720);
    // On the view axis the contract's δ·H/(2·d·tan(fov/2)); the corners of a 16:9 view at 60° add ~1.78.
    EXPECT_NEAR(cdlodPixelsPerMetre(view) / (360.0f / std::tan(0.5f * view.fovY_rad)), 1.784f, 0.01f);
    int error_tight = 0, nodes = 0, cut_nodes = 0;
    for (float tau : {0.05f, 1.0f, 2.0f, 4.0f}) {
      const float lambda = CdlodLod::lambda(view, tau);
      EXPECT_FLOAT_EQ(lambda, cdlodPixelsPerMetre(view) / tau);
      for (int l = 0; l + 1 < tree.levelCount(); ++l) {
        const float sigma = r.morphStartFraction(l), band = 0.99f - sigma;
        EXPECT_FLOAT_EQ(sigma, l == 0 ? 0.7f : 0.85f);
        const float kappa = 1.0f + 0.25f * band * float(n);
        const int nx = tree.nodesX(l), nz = tree.nodesZ(l);
        for (int z = 0; z < nz; ++z)
          for (int x = 0; x < nx; ++x) {
            ++nodes;
            const float range = r.range(l, x, z, lambda), keep = r.keepRange(l, x, z, lambda);
            // Error: where the node is fully morphed (beyond 0.99·R) its next level is within τ.
            const float error_px = r.error(l, x, z) * cdlodPixelsPerMetre(view) / (0.99f * range);
            ASSERT_LE(error_px, tau * 1.0001f);
            error_tight += error_px > 0.9f * tau;
            // Band: the morph band spans at least one quad of the level.
            ASSERT_GE(band * range, std::ldexp(f.spacing(), l) * 0.999f);
            // Folds and smoothness, only where the terrain's edge cuts the node: the band is at least
            // 1.1/(0.995 − σ/2) target steps (2 quads apart, more with the height), and no neighbour's R is
            // more than κ times this one's. R̂ covers every neighbour's R.
            const bool cut =
                (x + 1) * tree.nodeQuads(l) > f.width() - 1 || (z + 1) * tree.nodeQuads(l) > f.height() - 1;
            cut_nodes += cut;
            if (cut) {
              ASSERT_GE(band * range,
                        1.1f / (0.995f - 0.5f * sigma) * 2.0f * std::ldexp(f.spacing(), l) * 0.999f);
            }
            for (int mz = std::max(z - 1, 0); mz <= std::min(z + 1, nz - 1); ++mz)
              for (int mx = std::max(x - 1, 0); mx <= std::min(x + 1, nx - 1); ++mx) {
                if (cut) {
                  ASSERT_LE(r.range(l, mx, mz, lambda), kappa * range * 1.0001f);
                }
                ASSERT_GE(keep * 1.0001f, r.range(l, mx, mz, lambda));
              }
            // Nesting: σ·R of the parent level's nodes that share a stretch of edge with this one (its
            // parent, and the parent's neighbours across this node's outer west or east and north or south
            // side) covers this one's R̂ plus its box's diagonal.
            const double side = double(tree.nodeQuads(l)) * f.spacing();
            const double dh = double(tree.maxHeight(l, x, z)) - tree.minHeight(l, x, z);
            const auto diagonal = float(std::sqrt(2.0 * side * side + dh * dh));
            ASSERT_LE(diagonal, r.nodeDiagonal(l) * 1.0001f);
            const int px = x / 2, pz = z / 2, sx = x % 2 == 0 ? -1 : 1, sz = z % 2 == 0 ? -1 : 1;
            for (const auto& [mx, mz] : {std::pair{px, pz}, std::pair{px + sx, pz}, std::pair{px, pz + sz}}) {
              if (mx < 0 || mz < 0 || mx >= tree.nodesX(l + 1) || mz >= tree.nodesZ(l + 1)) continue;
              ASSERT_GE(r.morphStartFraction(l + 1) * r.range(l + 1, mx, mz, lambda) * 1.0001f,
                        keep + diagonal)
                  << "level " << l << " node " << x << "," << z;
            }
          }
      }
    }
    // At a small τ the error bound sets the ranges (at 1..4 px on this gentle map the crack bound does).
    EXPECT_GT(error_tight, 0) << "no node's range is set by its error: R is larger than it needs to be";
    EXPECT_EQ(cut_nodes > 0, field == &odd);
    if (field == &odd) continue;
    // Smooth terrain needs shorter ranges than rough terrain (the point of per-node bounds).
    float lo = INFINITY, hi = 0.0f;
    for (int z = 0; z < tree.nodesZ(0); ++z)
      for (int x = 0; x < tree.nodesX(0); ++x)
        lo = std::min(lo, r.range(0, x, z, 100.0f)), hi = std::max(hi, r.range(0, x, z, 100.0f));
    EXPECT_GT(hi, 1.5f * lo);
    EXPECT_GT(nodes, 100);
  }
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

  // A vertex whose target (the even vertex it slides onto) is exactly at the band's start / end from the
  // camera: band [σ·R, 0.99·R] = [4, 6] m for R = 6/0.99, σ = 4/R.
  Heightfield flat(65, 65, 1.0f);
  GridInstance node;
  node.size_m = 16.0f;
  const glm::vec3 camera(0.0f, 0.0f, 0.0f);
  auto band = [&node](float start, float end) {
    const float range = end / 0.99f;
    node.morphRange_m = glm::vec4(range);
    node.morphStartFraction = start / range;
  };
  float k = -1.0f;
  band(4.0f, 6.0f);  // vertex (5, 0) of a 16-quad node; its target (4, 0)
  EXPECT_EQ(cdlodGridVertex(flat, node, 16, 5, 0, camera, &k), glm::vec3(5.0f, 0.0f, 0.0f));
  EXPECT_EQ(k, 0.0f);
  band(3.0f, 5.0f);
  EXPECT_EQ(cdlodGridVertex(flat, node, 16, 5, 0, camera, &k).y, 0.0f);
  EXPECT_NEAR(k, 0.5f, 1e-5f);
  band(2.0f, 4.0f);
  EXPECT_EQ(cdlodGridVertex(flat, node, 16, 5, 0, camera, &k), glm::vec3(4.0f, 0.0f, 0.0f));  // slid onto it
  EXPECT_EQ(k, 1.0f);
  // Even vertices never move; an odd one on an even line shares k with the other such vertex sliding onto
  // the same target; the block's centre leads them by a quarter of what is left times the k of the block's
  // east and south edge midpoints.
  EXPECT_EQ(cdlodGridVertex(flat, node, 16, 4, 2, camera, &k), glm::vec3(4.0f, 0.0f, 2.0f));
  band(5.0f, 9.0f);
  float k_odd_odd = -1.0f, k_odd_even = -1.0f, k_even_odd = -1.0f, k_mid_east = -1.0f, k_south = -1.0f;
  cdlodGridVertex(flat, node, 16, 7, 3, camera, &k_odd_odd);
  cdlodGridVertex(flat, node, 16, 7, 2, camera, &k_odd_even);  // target (6, 2), as the centre's
  cdlodGridVertex(flat, node, 16, 6, 3, camera, &k_even_odd);
  cdlodGridVertex(flat, node, 16, 8, 3, camera, &k_mid_east);  // target (8, 2)
  cdlodGridVertex(flat, node, 16, 7, 4, camera, &k_south);     // target (6, 4)
  EXPECT_EQ(k_odd_even, k_even_odd);
  EXPECT_GT(k_odd_even, 0.05f);
  EXPECT_LT(k_south, 0.995f);
  EXPECT_EQ(k_odd_odd, cdlodCentreK(k_odd_even, k_mid_east, k_south));
  EXPECT_GT(k_odd_odd, k_odd_even);
  EXPECT_EQ(cdlodCentreK(0.0f, 0.0f, 1.0f), 0.0f);  // unmorphed stays the level's grid
  EXPECT_EQ(cdlodCentreK(0.3f, 1.0f, 0.0f), 0.3f);
  EXPECT_EQ(cdlodCentreK(1.0f, 0.2f, 0.7f), 1.0f);  // fully morphed stays the next level's
  EXPECT_EQ(cdlodCentreK(0.0f, 1.0f, 1.0f), 0.25f);
  band(2.0f, 4.0f);

  // The band is the target's: bilinear between the corners' R (NW, NE, SW, SE) at the target's grid place.
  node.morphRange_m = glm::vec4(10.0f, 20.0f, 30.0f, 40.0f);
  node.morphStartFraction = 0.3f;
  const float d = std::hypot(4.0f, 8.0f);  // vertex (5, 8): target (4, 8), u = 0.25, v = 0.5 → R = 22.5
  cdlodGridVertex(flat, node, 16, 5, 8, camera, &k);
  EXPECT_GT(k, 0.1f);
  EXPECT_NEAR(k, (d - 0.3f * 22.5f) / ((0.99f - 0.3f) * 22.5f), 1e-5f);
  // Two nodes that share an edge and its two corners give its vertices the same k, whatever their others.
  GridInstance east = node;
  east.origin_m = {16.0f, 0.0f};
  east.morphRange_m = glm::vec4(20.0f, 7.0f, 40.0f, 3.0f);  // its NW, SW = node's NE, SE
  for (int j = 0; j <= 16; ++j) {
    float k_west = -1.0f, k_east = -2.0f;
    const glm::vec3 a = cdlodGridVertex(flat, node, 16, 16, j, camera, &k_west);
    const glm::vec3 c = cdlodGridVertex(flat, east, 16, 0, j, camera, &k_east);
    EXPECT_EQ(a, c) << "j " << j;
    EXPECT_EQ(k_west, k_east) << "j " << j;
  }
  band(2.0f, 4.0f);

  // On or beyond the terrain's edge (x = 64 here) a vertex stays on the edge and does not morph along it.
  GridInstance border = node;
  border.origin_m = {48.0f, 0.0f};
  border.size_m = 32.0f;                   // 2 m quads: grid line 9 is at x = 66, beyond
  border.morphRange_m = glm::vec4(1e-3f);  // k = 1
  EXPECT_EQ(cdlodGridVertex(flat, border, 16, 9, 3, camera), glm::vec3(64.0f, 0.0f, 4.0f));
  EXPECT_EQ(cdlodGridVertex(flat, border, 16, 8, 3, camera), glm::vec3(64.0f, 0.0f, 4.0f));
  EXPECT_EQ(cdlodGridVertex(flat, border, 16, 7, 3, camera), glm::vec3(60.0f, 0.0f, 4.0f));
}

TEST(CdlodTest, AFullyMorphedNodeIsTheCoarserGrid) {
  const Heightfield f = roughField(65, 65, 4);
  Built b(f, config(8));
  GridInstance fine;
  fine.origin_m = {16.0f, 32.0f};
  fine.size_m = 16.0f;                   // 8 quads of 2 m
  fine.morphRange_m = glm::vec4(1e-3f);  // k = 1 everywhere (every target is farther than 1 mm)
  fine.morphStartFraction = 0.5f;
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
// Every pair of drawn quadrants of different levels that share a stretch of edge: the levels one apart, the
// finer side's vertices there fully morphed and the coarser side's not morphing (the nesting bound, cdlod.h).
// Pairs that meet at a single point are not checked: that bound allows them to be any levels apart.
struct LevelBoundaries {
  int edges = 0;
};
LevelBoundaries checkLevelBoundaries(const Heightfield& f, const DrawList& list, const View& view, int n) {
  const int half = n / 2;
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
      const float along = side < 2 ? q.node->origin_m.y + float(j) * qs : q.node->origin_m.x + float(i) * qs;
      if (along < lo || along > hi) continue;
      float k = 0.0f;
      cdlodGridVertex(f, *q.node, n, i, j, camera, &k);
      ks.push_back(k);
    }
    return ks;
  };
  LevelBoundaries seen;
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
      ++seen.edges;
      EXPECT_EQ(c.node->level, a.node->level + 1) << "levels more than one apart";
      for (float k : edge_ks(a, side_a, lo, hi)) EXPECT_EQ(k, 1.0f) << "finer vertex not fully morphed";
      for (float k : edge_ks(c, side_c, lo, hi)) EXPECT_EQ(k, 0.0f) << "coarser vertex already morphing";
    }
  return seen;
}

TEST(CdlodTest, NodesAtALevelBoundaryMeetWithFullyMorphedVertices) {
  const Heightfield& f = landscape();
  Built b(f, config());
  std::mt19937 rng(5);
  int boundaries = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Camera cam = randomCamera(f, rng);
    const View view = View::fromCamera(cam, 640, 360, trial % 2 == 0);
    DrawList list;
    b.method.select(view, 1.0f + float(trial % 3), list);
    boundaries += checkLevelBoundaries(f, list, view, 16).edges;
  }
  EXPECT_GT(boundaries, 50);  // the test saw level boundaries
}

// ---- The contract of every LOD method ----

TEST(CdlodTest, WatertightOverManyCamerasWithAndWithoutCulling) {
  const Heightfield& f = landscape();
  Built b16(f, config()), b8(f, config(8));  // the default node grid, and the smallest the CLI takes
  std::mt19937 rng(1);
  std::uint64_t degenerate = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Built& b = trial % 2 == 0 ? b16 : b8;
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

// Folds (cdlod.h, "(folds)"): in every 2×2 block of quads of every drawn node inside the terrain, whatever
// k its targets have, no triangle turns over and the one that became a sliver without the centre's lead —
// (1,1)–(1,2)–(2,1), at k = 0 for the block's NW target and k = 1 for its east and south midpoints — keeps a
// doubled area of at least 0.92 quads² (0.926 is its least over all k). Checked on the selections' own
// vertices (cdlodGridVertex), and the blocks that would have been slivers are counted: the ranges no longer
// keep the morph band wide enough to rule them out. Blocks across the terrain's edge (an oblong map whose
// edges cut through nodes), whose outer vertices fold onto the edge, are held to no turned-over triangle.
// A plain with rough patches (±3 m noise in every third 64 m square, 2 m spacing): smooth nodes (short
// ranges) next to rough ones (long ranges) make the morph ranges change fast across a node.
Heightfield plainWithRoughPatches(int width = 257, int height = 257) {
  Heightfield f(width, height, 2.0f);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-3.0f, 3.0f);
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) f.at(i, j) = (i / 32 + j / 32) % 3 == 0 ? noise(rng) : 0.0f;
  f.updateRange();
  return f;
}

TEST(CdlodTest, NoBlockTriangleTurnsOverOrBecomesASliver) {
  const Heightfield rough = plainWithRoughPatches();
  const Heightfield oblong = plainWithRoughPatches(203, 150);  // its edges cut through nodes and blocks
  std::mt19937 rng(9);
  std::uint64_t blocks = 0, would_sliver = 0, edge_blocks = 0;
  for (const auto& [field, n] :
       {std::pair{&landscape(), 16}, std::pair{&landscape(), 8}, std::pair{&rough, 16}, std::pair{&rough, 8},
        std::pair{&oblong, 16}, std::pair{&oblong, 8}}) {
    const Heightfield& f = *field;
    Built b(f, config(n));
    for (int trial = 0; trial < 30; ++trial) {
      const Camera cam = randomCamera(f, rng);
      const View view = View::fromCamera(cam, 480, 270, false);
      DrawList list;
      b.method.select(view, 1.0f + float(trial % 4), list);
      const glm::vec3 camera(view.position_m);
      for (const GridInstance& node : list.instances) {
        const float q = node.size_m / float(n);
        for (int j = 0; j + 2 <= n; j += 2)
          for (int i = 0; i + 2 <= n; i += 2) {
            // Beyond the terrain's edge the vertices fold onto it (step 9): such a block's triangles collapse
            // but must not turn over either; the sliver bound is for whole blocks.
            const bool edge = node.origin_m.x + float(i + 2) * q > f.extentX() ||
                              node.origin_m.y + float(j + 2) * q > f.extentZ();
            if (node.origin_m.x + float(i) * q >= f.extentX() ||
                node.origin_m.y + float(j) * q >= f.extentZ())
              continue;  // wholly beyond: every vertex on the edge, nothing drawn
            edge_blocks += edge;
            glm::vec2 v[3][3];
            float k[3][3];
            for (int b_j = 0; b_j < 3; ++b_j)
              for (int b_i = 0; b_i < 3; ++b_i) {
                const glm::vec3 p = cdlodGridVertex(f, node, n, i + b_i, j + b_j, camera, &k[b_j][b_i]);
                v[b_j][b_i] = glm::vec2(p.x, p.z) / q;
              }
            ++blocks;
            would_sliver += !edge && k[1][2] > 0.9f && k[2][1] > 0.9f && k[0][1] < 0.05f;
            auto area2 = [](glm::vec2 p0, glm::vec2 p1, glm::vec2 p2) {  // doubled, > 0 when not turned
              return (p2.x - p0.x) * (p1.y - p0.y) - (p2.y - p0.y) * (p1.x - p0.x);
            };
            for (int qj = 0; qj < 2; ++qj)
              for (int qi = 0; qi < 2; ++qi) {
                const glm::vec2 a = v[qj][qi], bb = v[qj][qi + 1], c = v[qj + 1][qi], d = v[qj + 1][qi + 1];
                for (const auto& [p0, p1, p2] : {std::array{a, c, bb}, std::array{bb, c, d}}) {
                  if (p0 == p1 || p1 == p2 || p2 == p0) continue;  // collapsed: covers nothing
                  ASSERT_GE(area2(p0, p1, p2), -1e-4f)
                      << "grid " << n << " trial " << trial << " level " << node.level << " block " << i
                      << "," << j << " quad " << qi << "," << qj << " turned over";
                }
              }
            if (edge) continue;
            ASSERT_GE(area2(v[1][1], v[2][1], v[1][2]), 0.92f)
                << "grid " << n << " trial " << trial << " level " << node.level << " block " << i << "," << j
                << ": k " << k[0][1] << " " << k[1][2] << " " << k[2][1];
          }
      }
    }
  }
  EXPECT_GT(blocks, 10000u);
  EXPECT_GT(would_sliver, 0u);  // the case the lead is for occurs
  EXPECT_GT(edge_blocks, 0u);   // blocks across the terrain's edge were checked
}

// Where the block centres' lead matters (NoBlockTriangleTurnsOverOrBecomesASliver): the mesh is watertight
// and within τ (with the morph tolerance) over 50 cameras on the plain with rough patches.
TEST(CdlodTest, OnAPlainWithRoughPatchesWatertightAndWithinTau) {
  const Heightfield f = plainWithRoughPatches();
  Built b8(f, config(8)), b16(f, config(16));
  std::mt19937 rng(13);
  double worst_ratio = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    Built& b = trial % 2 == 0 ? b8 : b16;
    const float tau = 1.0f + float(trial % 4);
    const View view = View::fromCamera(randomCamera(f, rng), 480, 270, trial % 3 != 0);
    const TriangleMesh mesh = drawn(b.method, view, tau);
    const WatertightReport r = checkWatertight(mesh, f, /*cull_outline_ok=*/trial % 3 != 0);
    EXPECT_TRUE(r.watertight()) << "trial " << trial << ": open " << r.openEdges << ", non-manifold "
                                << r.nonManifoldEdges << ", T " << r.tJunctions;
    EXPECT_EQ(r.degenerate, 0u) << "trial " << trial;
    const ScreenErrorReport e = measureScreenSpaceError(f, mesh, view, 2);
    worst_ratio = std::max(worst_ratio, e.maxErrorPx / tau);
  }
  EXPECT_LE(worst_ratio, 1.25);  // the morph tolerance (ScreenSpaceErrorWithinTau)
  EXPECT_GT(worst_ratio, 0.1);   // not vacuous: the mesh is not the full grid
}

// The drawn triangles as a set: each one's three positions, rotated to start at the smallest.
std::multiset<std::array<float, 9>> triangleSet(const TriangleMesh& mesh) {
  std::multiset<std::array<float, 9>> set;
  for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
    std::array<glm::vec3, 3> p{mesh.positions[mesh.indices[k]], mesh.positions[mesh.indices[k + 1]],
                               mesh.positions[mesh.indices[k + 2]]};
    auto less = [](const glm::vec3& u, const glm::vec3& v) {
      return std::tie(u.x, u.y, u.z) < std::tie(v.x, v.y, v.z);
    };
    std::rotate(p.begin(), std::min_element(p.begin(), p.end(), less), p.end());
    set.insert({p[0].x, p[0].y, p[0].z, p[1].x, p[1].y, p[1].z, p[2].x, p[2].y, p[2].z});
  }
  return set;
}

// A quadrant is drawn with its coarse run only where every vertex of its closed square is fully morphed (k =
// 1), so the coarse run draws exactly the triangles the fine run leaves uncollapsed: the same surface.
TEST(CdlodTest, CoarseSubBlocksAreFullyMorphedAndDrawTheSameTriangles) {
  const Heightfield& f = landscape();
  const Heightfield odd = testing::oddSizedTerrain();
  Built b(f, config()), b_odd(odd, config());
  std::mt19937 rng(21);
  std::uint64_t coarse_sub_blocks = 0, fine_sub_blocks = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const bool on_odd = trial % 5 == 4;  // the edge rule: nodes cut by the terrain's border
    const Heightfield& field = on_odd ? odd : f;
    CdlodLod& m = on_odd ? b_odd.method : b.method;
    const Camera cam = randomCamera(field, rng);
    const float error_px = std::array{1.0f, 2.0f, 4.0f}[std::size_t(trial % 3)];
    const View view = View::fromCamera(cam, 480, 270, trial % 2 == 0);
    DrawList list;
    const TriangleMesh mesh = drawn(m, view, error_px, &list);
    const int n = m.gridQuads();
    for (const GridInstance& node : list.instances)
      for (int sub = 0; sub < 16; ++sub) {
        if (!(node.quadrantMask >> (sub / 4) & 1)) continue;
        if (!(node.coarseMask >> sub & 1)) {
          ++fine_sub_blocks;
          continue;
        }
        ++coarse_sub_blocks;
        const int i0 = cdlodSubBlockI(n, sub), j0 = cdlodSubBlockJ(n, sub);
        for (int j = j0; j <= j0 + n / 4; ++j)
          for (int i = i0; i <= i0 + n / 4; ++i) {
            float k = 0.0f;
            cdlodGridVertex(field, node, n, i, j, glm::vec3(view.position_m), &k);
            ASSERT_EQ(k, 1.0f) << "trial " << trial << ": a coarse sub-block's vertex (" << i << ", " << j
                               << ") of a level-" << node.level << " node is not fully morphed";
          }
      }
    DrawList all_fine = list;
    for (GridInstance& node : all_fine.instances) node.coarseMask = 0;
    TriangleMesh fine_mesh;
    m.drawnTriangles(view, all_fine, fine_mesh);
    EXPECT_EQ(triangleSet(mesh), triangleSet(fine_mesh)) << "trial " << trial;
  }
  // Not vacuous: both kinds are drawn.
  EXPECT_GT(coarse_sub_blocks, fine_sub_blocks / 10);
  EXPECT_GT(fine_sub_blocks, 0u);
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
    // mesh exactly (cdlod.h): 25 % of τ. Measured on these cameras: 0.38, 1.04 and 1.70 px for τ = 1, 2, 4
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
    // The narrowest band of a level: (0.99 − σ)·R over its nodes (a target's R is at least its node's).
    const float lambda = CdlodLod::lambda(before, tau);
    double bound = 0.0, pop = 0.0;
    for (int l = 0; l + 1 < m.quadtree().levelCount(); ++l) {
      const auto L = std::size_t(l);
      const double quad = std::ldexp(double(f.spacing()), l);
      double band = INFINITY;
      for (int z = 0; z < m.quadtree().nodesZ(l); ++z)
        for (int x = 0; x < m.quadtree().nodesX(l); ++x)
          band = std::min(band, double(0.99f - m.nodeRanges().morphStartFraction(l)) *
                                    m.nodeRanges().range(l, x, z, lambda));
      // A block centre's k moves by up to 1.5 times as much (cdlodCentreK: k0 + (1 − k0)/4·k_east·k_south).
      const double dk = 1.5 * (step_m / band + (1.0 - 0.995));  // + the snap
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
    for (int sub = 0; sub < 16; ++sub) {
      if (!(node.quadrantMask >> (sub / 4) & 1)) {
        ASSERT_FALSE(node.coarseMask >> sub & 1) << "a coarse sub-block in a quadrant not drawn";
        continue;
      }
      triangles += node.coarseMask >> sub & 1 ? 2 * 2 * 2 : 2 * 4 * 4;
    }
    vertices += b.method.verticesFor(node.quadrantMask, node.coarseMask);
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

TEST(CdlodTest, TheAutomaticGridFollowsTheMapsSize) {
  // 8 quads up to 4097², then the longer side / 256 (rounded up to a power of two).
  EXPECT_EQ(cdlodAutoGridQuads(65, 65), 8);
  EXPECT_EQ(cdlodAutoGridQuads(1025, 1025), 8);
  EXPECT_EQ(cdlodAutoGridQuads(4097, 4097), 8);
  EXPECT_EQ(cdlodAutoGridQuads(4098, 100), 32);
  EXPECT_EQ(cdlodAutoGridQuads(8193, 8193), 32);
  EXPECT_EQ(cdlodAutoGridQuads(300, 16385), 64);
  EXPECT_EQ(cdlodAutoGridQuads(65537, 65537), 256);
  EXPECT_EQ(cdlodAutoGridQuads(131073, 131073), 256);
  // The default config asks for it; an explicit grid is kept.
  ASSERT_EQ(LodConfig{}.cdlodGridQuads, 0);
  const Heightfield f = roughField(257, 129, 3);
  CdlodLod automatic, explicit16;
  ASSERT_TRUE(automatic.build(f, LodConfig{}).ok());
  EXPECT_EQ(automatic.gridQuads(), 8);
  LodConfig c;
  c.cdlodGridQuads = 16;
  ASSERT_TRUE(explicit16.build(f, c).ok());
  EXPECT_EQ(explicit16.gridQuads(), 16);
}

}  // namespace
}  // namespace krajina
