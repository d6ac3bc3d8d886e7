// Geo-MipMapping (de Boer 2000): δ and D_n of a hand-computed block, the morph at the D_n boundaries, the
// morphed level against the coarser one, neighbours at most one level apart, the 16 crack patterns, blocks
// narrower than the block size, and the contract of every LOD method — watertight, within τ, no popping,
// culling.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "krajina/core/generator.h"
#include "krajina/core/geomipmap.h"
#include "krajina/core/lod_checks.h"
#include "krajina/core/views.h"

namespace krajina {
namespace {

// A 2.56 km landscape without erosion (fast), 10 m spacing.
const Heightfield& landscape(int size = 257) {
  static std::map<int, Heightfield> cache;
  auto it = cache.find(size);
  if (it == cache.end()) {
    GeneratorOptions o;
    o.size = size;
    o.seed = 5;
    o.erosion = size <= 257;
    o.threads = 2;
    Result<Heightfield> r = generateTerrain(o);
    EXPECT_TRUE(r.ok());
    it = cache.emplace(size, r.ok() ? std::move(r).value() : Heightfield(2, 2, 1.0f)).first;
  }
  return it->second;
}

// A rough field of any size, 2 m spacing: waves and per-sample noise of ±noise_m.
Heightfield roughField(int w, int h, unsigned seed, float noise_m = 3.0f) {
  Heightfield f(w, h, 2.0f);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-noise_m, noise_m);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      f.at(i, j) = 15.0f * std::sin(float(i) * 0.09f) * std::cos(float(j) * 0.06f) + noise(rng);
  f.updateRange();
  return f;
}

LodConfig blockConfig(int block_size) {
  LodConfig c;
  c.blockSize = block_size;
  return c;
}

// Cameras over (and a little beyond) the terrain, 2 to 400 m above the ground, looking anywhere from steeply
// down to slightly up. Deterministic for a seed.
Camera randomCamera(const Heightfield& f, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Camera c;
  const double x = (-0.1 + 1.2 * unit(rng)) * f.extentX(), z = (-0.1 + 1.2 * unit(rng)) * f.extentZ();
  c.position_m = {x, double(f.sampleBilinear(float(x), float(z))) + 2.0 * std::pow(200.0, unit(rng)), z};
  c.yaw_deg = 360.0 * unit(rng);
  c.pitch_deg = -70.0 + 85.0 * unit(rng);
  return c;
}

TriangleMesh trianglesOf(const GeoMipMapLod& m, const View& view, const DrawList& list) {
  TriangleMesh mesh;
  m.drawnTriangles(view, list, mesh);
  return mesh;
}

// The drawn surface's height at the points (i·step, j·step) inside the terrain (NaN where nothing is drawn).
struct Surface {
  int nx = 0, nz = 0;
  float step_m = 1.0f;
  std::vector<float> h;
  float at(int i, int j) const { return h[std::size_t(j) * nx + i]; }
};
Surface sampleSurface(const TriangleMesh& mesh, const Heightfield& f, float step_m) {
  Surface s;
  s.step_m = step_m;
  s.nx = int(f.extentX() / step_m) + 1, s.nz = int(f.extentZ() / step_m) + 1;
  s.h.assign(std::size_t(s.nx) * s.nz, std::numeric_limits<float>::quiet_NaN());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::vec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                    c = mesh.positions[mesh.indices[t + 2]];
    const float d = (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x);
    if (std::abs(d) < 1e-9f) continue;
    const int i0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}) / step_m))),
              i1 = std::min(s.nx - 1, int(std::ceil(std::max({a.x, b.x, c.x}) / step_m)));
    const int j0 = std::max(0, int(std::floor(std::min({a.z, b.z, c.z}) / step_m))),
              j1 = std::min(s.nz - 1, int(std::ceil(std::max({a.z, b.z, c.z}) / step_m)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const float x = float(i) * step_m, z = float(j) * step_m;
        const float u = ((x - a.x) * (c.z - a.z) - (z - a.z) * (c.x - a.x)) / d;
        const float v = ((b.x - a.x) * (z - a.z) - (b.z - a.z) * (x - a.x)) / d;
        if (u < -1e-5f || v < -1e-5f || u + v > 1.0f + 1e-5f) continue;
        s.h[std::size_t(j) * s.nx + i] = a.y + u * (b.y - a.y) + v * (c.y - a.y);
      }
  }
  return s;
}

// The block a draw draws (its index z·blocksX + x).
std::size_t blockOf(const GeoMipMapLod& m, const DrawRange& r, const Heightfield& f) {
  const int x0 = r.baseVertex % f.width(), z0 = r.baseVertex / f.width();
  return std::size_t(z0 / m.blockQuads()) * std::size_t(m.blocksX()) + std::size_t(x0 / m.blockQuads());
}

// The level of every block in a draw list, by block index (−1: not drawn).
std::vector<int> levelsByBlock(const GeoMipMapLod& m, const DrawList& list, const Heightfield& f) {
  std::vector<int> level(m.blocks().size(), -1);
  for (const DrawRange& r : list.ranges) level[blockOf(m, r, f)] = int(decodeGeoMipDrawCode(r.level).level);
  return level;
}

// ---- build ----

TEST(GeoMipMapTest, RefusesBlockSizesThatAreNotTwoToTheNPlusOne) {
  const Heightfield f = roughField(65, 65, 1);
  for (int bad : {9, 16, 20, 32, 257}) {
    GeoMipMapLod m;
    const Status s = m.build(f, blockConfig(bad));
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.error().message.find("block size"), std::string::npos);
  }
  for (int good : {17, 33, 65, 129}) {
    GeoMipMapLod m;
    EXPECT_TRUE(m.build(f, blockConfig(good)).ok()) << good;
  }
}

TEST(GeoMipMapTest, IsRegisteredAsGeomipmap) {
  auto m = makeLodMethod("geomipmap");
  ASSERT_TRUE(m.ok());
  EXPECT_EQ((*m)->name(), "geomipmap");
  const auto names = lodMethodNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "geomipmap"), names.end());
}

TEST(GeoMipMapTest, StaticMeshHasEverySampleAndItsMorphDelta) {
  const Heightfield f = roughField(70, 50, 2);
  GeoMipMapLod m;
  ASSERT_TRUE(m.build(f, blockConfig(17)).ok());
  const StaticMesh& mesh = *m.staticMesh();
  ASSERT_EQ(mesh.positions.size(), 70u * 50u);
  ASSERT_EQ(mesh.morphDelta_m.size(), 70u * 50u);
  EXPECT_EQ(mesh.positions[71], glm::vec3(2.0f, f.at(1, 1), 2.0f));
  // 16 B per sample and a little for the blocks and the patterns.
  const double per_sample = double(m.stats().meshBytes - mesh.indices.size() * 4) / double(f.sampleCount());
  EXPECT_GT(per_sample, 16.0);
  EXPECT_LT(per_sample, 18.0);  // a small terrain: 15 blocks of 17²
}

TEST(GeoMipMapTest, NarrowLastColumnAndRowAreBlocksOfTheirOwn) {
  // 69 = 4·16 + 5 quads, 49 = 3·16 + 1: the last column is 5 quads wide, the last row 1 quad deep.
  const Heightfield f = roughField(70, 50, 3);
  GeoMipMapLod m;
  ASSERT_TRUE(m.build(f, blockConfig(17)).ok());
  ASSERT_EQ(m.blocksX(), 5);
  ASSERT_EQ(m.blocksZ(), 4);
  const GeoMipBlock& corner = m.blocks().back();
  EXPECT_EQ(corner.quadsX, 5);
  EXPECT_EQ(corner.quadsZ, 1);
  EXPECT_EQ(corner.maxLevel, 0);
  EXPECT_EQ(m.blocks()[4].maxLevel, 0);  // 5 quads: only level 0
  EXPECT_EQ(m.blocks()[0].maxLevel, 4);
  // 118 x 101 with 33: the last column 21 quads (level 0 only), the last row 4 quads (levels 0..2).
  const Heightfield g = roughField(118, 101, 4);
  ASSERT_TRUE(m.build(g, blockConfig(33)).ok());
  EXPECT_EQ(m.blocks()[std::size_t(m.blocksX()) * 3].quadsZ, 4);
  EXPECT_EQ(m.blocks()[std::size_t(m.blocksX()) * 3].maxLevel, 2);
  // Everything drawn covers the terrain exactly once, from far away and close up.
  for (double height : {3000.0, 30.0}) {
    Camera cam;
    cam.position_m = {100.0, height, 120.0};
    cam.pitch_deg = -60;
    const View view = View::fromCamera(cam, 320, 180, false);
    DrawList list;
    m.select(view, 2.0f, list);
    const TriangleMesh mesh = trianglesOf(m, view, list);
    double area = 0.0;
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
      const glm::vec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                      c = mesh.positions[mesh.indices[t + 2]];
      area += 0.5 * double((b.z - a.z) * (c.x - a.x) - (b.x - a.x) * (c.z - a.z));  // > 0: faces up
    }
    EXPECT_NEAR(area, double(g.extentX()) * g.extentZ(), 1e-3 * g.extentX() * g.extentZ()) << height;
    const WatertightReport r = checkWatertight(mesh, g);
    EXPECT_TRUE(r.watertight()) << height << ": open " << r.openEdges << " T " << r.tJunctions;
    EXPECT_EQ(r.degenerate, 0u);
  }
}

// ---- δ, D_n and the morph factor ----

// One 17² block, flat but for two bumps: h(1, 0) = 1 on the north edge (dropped at level 1) and h(4, 4) = 4
// (a level-2 cell centre, dropped at level 3). By hand, δ_L = max |h − S_L| over the block:
//   L = 1 (step 2): the bump at (1,0) is 1 off the line (0,0)-(2,0); the samples next to (4,4) — e.g. (3,4)
//          between (2,4) and (4,4) — lie 4/2 = 2 below the surface: δ_1 = 2.
//   L = 2 (step 4): (3,4) lies 3/4·4 = 3 below it: δ_2 = 3.   L = 3, 4: (4,4) itself is dropped: δ = 4.
// (de Boer's per-level maximum of "dropped vertex minus the average of its two neighbours" alone would give
// 1, 0, 4, 0: the samples around a kept bump are missed.) With n = 1, t = 0.5 (A = 2), τ = 2 px,
// v_res = 400 px (T = 0.01): C = 200 and D = 0, 400, 600, 800, 800 m. The switch distances are D times the
// off-axis factor (square viewport: sqrt(1 + 0.25)·sqrt(1 + 0.25·2) = sqrt(1.875)), the last one spread to
// 1.1 times the one before: 0, 400k, 600k, 800k, 880k.
const float kOffAxis = std::sqrt(1.875f);
Heightfield twoBumps() {
  Heightfield f(17, 17, 1.0f);
  f.at(1, 0) = 1.0f;
  f.at(4, 4) = 4.0f;
  f.updateRange();
  return f;
}
Camera handCamera(double height_above_block_m) {
  Camera cam;
  cam.fovY_deg = 2.0 * std::atan(0.5) * 180.0 / 3.14159265358979323846;  // t / n = tan(fovY / 2) = 0.5
  cam.position_m = {8.0, 4.0 + height_above_block_m, 8.0};               // the block's top is at 4 m
  cam.pitch_deg = -89.0;
  return cam;
}

TEST(GeoMipMapTest, MinimumDistancesMatchAHandComputedBlock) {
  EXPECT_DOUBLE_EQ(geoMipDistanceFactor(1.0, 0.5, 2.0, 400), 200.0);
  EXPECT_DOUBLE_EQ(geoMipDistanceFactor(0.1, -0.05, 2.0, 400), 200.0);  // |t|; only n / t matters
  EXPECT_DOUBLE_EQ(geoMipDistanceFactor(1.0, 0.5, 1.0, 400), 400.0);    // half the error, twice the distance

  const Heightfield f = twoBumps();
  GeoMipMapLod m;
  ASSERT_TRUE(m.build(f, blockConfig(17)).ok());
  ASSERT_EQ(m.blocks().size(), 1u);
  const GeoMipBlock& b = m.blocks()[0];
  EXPECT_EQ(b.maxLevel, 4);
  const float delta[] = {0, 2, 3, 4, 4};
  for (int level = 0; level <= 4; ++level) EXPECT_FLOAT_EQ(b.delta_m[level], delta[level]) << level;
  EXPECT_EQ(b.lo, glm::vec3(0, 0, 0));
  EXPECT_EQ(b.hi, glm::vec3(16, 4, 16));

  DrawList list;
  m.select(View::fromCamera(handCamera(100.0), 400, 400, false), 2.0f, list);
  EXPECT_NEAR(geoMipOffAxisFactor(0.5, 1.0), kOffAxis, 1e-6);
  EXPECT_NEAR(geoMipOffAxisFactor(std::tan(3.14159265358979 / 6.0), 16.0 / 9.0), 1.784, 0.001);
  const float d[] = {0, 400, 600, 800, 800};
  const float sw[] = {0, 400 * kOffAxis, 600 * kOffAxis, 800 * kOffAxis, 880 * kOffAxis};
  for (int level = 0; level <= 4; ++level) {
    EXPECT_NEAR(m.minDistance_m(0, level), d[level], 1e-3f * d[level]) << level;
    EXPECT_NEAR(m.switchDistance_m(0, level), sw[level], 1e-3f * sw[level]) << level;
  }
  // Recomputed when τ changes (not per frame): τ = 1 doubles them.
  m.select(View::fromCamera(handCamera(100.0), 400, 400, false), 1.0f, list);
  EXPECT_NEAR(m.minDistance_m(0, 3), 1600.0f, 1.0f);

  // δv (eq. 6): (1,0) between (0,0) and (2,0); (4,4) on the diagonal (0,0)-(8,8) of its level-3 cell;
  // (3,4) between (2,4) and (4,4).
  const auto& delta_v = m.staticMesh()->morphDelta_m;
  EXPECT_FLOAT_EQ(delta_v[1], 1.0f);
  EXPECT_FLOAT_EQ(delta_v[4 * 17 + 4], 4.0f);
  EXPECT_FLOAT_EQ(delta_v[4 * 17 + 3], -2.0f);
  EXPECT_FLOAT_EQ(delta_v[0], 0.0f);  // corners are never dropped
  EXPECT_FLOAT_EQ(delta_v[16 * 17 + 16], 0.0f);
}

TEST(GeoMipMapTest, MorphIsZeroAtDnAndOneAtDnPlusOne) {
  const Heightfield f = twoBumps();
  GeoMipMapLod m;
  ASSERT_TRUE(m.build(f, blockConfig(17)).ok());
  // The camera straight above the block: its distance to the bounding box is its height above 4 m.
  auto at = [&](double d) {
    DrawList list;
    m.select(View::fromCamera(handCamera(d), 400, 400, false), 2.0f, list);
    EXPECT_EQ(list.ranges.size(), 1u);
    return std::make_pair(decodeGeoMipDrawCode(list.ranges[0].level).level, list.ranges[0].morph);
  };
  const double k = kOffAxis, d1 = 400 * k, d2 = 600 * k, d3 = 800 * k, d4 = 880 * k;
  auto [l0, t0] = at(0.75 * d1);
  EXPECT_EQ(l0, 0u);
  EXPECT_NEAR(t0, 0.75f, 1e-4f);  // between D_0 = 0 and D_1
  auto [l1, t1] = at(d1 + 0.01);
  EXPECT_EQ(l1, 1u);
  EXPECT_NEAR(t1, 0.0f, 1e-4f);  // t = 0 at D_1
  auto [l2, t2] = at(0.5 * (d1 + d2));
  EXPECT_EQ(l2, 1u);
  EXPECT_NEAR(t2, 0.5f, 1e-4f);
  auto [l3, t3] = at(d2 - 0.01);
  EXPECT_EQ(l3, 1u);
  EXPECT_NEAR(t3, 1.0f, 1e-4f);  // t = 1 at D_2 ...
  auto [l4, t4] = at(d2 + 0.01);
  EXPECT_EQ(l4, 2u);
  EXPECT_NEAR(t4, 0.0f, 1e-4f);  // ... where level 2 takes over at t = 0
  auto [l5, t5] = at(0.5 * (d3 + d4));
  EXPECT_EQ(l5, 3u);
  EXPECT_NEAR(t5, 0.5f, 1e-4f);  // in the spread range
  EXPECT_EQ(at(5000.0), std::make_pair(4u, 0.0f));
}

// ---- geomorphing: at t = 1 a block is its coarser level ----

void expectMorphedEqualsCoarser(const Heightfield& f, int block_size, unsigned seed) {
  GeoMipMapLod m;
  ASSERT_TRUE(m.build(f, blockConfig(block_size)).ok());
  const View view = View::fromCamera(Camera{}, 64, 64, false);
  std::mt19937 rng(seed);
  float max_delta = 0.0f;
  for (float d : m.staticMesh()->morphDelta_m) max_delta = std::max(max_delta, std::abs(d));
  for (int round = 0; round < 4; ++round) {
    // Random integer levels k below each block's coarsest (the pass then spaces neighbours ≤ 0.5 apart).
    std::vector<float> k(m.blocks().size());
    for (std::size_t b = 0; b < k.size(); ++b) {
      const int top = std::max(0, m.blocks()[b].maxLevel - 1);
      k[b] = float(std::uniform_int_distribution<int>(0, top)(rng));
    }
    std::vector<float> nearly(k.size()), coarser(k.size()), unmorphed(k.size());
    for (std::size_t b = 0; b < k.size(); ++b) {
      const bool can = m.blocks()[b].maxLevel > 0;
      nearly[b] = can ? k[b] + 1.0f - 1e-6f : 0.0f;
      coarser[b] = can ? k[b] + 1.0f : 0.0f;
      unmorphed[b] = k[b];
    }
    DrawList a, b, c;
    m.selectLevels(view, nearly, a);
    m.selectLevels(view, coarser, b);
    m.selectLevels(view, unmorphed, c);
    const Surface sa = sampleSurface(trianglesOf(m, view, a), f, 0.25f * f.spacing());
    const Surface sb = sampleSurface(trianglesOf(m, view, b), f, 0.25f * f.spacing());
    const Surface sc = sampleSurface(trianglesOf(m, view, c), f, 0.25f * f.spacing());
    float worst = 0.0f, unmorphed_worst = 0.0f;
    for (std::size_t q = 0; q < sa.h.size(); ++q) {
      ASSERT_FALSE(std::isnan(sa.h[q]) || std::isnan(sb.h[q])) << q;
      worst = std::max(worst, std::abs(sa.h[q] - sb.h[q]));
      unmorphed_worst = std::max(unmorphed_worst, std::abs(sc.h[q] - sb.h[q]));
    }
    // Exact but for the edge morphs' 1/63 steps: an edge whose morph sits on a rounding boundary (here the
    // terrain's outline at t = 0.5 − 1e-6 and 0.5) differs by one step.
    const float tolerance = max_delta / 63.0f + 1e-4f * std::max(1.0f, max_delta);
    EXPECT_LT(worst, tolerance) << "round " << round;
    EXPECT_GT(unmorphed_worst, 4.0f * tolerance) << "without the morph the levels differ";
  }
}

TEST(GeoMipMapTest, AtMorphOneABlockIsItsCoarserLevel) {
  expectMorphedEqualsCoarser(roughField(129, 129, 7), 33, 1);
  expectMorphedEqualsCoarser(roughField(105, 81, 8), 17, 2);   // last column 8 quads wide
  expectMorphedEqualsCoarser(roughField(113, 105, 9), 33, 3);  // last column 16 quads, last row 8 deep
}

// ---- crack fixing ----

TEST(GeoMipMapTest, NeighboursAreAtMostOneLevelApart) {
  const Heightfield& f = landscape();
  GeoMipMapLod m;
  ASSERT_TRUE(m.build(f, blockConfig(17)).ok());
  const int bx = m.blocksX(), bz = m.blocksZ();
  auto check = [&](const DrawList& list, const char* what) {
    const std::vector<int> level = levelsByBlock(m, list, f);
    int spread = 0;
    for (const DrawRange& r : list.ranges) {
      const GeoMipDrawCode code = decodeGeoMipDrawCode(r.level);
      const int id = int(blockOf(m, r, f));
      for (int k = 0; k < 4; ++k) {
        const int nb = m.blocks()[std::size_t(id)].neighbour[k];
        if (nb < 0) {
          EXPECT_EQ((code.coarserEdges >> k) & 1u, 0u) << what;
          continue;
        }
        EXPECT_GE(level[nb], 0);
        EXPECT_LE(std::abs(level[nb] - int(code.level)), 1) << what << " block " << id << " edge " << k;
        EXPECT_EQ((code.coarserEdges >> k) & 1u, level[nb] > int(code.level) ? 1u : 0u) << what;
        spread = std::max(spread, std::abs(level[nb] - int(code.level)));
      }
    }
    return spread;
  };
  std::mt19937 rng(21);
  int spread = 0;
  for (int n = 0; n < 20; ++n) {
    const View view = View::fromCamera(randomCamera(f, rng), 640, 360, false);
    DrawList list;
    m.select(view, 1.0f + float(n % 3), list);
    ASSERT_EQ(list.ranges.size(), std::size_t(bx * bz));
    spread = std::max(spread, check(list, "select"));
  }
  EXPECT_EQ(spread, 1);  // levels do differ, by one
  // The pass enforces it, lowering the coarser: all blocks at level 4 but one at 0 become
  // λ = min(4, 0.5·distance) — so neighbours' λ differ by at most 0.5 and their levels by at most 1.
  std::vector<float> lam(std::size_t(bx * bz), 4.0f);
  lam[std::size_t(5 * bx + 7)] = 0.0f;
  DrawList list;
  m.selectLevels(View::fromCamera(Camera{}, 64, 64, false), lam, list);
  check(list, "one fine block");
  const std::vector<int> level = levelsByBlock(m, list, f);
  EXPECT_EQ(level[std::size_t(5 * bx + 7)], 0);
  EXPECT_EQ(level[std::size_t(5 * bx + 8)], 0);  // λ 0.5
  EXPECT_EQ(level[std::size_t(5 * bx + 9)], 1);  // λ 1.0
  EXPECT_EQ(level[std::size_t(7 * bx + 9)], 2);  // λ 2.0
  EXPECT_EQ(level[0], 4);
  for (std::size_t b = 0; b < m.blocks().size(); ++b)
    for (int nb : m.blocks()[b].neighbour)
      if (nb >= 0) {
        EXPECT_LE(std::abs(m.lambdas()[b] - m.lambdas()[std::size_t(nb)]), 0.5f + 1e-6f);
      }
}

// A same-level edge never morphs ahead of the block further along it (its vertices lie in both blocks, so at
// least as far as that block's nearest point): the 4.12 px at τ = 4 that `bench lod` measured on a rough
// 4097² map came from edges at min(1, 2·min(t_a, t_b)), up to half a level ahead of both blocks.
TEST(GeoMipMapTest, SameLevelEdgesMorphNoFurtherThanTheirBlocks) {
  const Heightfield& f = landscape();
  GeoMipMapLod m;
  ASSERT_TRUE(m.build(f, blockConfig(17)).ok());
  std::mt19937 rng(5);
  int shared = 0, halfway = 0;
  for (int n = 0; n < 20; ++n) {
    const View view = View::fromCamera(randomCamera(f, rng), 640, 360, false);
    DrawList list;
    m.select(view, 1.0f + float(n % 3), list);
    std::vector<float> morph(m.blocks().size(), -1.0f);
    std::vector<int> level(m.blocks().size(), -1);
    for (const DrawRange& r : list.ranges) {
      const int id = int(blockOf(m, r, f));
      morph[std::size_t(id)] = r.morph;
      level[std::size_t(id)] = int(decodeGeoMipDrawCode(r.level).level);
    }
    for (const DrawRange& r : list.ranges) {
      const GeoMipDrawCode code = decodeGeoMipDrawCode(r.level);
      const int id = int(blockOf(m, r, f));
      for (int k = 0; k < 4; ++k) {
        const int nb = m.blocks()[std::size_t(id)].neighbour[k];
        if (nb < 0 || level[std::size_t(nb)] != int(code.level)) continue;
        const float a = morph[std::size_t(id)], b = morph[std::size_t(nb)];
        const float edge = float(code.edgeMorph[std::size_t(k)]) / 63.0f;
        ++shared;
        halfway += std::min(a, b) > 0.05f && std::max(a, b) < 0.45f;
        EXPECT_LE(edge, std::max(a, b) + 1e-6f) << "block " << id << " edge " << k;
        // ... and keeps up with it once both are half-way (λ differ by <= 0.5), so the edge is at 1 when
        // the block further along switches level: no pop.
        if (std::min(a, b) >= 0.5f) {
          EXPECT_GE(edge, std::max(a, b) - 1.0f / 63.0f) << "block " << id << " edge " << k;
        }
      }
    }
  }
  EXPECT_GT(shared, 1000);
  EXPECT_GT(halfway, 10);  // edges where min(1, 2·min) would run ahead were seen
}

TEST(GeoMipMapTest, EachCrackPatternIsWatertightAgainstCoarserNeighbours) {
  // 3 x 3 blocks; the centre at level L, its edge neighbours at L + 1 where the mask says, else L, the corner
  // blocks at L + 1 (within 0.5 of every edge neighbour's λ). All 16 masks on every level that has a coarser
  // one, at two morph factors.
  for (int block_size : {17, 33}) {
    const int s = block_size - 1;
    const Heightfield f = roughField(3 * s + 1, 3 * s + 1, unsigned(block_size));
    GeoMipMapLod m;
    ASSERT_TRUE(m.build(f, blockConfig(block_size)).ok());
    const View view = View::fromCamera(Camera{}, 64, 64, false);
    const int levels = std::countr_zero(unsigned(s));
    for (int level = 0; level < levels; ++level) {
      for (unsigned mask = 0; mask < 16; ++mask) {
        for (float frac : {0.6f, 0.9f}) {
          std::vector<float> lam(9, float(level) + frac + 0.5f);
          lam[4] = float(level) + frac;
          const int edge_block[4] = {1, 5, 7, 3};  // N, E, S, W of the centre
          for (int k = 0; k < 4; ++k)
            if (!((mask >> k) & 1u)) lam[std::size_t(edge_block[k])] = float(level) + frac;
          DrawList list;
          m.selectLevels(view, lam, list);
          ASSERT_EQ(list.ranges.size(), 9u);
          const auto centre_range =
              std::find_if(list.ranges.begin(), list.ranges.end(),
                           [&](const DrawRange& r) { return r.baseVertex == s * f.width() + s; });
          ASSERT_NE(centre_range, list.ranges.end());
          const GeoMipDrawCode centre = decodeGeoMipDrawCode(centre_range->level);
          EXPECT_EQ(centre.level, unsigned(level));
          EXPECT_EQ(centre.coarserEdges, mask);
          const WatertightReport r = checkWatertight(trianglesOf(m, view, list), f);
          EXPECT_TRUE(r.watertight()) << "block " << block_size << " level " << level << " mask " << mask
                                      << " morph " << frac << ": open " << r.openEdges << ", T "
                                      << r.tJunctions << ", non-manifold " << r.nonManifoldEdges;
          EXPECT_EQ(r.degenerate, 0u);
        }
      }
    }
  }
}

TEST(GeoMipMapTest, WatertightOverRandomCameras) {
  // 60 cameras, each with culling off and on, on a regular terrain and one with narrow last blocks.
  std::mt19937 rng(1234);
  const Heightfield regular = roughField(129, 129, 5, 0.02f), ragged = roughField(150, 140, 6, 0.02f);
  struct Case {
    const Heightfield* field;
    int block_size;
  };
  const Case cases[] = {{&regular, 17}, {&ragged, 33}};
  int tested = 0, stitched = 0, morphing = 0;
  for (const Case& c : cases) {
    GeoMipMapLod m;
    ASSERT_TRUE(m.build(*c.field, blockConfig(c.block_size)).ok());
    for (int n = 0; n < 30; ++n) {
      const Camera cam = randomCamera(*c.field, rng);
      const float error_px = float(1 << (n % 3));
      for (bool cull : {false, true}) {
        const View view = View::fromCamera(cam, 640, 360, cull);
        DrawList list;
        m.select(view, error_px, list);
        if (list.ranges.empty()) continue;
        const WatertightReport r = checkWatertight(trianglesOf(m, view, list), *c.field, cull);
        EXPECT_TRUE(r.watertight()) << "camera " << n << " cull " << cull << ": open " << r.openEdges
                                    << ", T " << r.tJunctions << ", non-manifold " << r.nonManifoldEdges;
        EXPECT_EQ(r.degenerate, 0u);
        ++tested;
        for (const DrawRange& dr : list.ranges) {
          stitched += decodeGeoMipDrawCode(dr.level).coarserEdges != 0;
          morphing += dr.morph > 0.0f;
        }
      }
    }
  }
  EXPECT_GE(tested, 100);
  EXPECT_GT(stitched, 100);  // the cameras do exercise the crack fixing ...
  EXPECT_GT(morphing, 100);  // ... and the morphing
}

// ---- error, popping, culling ----

TEST(GeoMipMapTest, ScreenSpaceErrorStaysWithinTau) {
  const Heightfield& f = landscape(513);
  GeoMipMapLod m;
  ASSERT_TRUE(m.build(f, blockConfig(33)).ok());
  std::vector<Camera> cams = {defaultCamera(f), flightCamera(f, 10, 100), flightCamera(f, 40, 100)};
  Camera low = flightCamera(f, 70, 100);
  low.position_m.y = f.sampleBilinear(float(low.position_m.x), float(low.position_m.z)) + 15.0;
  cams.push_back(low);
  for (float tau : {1.0f, 2.0f, 4.0f}) {
    double worst = 0.0;
    for (const Camera& cam : cams) {
      const View view = View::fromCamera(cam, 640, 360, true);
      DrawList list;
      m.select(view, tau, list);
      const ScreenErrorReport r = measureScreenSpaceError(f, trianglesOf(m, view, list), view, 2);
      EXPECT_GT(r.samples, 1000u);
      EXPECT_EQ(r.uncovered, 0u);
      worst = std::max(worst, r.maxErrorPx);
    }
    EXPECT_LE(worst, double(tau)) << "τ = " << tau;
    EXPECT_GT(worst, 0.3 * tau) << "the method simplifies";
  }
}

// Zeroes the morph of every draw: what the same selection would draw without geomorphing.
DrawList withoutMorph(DrawList list) {
  for (DrawRange& r : list.ranges) {
    GeoMipDrawCode code = decodeGeoMipDrawCode(r.level);
    code.edgeMorph = {0, 0, 0, 0};
    r.level = encodeGeoMipDrawCode(code);
    r.morph = 0.0f;
  }
  return list;
}

TEST(GeoMipMapTest, ASmallCameraStepMovesNoVertexFar) {
  const Heightfield& f = landscape();
  GeoMipMapLod m;
  ASSERT_TRUE(m.build(f, blockConfig(17)).ok());
  float max_delta_v = 0.0f;
  for (float d : m.staticMesh()->morphDelta_m) max_delta_v = std::max(max_delta_v, std::abs(d));
  // Steps of 0.5 m: along the flight path (lowered, so that levels change), and straight up through the
  // switch distance of the block below the camera (so that a level does switch within the step).
  std::vector<std::pair<Camera, glm::dvec3>> steps;
  for (int frame = 0; frame < 8; ++frame) {
    Camera cam = flightCamera(f, frame * 12, 96);
    cam.position_m.y -= 20.0;
    steps.emplace_back(cam, 0.5 * cam.forward());
  }
  DrawList list;
  m.select(View::fromCamera(defaultCamera(f), 640, 360, false), 1.0f, list);  // the switch distances
  for (int b : {40, 75, 120, 200}) {
    const GeoMipBlock& block = m.blocks()[std::size_t(b)];
    Camera cam;
    cam.pitch_deg = -89.0;
    cam.position_m = {0.5 * (block.lo.x + block.hi.x), block.hi.y + m.switchDistance_m(b, 2) - 0.25,
                      0.5 * (block.lo.z + block.hi.z)};
    steps.emplace_back(cam, glm::dvec3(0.0, 0.5, 0.0));
  }
  float worst = 0.0f, unmorphed_worst = 0.0f;
  int changed = 0;
  for (auto [cam, step] : steps) {
    const View before = View::fromCamera(cam, 640, 360, false);
    cam.position_m += step;
    const View after = View::fromCamera(cam, 640, 360, false);
    DrawList a, b;
    m.select(before, 1.0f, a);
    m.select(after, 1.0f, b);
    const Surface sa = sampleSurface(trianglesOf(m, before, a), f, f.spacing());
    const Surface sb = sampleSurface(trianglesOf(m, after, b), f, f.spacing());
    const Surface ua = sampleSurface(trianglesOf(m, before, withoutMorph(a)), f, f.spacing());
    const Surface ub = sampleSurface(trianglesOf(m, after, withoutMorph(b)), f, f.spacing());
    for (std::size_t q = 0; q < sa.h.size(); ++q) {
      const float d = std::abs(sa.h[q] - sb.h[q]);
      worst = std::max(worst, d);
      changed += d > 1e-4f;
      unmorphed_worst = std::max(unmorphed_worst, std::abs(ua.h[q] - ub.h[q]));
    }
  }
  // A 0.5 m step moves t by well under 1 % and an edge morph by at most one 1/63 step; δv reaches 166 m on
  // this landscape (measured: 0.14 m; without geomorphing the same steps move the surface by 19.7 m).
  const float bound = 0.5f;
  EXPECT_GT(max_delta_v, 50.0f);
  EXPECT_GT(changed, 0);                      // the steps do change the surface ...
  EXPECT_LT(worst, bound);                    // ... but little,
  EXPECT_GT(unmorphed_worst, 10.0f * bound);  // while without geomorphing the level switches pop
}

TEST(GeoMipMapTest, CullingDrawsASubsetOfTheSameBlocks) {
  const Heightfield& f = landscape();
  Camera cam;
  cam.position_m = {1280.0, 600.0, 1280.0};  // the centre, looking north
  cam.pitch_deg = -20;
  std::mt19937 rng(99);
  for (int block_size : {17, 33}) {
    GeoMipMapLod m;
    ASSERT_TRUE(m.build(f, blockConfig(block_size)).ok());
    for (int n = 0; n < 12; ++n) {
      DrawList culled, all;
      m.select(View::fromCamera(cam, 640, 360, true), 2.0f, culled);
      m.select(View::fromCamera(cam, 640, 360, false), 2.0f, all);
      EXPECT_EQ(all.ranges.size(), m.blocks().size());
      if (n == 0) {
        EXPECT_GT(culled.ranges.size(), 0u);
        EXPECT_LT(culled.ranges.size(), all.ranges.size() * 6 / 10);  // the southern half is behind
      }
      // Levels do not depend on culling (only blocks near the visible ones get their levels computed, and
      // that must not matter): each drawn block is drawn exactly as without culling.
      std::map<std::int32_t, DrawRange> by_base;
      for (const DrawRange& r : all.ranges) by_base[r.baseVertex] = r;
      for (const DrawRange& r : culled.ranges) {
        const DrawRange& o = by_base.at(r.baseVertex);
        EXPECT_EQ(r.firstIndex, o.firstIndex);
        EXPECT_EQ(r.level, o.level);
        EXPECT_EQ(r.morph, o.morph);
      }
      cam = randomCamera(f, rng);
      if (n == 5) {
        // Just east of the boundary between groups of 8 x 8 17-blocks (1280 m), low, looking east: the
        // blocks right behind the camera are out of view but decide the levels of those in front of it.
        cam.position_m = {1281.0, double(f.sampleBilinear(1281.0f, 600.0f)) + 2.0, 600.0};
        cam.yaw_deg = 90.0;
        cam.pitch_deg = 0.0;
      }
    }
  }
}

TEST(GeoMipMapTest, TrianglesFaceUpAndCountsAddUp) {
  const Heightfield& f = landscape();
  GeoMipMapLod m;
  ASSERT_TRUE(m.build(f, blockConfig(33)).ok());
  const View view = View::fromCamera(defaultCamera(f), 640, 360, true);
  DrawList list;
  m.select(view, 1.0f, list);
  const TriangleMesh mesh = trianglesOf(m, view, list);
  EXPECT_EQ(mesh.indices.size() / 3, list.triangles);
  EXPECT_EQ(mesh.positions.size(), list.vertices);  // one copy per vertex per block
  for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
    const glm::vec3 a = mesh.positions[mesh.indices[k]], b = mesh.positions[mesh.indices[k + 1]],
                    c = mesh.positions[mesh.indices[k + 2]];
    ASSERT_GT((b.z - a.z) * (c.x - a.x) - (b.x - a.x) * (c.z - a.z), 0.0f) << "triangle " << k / 3;
  }
  EXPECT_GT(m.stats().lastSelectMs, 0.0);
}

TEST(GeoMipMapTest, DrawCodeRoundTrips) {
  GeoMipDrawCode c;
  c.level = 6;
  c.coarserEdges = 0b1010;
  c.edgeMorph = {0, 63, 17, 42};
  const GeoMipDrawCode d = decodeGeoMipDrawCode(encodeGeoMipDrawCode(c));
  EXPECT_EQ(d.level, 6u);
  EXPECT_EQ(d.coarserEdges, 0b1010u);
  EXPECT_EQ(d.edgeMorph, c.edgeMorph);
  // The vertex formula: an interior vertex dropped at level + 1 morphs with the draw's t, an edge vertex
  // with its edge's morph (on a stitched edge: only what level + 2 drops), anything else not at all.
  const std::uint32_t w = 100, s = 32;
  GeoMipDrawCode e;
  e.level = 1;
  e.coarserEdges = 0b0001;  // north stitched
  e.edgeMorph = {21, 63, 0, 42};
  const std::uint32_t code = encodeGeoMipDrawCode(e);
  EXPECT_FLOAT_EQ(geoMipVertexMorph(code, 0.25f, 2 * w + 6, w, s), 0.25f);           // (6, 2): lsb 1
  EXPECT_FLOAT_EQ(geoMipVertexMorph(code, 0.25f, 4 * w + 8, w, s), 0.0f);            // (8, 4): lsb 2
  EXPECT_FLOAT_EQ(geoMipVertexMorph(code, 0.25f, 0 * w + 4, w, s), 1.0f / 3.0f);     // N edge, (4, 0): lsb 2
  EXPECT_FLOAT_EQ(geoMipVertexMorph(code, 0.25f, 0 * w + 2, w, s), 0.0f);            // N edge, lsb 1
  EXPECT_FLOAT_EQ(geoMipVertexMorph(code, 0.25f, 6 * w + 32, w, s), 1.0f);           // E edge, (32, 6)
  EXPECT_FLOAT_EQ(geoMipVertexMorph(code, 0.25f, 10 * w + 0, w, s), 42.0f / 63.0f);  // W edge, (0, 10)
  EXPECT_FLOAT_EQ(geoMipVertexMorph(code, 0.25f, 0, w, s), 0.0f);                    // a corner
}

}  // namespace
}  // namespace krajina
