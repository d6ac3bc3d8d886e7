// The nested rings (rings.h): the thesis's Table 2 counts, the mesh's symmetry and stitching, watertightness,
// screen-space error against τ, no popping, snapping, culling, and the CPU twin against the height update.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "krajina/core/generator.h"
#include "krajina/core/lod_checks.h"
#include "krajina/core/rings.h"
#include "krajina/core/views.h"
#include "lod_test_support.h"

namespace krajina {
namespace {

// A 257² landscape of gentle relief: the error analysis's worst cell sets every distance, so a steep one
// would make the τ layouts (and the tests) large.
const Heightfield& gentle() {
  static const Heightfield field = [] {
    GeneratorOptions o;
    o.size = 257;
    o.seed = 3;
    o.spacing_m = 10.0f;
    o.heightRange_m = 100.0f;
    o.erosion = false;
    return generateTerrain(o).value();
  }();
  return field;
}

constexpr int kWidth = 320, kHeight = 180;

LodConfig forError(float error_px) {
  LodConfig c;
  c.ringErrorPx = error_px;
  c.ringProjectionScale_px =
      float(kHeight) / (2.0f * std::tan(0.5f * float(60.0 * 3.14159265358979 / 180.0)));
  return c;
}

std::unique_ptr<RingsLod> built(const Heightfield& f, const LodConfig& config) {
  auto m = std::make_unique<RingsLod>();
  const Status st = m->build(f, config);
  EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error().message);
  return m;
}

Camera randomCamera(std::mt19937& rng, const Heightfield& f) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Camera c;
  const double x = u(rng) * f.extentX(), z = u(rng) * f.extentZ();
  c.position_m = {x, f.sampleBilinear(float(x), float(z)) + 2.0 + 150.0 * u(rng) * u(rng), z};
  c.yaw_deg = 360.0 * u(rng);
  c.pitch_deg = -60.0 * u(rng);
  return c;
}

TriangleMesh drawn(RingsLod& m, const View& view) {
  return testing::drawnMesh(m, view, 1.0f);
}

using testing::HeightProbe;

// ---- The thesis's mesh and Table 2 ----

TEST(RingsTest, TheThesisLayoutHasAbout40000Triangles) {
  const RingLayout layout = thesisRingLayout();
  ASSERT_EQ(layout.levels.size(), 6u);
  EXPECT_EQ(layout.triangles(), 39552u);  // 4 · (2·32² + 5·(2·(32² − 16²) + 32))
  EXPECT_EQ(layout.snapStep_samples(), 32);
  EXPECT_FALSE(layout.popFree);  // ring 1 is 32 samples thick, as wide as a snap jump
}

TEST(RingsTest, DuplicateVariantsReproduceTheThesisVertexCounts) {
  const std::vector<RingTable2Row> rows = measureRingTable2(gentle(), 1);
  ASSERT_EQ(rows.size(), 6u);
  std::map<RingDuplicateSearch, std::uint64_t> v;
  for (const RingTable2Row& r : rows) {
    EXPECT_EQ(r.triangles, 39552u) << ringDuplicateSearchName(r.search);
    v[r.search] = r.vertices;
  }
  using S = RingDuplicateSearch;
  // Exactly the thesis's: none = 3 per triangle; 1 finds the 162 seam corners per ring; 2 misses the 65 seam
  // vertices per ring; 1+2 is the whole quarter's 5 089 distinct vertices (times four mirrored quarters).
  EXPECT_EQ(v[S::kNone], 118656u);
  EXPECT_EQ(v[S::kNeighbourBlock], 115416u);
  EXPECT_EQ(v[S::kThisBlock], 21656u);
  EXPECT_EQ(v[S::kNeighbourAndThisBlock], 20356u);
  // The windowed searches depend on the thesis's unknown window: within 0.5 % of 21 996 and 20 676.
  EXPECT_NEAR(double(v[S::kRecent]), 21996.0, 110.0);
  EXPECT_NEAR(double(v[S::kNeighbourAndRecent]), 20676.0, 103.0);
  EXPECT_GT(v[S::kNone], v[S::kNeighbourBlock]);
  for (S s : {S::kThisBlock, S::kRecent, S::kNeighbourAndThisBlock, S::kNeighbourAndRecent})
    EXPECT_LT(v[s], v[S::kNeighbourBlock] / 4);
  EXPECT_LT(v[S::kThisBlock], v[S::kRecent]);
  EXPECT_LT(v[S::kNeighbourAndRecent], v[S::kRecent]);
  EXPECT_LT(v[S::kNeighbourAndThisBlock], v[S::kNeighbourAndRecent]);
  // The thesis's memory column is 32 B per vertex + 12 B per triangle: none = 4 171 kB.
  EXPECT_EQ(int(rows[0].thesisMemory_kB), 4171);
  const std::string table = ringTable2Markdown(rows);
  EXPECT_NE(table.find("| none | 118656 (118656) | 4172 (4171) |"), std::string::npos) << table;
  EXPECT_NE(table.find("| 1+2 | 20356 (20356) |"), std::string::npos) << table;
}

TEST(RingsTest, EveryVariantDrawsTheSameWatertightSurface) {
  const Heightfield& f = gentle();
  Camera cam = defaultCamera(f);
  const View view = View::fromCamera(cam, kWidth, kHeight, /*cull=*/false);
  std::vector<glm::vec3> first;
  for (RingDuplicateSearch s : kRingDuplicateSearches) {
    LodConfig c;
    c.ringTriangles = 0;  // the thesis's layout
    c.ringDuplicateVariant = int(s);
    auto m = built(f, c);
    TriangleMesh mesh = drawn(*m, view);
    const WatertightReport r = checkWatertight(mesh, f);
    EXPECT_TRUE(r.watertight()) << ringDuplicateSearchName(s) << ": open " << r.openEdges << " non-manifold "
                                << r.nonManifoldEdges << " T " << r.tJunctions;
    // The same triangles, whatever the vertices are shared: compare the sorted corner positions.
    std::vector<glm::vec3> corners;
    for (std::uint32_t i : mesh.indices) corners.push_back(mesh.positions[i]);
    std::vector<std::array<float, 9>> tris;
    for (std::size_t t = 0; t < corners.size(); t += 3)
      tris.push_back({corners[t].x, corners[t].y, corners[t].z, corners[t + 1].x, corners[t + 1].y,
                      corners[t + 1].z, corners[t + 2].x, corners[t + 2].y, corners[t + 2].z});
    std::sort(tris.begin(), tris.end());
    std::vector<glm::vec3> flat;
    for (const auto& t : tris)
      flat.insert(flat.end(), {{t[0], t[1], t[2]}, {t[3], t[4], t[5]}, {t[6], t[7], t[8]}});
    if (first.empty())
      first = flat;
    else
      EXPECT_TRUE(flat == first) << ringDuplicateSearchName(s);
  }
}

TEST(RingsTest, QuadrantsAreMirrorImagesOfTheQuarter) {
  const RingMesh mesh = buildRingMesh(thesisRingLayout(4, 8), RingDuplicateSearch::kRecent, true);
  const auto& p = mesh.local_samples;
  const std::size_t per_quadrant = mesh.sections.size() / 4;
  for (std::size_t s = 0; s < per_quadrant; ++s) {
    const RingSection& q0 = mesh.sections[s];
    EXPECT_EQ(q0.quadrant, 0);
    for (int q = 1; q < 4; ++q) {
      const RingSection& qs = mesh.sections[s + std::size_t(q) * per_quadrant];
      ASSERT_EQ(qs.quadrant, q);
      ASSERT_EQ(qs.indexCount, q0.indexCount);
      EXPECT_EQ(qs.level, q0.level);
      const glm::ivec2 flip(q & 1 ? -1 : 1, q & 2 ? -1 : 1);
      const bool reversed = q == 1 || q == 2;
      for (std::uint32_t t = 0; t < q0.indexCount; t += 3)
        for (std::uint32_t c = 0; c < 3; ++c) {
          const std::uint32_t mc = reversed ? (3 - c) % 3 : c;  // (a, b, c) mirrors to (a, c, b)
          EXPECT_EQ(p[mesh.indices[qs.firstIndex + t + mc]], flip * p[mesh.indices[q0.firstIndex + t + c]]);
          EXPECT_EQ(mesh.level[mesh.indices[qs.firstIndex + t + mc]],
                    mesh.level[mesh.indices[q0.firstIndex + t + c]]);
        }
    }
  }
}

TEST(RingsTest, TrianglesFaceUpAndStitchedRowsSplitTheirEdge) {
  const RingLayout layout = thesisRingLayout(3, 8);
  const RingMesh mesh = buildRingMesh(layout, RingDuplicateSearch::kNeighbourAndThisBlock, false);
  for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
    const glm::ivec2 a = mesh.local_samples[mesh.indices[k]], b = mesh.local_samples[mesh.indices[k + 1]],
                     c = mesh.local_samples[mesh.indices[k + 2]];
    // Counter-clockwise from above (x east, z south): a negative x/z cross product.
    EXPECT_LT((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x), 0) << "triangle " << k / 3;
  }
  // Ring 1 (step 2) meets level 0 (step 1) at max(|x|, |z|) = 8: the fine vertices on that edge are ring 1's
  // triangles' corners too (every odd one is a stitch midpoint), so nothing hangs in the middle of an edge.
  std::map<std::pair<int, int>, int> ring1_uses;
  for (const RingSection& s : mesh.sections)
    if (s.level == 1 && s.quadrant == 0)
      for (std::uint32_t k = s.firstIndex; k < s.firstIndex + s.indexCount; ++k)
        ++ring1_uses[{mesh.local_samples[mesh.indices[k]].x, mesh.local_samples[mesh.indices[k]].y}];
  for (int t = 0; t <= 8; ++t) {
    EXPECT_GT(ring1_uses[std::make_pair(t, 8)], 0) << t;
    EXPECT_GT(ring1_uses[std::make_pair(8, t)], 0) << t;
  }
  EXPECT_EQ(layout.triangles(), mesh.triangles());
}

// ---- Watertight, error, popping ----

TEST(RingsTest, WatertightOverRandomCameras) {
  const Heightfield& f = gentle();
  const Heightfield odd = testing::oddSizedTerrain();
  auto tau = built(f, forError(2.0f));
  LodConfig budget;
  budget.ringTriangles = 12000;
  auto small = built(odd, budget);
  std::mt19937 rng(20240611);
  for (int i = 0; i < 60; ++i) {
    const bool on_odd = i % 3 == 2;
    const Heightfield& field = on_odd ? odd : f;
    testing::expectWatertight(on_odd ? *small : *tau, field, randomCamera(rng, field), kWidth, kHeight,
                              "camera " + std::to_string(i) + (on_odd ? " odd terrain" : ""));
  }
}

TEST(RingsTest, ScreenSpaceErrorStaysWithinTau) {
  const Heightfield& f = gentle();
  std::mt19937 rng(7);
  std::vector<Camera> cams = {defaultCamera(f), flightCamera(f, 10, 100), flightCamera(f, 55, 100)};
  for (int i = 0; i < 3; ++i) cams.push_back(randomCamera(rng, f));
  for (float tau : {1.0f, 2.0f, 4.0f}) {
    auto m = built(f, forError(tau));
    ASSERT_TRUE(m->layout().popFree);
    for (std::size_t c = 0; c < cams.size(); ++c) {
      const View view = View::fromCamera(cams[c], kWidth, kHeight, true);
      const ScreenErrorReport r = measureScreenSpaceError(f, drawn(*m, view), view, 2);
      EXPECT_GT(r.samples, 20u);
      EXPECT_EQ(r.uncovered, 0u);
      // The bound holds the morph too (δ_k + ε_{k+1} in a band), so no extra tolerance but float rounding.
      EXPECT_LE(r.maxErrorPx, tau + 1e-3) << "τ " << tau << " camera " << c;
      EXPECT_LE(m->errorBoundPx(view), tau * 1.0001f);
    }
  }
}

TEST(RingsTest, TheThesisLayoutKeepsItsOwnStatedBound) {
  const Heightfield& f = gentle();
  LodConfig c;
  c.ringTriangles = 0;
  auto m = built(f, c);
  std::mt19937 rng(11);
  for (int i = 0; i < 4; ++i) {
    const View view = View::fromCamera(randomCamera(rng, f), kWidth, kHeight, true);
    const ScreenErrorReport r = measureScreenSpaceError(f, drawn(*m, view), view, 2);
    EXPECT_LE(r.maxErrorPx, m->errorBoundPx(view) + 1e-3) << i;
  }
}

TEST(RingsTest, NoPoppingWhenTheCameraStepsAcrossASnapJump) {
  const Heightfield& f = gentle();
  LodConfig whole_map = forError(2.0f);
  whole_map.ringRegionBounds = false;
  auto m = built(f, whole_map);
  const RingLayout& layout = m->layout();
  const double snap_m = double(layout.snapStep_samples()) * double(f.spacing());
  const float bound = m->popBound_m(0.5f) + 1e-3f;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int jumps = 0;
  for (int run = 0; run < 3; ++run) {
    // Start 1.25 m before a snap threshold and walk across it in 0.5 m steps (diagonally on the last run).
    Camera cam = defaultCamera(f);
    const double x0 = (std::floor(cam.position_m.x / snap_m) + 0.5) * snap_m - 1.25;
    cam.position_m.x = x0 + run * snap_m;
    cam.position_m.z -= run * 37.0;
    const glm::dvec3 dir =
        run == 2 ? glm::dvec3(0.5 * std::sqrt(0.5), 0, 0.5 * std::sqrt(0.5)) : glm::dvec3(0.5, 0, 0);
    // Probes between the vertices, all over the mesh.
    std::vector<glm::vec2> probes;
    const float reach = float(layout.extent_samples()) * f.spacing();
    for (int k = 0; k < 300; ++k) {
      const float px = std::clamp(float(cam.position_m.x) + reach * u(rng), 1.0f, f.extentX() - 1.0f);
      const float pz = std::clamp(float(cam.position_m.z) + reach * u(rng), 1.0f, f.extentZ() - 1.0f);
      probes.push_back({px, pz});
    }
    std::vector<float> before;
    glm::ivec2 origin_before{};
    for (int step = 0; step <= 6; ++step) {
      const View view = View::fromCamera(cam, kWidth, kHeight, false);
      const TriangleMesh mesh = drawn(*m, view);
      const HeightProbe probe(mesh);
      std::vector<float> now;
      for (const glm::vec2& p : probes) now.push_back(probe.at(p.x, p.y));
      const glm::ivec2 origin = ringOrigin(layout, f.spacing(), cam.position_m.x, cam.position_m.z);
      if (step > 0) {
        jumps += origin != origin_before;
        for (std::size_t k = 0; k < probes.size(); ++k)
          EXPECT_LE(std::abs(now[k] - before[k]), bound)
              << "run " << run << " step " << step << " probe (" << probes[k].x << ", " << probes[k].y << ")";
      }
      before = now, origin_before = origin;
      cam.position_m += dir;
    }
  }
  EXPECT_GE(jumps, 3);  // every run crossed a snap threshold
}

// ---- Snapping, following, culling ----

TEST(RingsTest, WithinASnapCellOnlyHeightsMoveAndEveryVertexStaysOnItsLattice) {
  const Heightfield& f = gentle();
  LodConfig c;
  c.ringTriangles = 20000;
  auto m = built(f, c);
  const RingLayout& layout = m->layout();
  const int snap = layout.snapStep_samples();
  const double snap_m = double(snap) * double(f.spacing());
  Camera cam = defaultCamera(f);
  const glm::ivec2 o = ringOrigin(layout, f.spacing(), cam.position_m.x, cam.position_m.z);
  EXPECT_EQ(o.x % snap, 0);
  EXPECT_EQ(o.y % snap, 0);
  auto xz_set = [](const TriangleMesh& mesh) {
    std::vector<std::pair<float, float>> xz;
    for (const glm::vec3& p : mesh.positions) xz.push_back({p.x, p.z});
    std::sort(xz.begin(), xz.end());
    return xz;
  };
  cam.position_m.x = (o.x - 0.45 * snap) * f.spacing();
  cam.position_m.z = (o.y + 0.3 * snap) * f.spacing();
  const TriangleMesh a = drawn(*m, View::fromCamera(cam, kWidth, kHeight, false));
  cam.position_m.x += 0.9 * snap_m;  // still the same snap cell
  cam.position_m.z -= 0.6 * snap_m;
  EXPECT_EQ(ringOrigin(layout, f.spacing(), cam.position_m.x, cam.position_m.z), o);
  const TriangleMesh b = drawn(*m, View::fromCamera(cam, kWidth, kHeight, false));
  EXPECT_TRUE(xz_set(a) == xz_set(b));
  bool some_height_moved = false;
  for (std::size_t k = 0; k < a.positions.size() && k < b.positions.size(); ++k)
    some_height_moved |= a.positions[k].y != b.positions[k].y;
  EXPECT_TRUE(some_height_moved);  // the morph follows the camera

  // Anywhere: the centre is on the coarsest lattice, so each vertex is on its own level's lattice of samples.
  std::mt19937 rng(3);
  for (int i = 0; i < 20; ++i) {
    const Camera r = randomCamera(rng, f);
    const glm::ivec2 ro = ringOrigin(layout, f.spacing(), r.position_m.x, r.position_m.z);
    EXPECT_EQ(ro.x % snap, 0);
    EXPECT_EQ(ro.y % snap, 0);
    EXPECT_LE(std::abs(r.position_m.x / f.spacing() - ro.x), 0.5 * snap + 1e-6);
    EXPECT_LE(std::abs(r.position_m.z / f.spacing() - ro.y), 0.5 * snap + 1e-6);
  }
  const RingMesh& mesh = m->ringMesh();
  for (std::size_t v = 0; v < mesh.vertices(); ++v) {
    const int step = layout.levels[mesh.level[v]].step_samples;
    ASSERT_EQ(mesh.local_samples[v].x % step, 0);
    ASSERT_EQ(mesh.local_samples[v].y % step, 0);
  }
}

TEST(RingsTest, TheMeshFollowsTheCamera) {
  const Heightfield& f = gentle();
  LodConfig c;
  c.ringTriangles = 20000;
  auto m = built(f, c);
  const float snap_m = float(m->layout().snapStep_samples()) * f.spacing();
  std::mt19937 rng(9);
  for (int i = 0; i < 5; ++i) {
    const Camera cam = randomCamera(rng, f);
    const View view = View::fromCamera(cam, kWidth, kHeight, false);
    DrawList list;
    m->select(view, 1.0f, list);
    ASSERT_EQ(list.instances.size(), m->layout().levels.size());
    EXPECT_LE(std::abs(list.instances[0].origin_m.x - float(cam.position_m.x)), 0.5f * snap_m + 1e-3f);
    EXPECT_LE(std::abs(list.instances[0].origin_m.y - float(cam.position_m.z)), 0.5f * snap_m + 1e-3f);
    // Full detail under the camera: the four samples around it are vertices.
    TriangleMesh mesh;
    m->drawnTriangles(view, list, mesh);
    const float fx = std::floor(float(cam.position_m.x) / f.spacing()) * f.spacing();
    const float fz = std::floor(float(cam.position_m.z) / f.spacing()) * f.spacing();
    for (float dx : {0.0f, f.spacing()})
      for (float dz : {0.0f, f.spacing()}) {
        const float x = std::min(fx + dx, f.extentX()), z = std::min(fz + dz, f.extentZ());
        EXPECT_TRUE(std::any_of(mesh.positions.begin(), mesh.positions.end(),
                                [&](const glm::vec3& p) { return p.x == x && p.z == z; }))
            << "camera " << i << " sample (" << x << ", " << z << ")";
      }
  }
}

TEST(RingsTest, CullingDropsSectionsBehindTheCamera) {
  const Heightfield& f = gentle();
  auto m = built(f, forError(2.0f));
  Camera cam;
  cam.position_m = {0.5 * f.extentX(), 200.0, 0.5 * f.extentZ()};
  cam.pitch_deg = -20.0;
  DrawList culled, all;
  m->select(View::fromCamera(cam, kWidth, kHeight, true), 1.0f, culled);
  m->select(View::fromCamera(cam, kWidth, kHeight, false), 1.0f, all);
  EXPECT_GT(culled.triangles, 0u);
  EXPECT_LT(culled.triangles, all.triangles * 6 / 10);
  EXPECT_LT(culled.vertices, all.vertices);
  // The level table travels with the list either way.
  EXPECT_EQ(culled.instances.size(), all.instances.size());
}

// ---- The error analysis and the CPU twin ----

// Level k's surface at sample (x, z), straight from the triangles (union jack: even cells (0,0)–(1,1)).
float levelSurface(const Heightfield& f, int k, int x, int z) {
  const int s = 1 << k;
  const int ci = std::min(x / s, (f.width() - 2) / s), cj = std::min(z / s, (f.height() - 2) / s);
  const float u = float(x - ci * s) / float(s), v = float(z - cj * s) / float(s);
  const float h00 = f.atClamped(ci * s, cj * s), h10 = f.atClamped(ci * s + s, cj * s);
  const float h01 = f.atClamped(ci * s, cj * s + s), h11 = f.atClamped(ci * s + s, cj * s + s);
  if ((ci + cj) % 2 == 0)
    return u >= v ? h00 + u * (h10 - h00) + v * (h11 - h10) : h00 + v * (h01 - h00) + u * (h11 - h01);
  return u + v <= 1.0f ? h00 + u * (h10 - h00) + v * (h01 - h00)
                       : h11 + (1.0f - u) * (h01 - h11) + (1.0f - v) * (h10 - h11);
}

TEST(RingsTest, ErrorProfileBoundsTheLevelSurfaces) {
  Heightfield f(65, 65, 5.0f);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int j = 0; j < 65; ++j)
    for (int i = 0; i < 65; ++i)
      f.at(i, j) = 20.0f * std::sin(0.11f * float(i) + 0.07f * float(j)) + 3.0f * u(rng);
  f.updateRange();
  const RingErrorProfile p = analyseRingErrors(f, 6);
  ASSERT_EQ(p.levelError_m.size(), 7u);
  EXPECT_EQ(p.levelError_m[0], 0.0f);
  for (int k = 1; k <= 6; ++k) {
    float delta = 0.0f, eps = 0.0f;
    const int h = 1 << (k - 1);
    for (int z = 0; z < 65; ++z)
      for (int x = 0; x < 65; ++x) {
        const float e = std::abs(f.at(x, z) - levelSurface(f, k, x, z));
        delta = std::max(delta, e);
        if (x % h == 0 && z % h == 0) eps = std::max(eps, e);
      }
    EXPECT_NEAR(p.morphDelta_m[std::size_t(k)], eps, 1e-3f) << k;
    if (k == 1) {
      EXPECT_NEAR(p.levelError_m[1], delta, 1e-3f);  // exact: every sample is a level-0 vertex
    }
    EXPECT_GE(p.levelError_m[std::size_t(k)], delta - 1e-3f) << k;
    EXPECT_LE(p.levelError_m[std::size_t(k)], 2.5f * delta) << k;  // conservative, not absurd
  }
}

// ---- Region bounds and per-view layouts ----

// A 257² map, smooth in its west half and rough in its east half.
const Heightfield& halfRough() {
  static const Heightfield field = [] {
    Heightfield f(257, 257, 10.0f);
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int j = 0; j < 257; ++j)
      for (int i = 0; i < 257; ++i) {
        const float smooth = 30.0f * std::sin(0.02f * float(i)) * std::cos(0.015f * float(j));
        const float rough =
            i > 128 ? 25.0f * std::sin(0.9f * float(i) + 0.7f * float(j)) + 8.0f * u(rng) : 0.0f;
        f.at(i, j) = smooth + rough;
      }
    f.updateRange();
    return f;
  }();
  return field;
}

TEST(RingsTest, RegionBoundsAreConservativeAndNested) {
  Heightfield f(97, 81, 5.0f);  // not a multiple of the blocks: partial blocks on two sides
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i)
      f.at(i, j) = 20.0f * std::sin(0.03f * float(i) + 0.02f * float(j)) +
                   (i >= 48 ? 10.0f * std::sin(0.9f * float(i) + 0.7f * float(j)) + 2.0f * u(rng) : 0.0f);
  f.updateRange();
  const int max_level = 6;
  const RingErrorProfile p = analyseRingErrors(f, max_level, 16);
  const RingErrorProfile coarse = analyseRingErrors(f, max_level, 32);
  ASSERT_EQ(p.blockSamples, 16);
  ASSERT_EQ(p.blocksX, 7);
  ASSERT_EQ(p.blocksZ, 6);
  for (int k = 1; k <= max_level; ++k) {
    const auto& err = p.blockError_m[std::size_t(k)];
    const auto& morph = p.blockMorph_m[std::size_t(k)];
    // Conservative against brute force, sample by sample.
    const int h = 1 << (k - 1);
    for (int z = 0; z < f.height(); ++z)
      for (int x = 0; x < f.width(); ++x) {
        const std::size_t b = std::size_t(z / 16) * 7 + std::size_t(x / 16);
        const float e = std::abs(f.at(x, z) - levelSurface(f, k, x, z));
        EXPECT_GE(err[b], e - 1e-3f) << "level " << k << " sample " << x << ", " << z;
        if (x % h == 0 && z % h == 0) {
          EXPECT_GE(morph[b], e - 1e-3f) << "level " << k << " morph " << x << ", " << z;
        }
        EXPECT_GE(f.at(x, z), p.blockMinH_m[b]);
        EXPECT_LE(f.at(x, z), p.blockMaxH_m[b]);
      }
    // Nested: the whole map's bound is the largest block's, a block of 32 the largest of its four of 16.
    EXPECT_EQ(*std::max_element(err.begin(), err.end()), p.levelError_m[std::size_t(k)]) << k;
    EXPECT_EQ(*std::max_element(morph.begin(), morph.end()), p.morphDelta_m[std::size_t(k)]) << k;
    for (int bz = 0; bz < coarse.blocksZ; ++bz)
      for (int bx = 0; bx < coarse.blocksX; ++bx) {
        float children = 0.0f, children_morph = 0.0f;
        for (int cz = 2 * bz; cz < std::min(2 * bz + 2, p.blocksZ); ++cz)
          for (int cx = 2 * bx; cx < std::min(2 * bx + 2, p.blocksX); ++cx) {
            children = std::max(children, err[std::size_t(cz) * 7 + std::size_t(cx)]);
            children_morph = std::max(children_morph, morph[std::size_t(cz) * 7 + std::size_t(cx)]);
          }
        const std::size_t b = std::size_t(bz) * std::size_t(coarse.blocksX) + std::size_t(bx);
        EXPECT_EQ(coarse.blockError_m[std::size_t(k)][b], children) << k;
        EXPECT_EQ(coarse.blockMorph_m[std::size_t(k)][b], children_morph) << k;
      }
    // Regions: while a level's cells fit in a block, the smooth west's bound is far below the rough east's
    // (a coarser cell's bound goes to every block it covers).
    if ((1 << k) <= p.blockSamples) {
      EXPECT_LT(err[0], 0.25f * err[5]) << k;
    }
  }
}

TEST(RingsTest, RegionBoundsHoldTauOverRandomCamerasAndShrinkWhereSmooth) {
  const Heightfield& f = halfRough();
  LodConfig whole_map = forError(2.0f);
  whole_map.ringRegionBounds = false;
  auto fixed = built(f, whole_map);
  auto m = built(f, forError(2.0f));
  ASSERT_TRUE(m->regionBounds());
  std::mt19937 rng(99);
  std::uint64_t smooth_tris = 0, smooth_fixed = 0;
  int smooth_views = 0;
  for (int i = 0; i < 50; ++i) {
    const Camera cam = randomCamera(rng, f);
    const View view = View::fromCamera(cam, kWidth, kHeight, true);
    const TriangleMesh mesh = drawn(*m, view);
    const ScreenErrorReport r = measureScreenSpaceError(f, mesh, view, 1);
    EXPECT_EQ(r.uncovered, 0u) << i;
    EXPECT_LE(r.maxErrorPx, 2.0 + 1e-3) << "camera " << i;
    EXPECT_LE(m->errorBoundPx(view), 2.0f * 1.0001f) << i;
    EXPECT_TRUE(m->layout().popFree);
    testing::expectWatertight(*m, f, cam, kWidth, kHeight, "camera " + std::to_string(i));
    if (cam.position_m.x < 0.3 * f.extentX() && cam.yaw_deg > 200 && cam.yaw_deg < 340) {  // facing west
      DrawList a, b;
      m->select(view, 2.0f, a);
      fixed->select(view, 2.0f, b);
      smooth_tris += a.triangles, smooth_fixed += b.triangles, ++smooth_views;
    }
  }
  EXPECT_GT(m->meshRebuilds(), 0u);
  ASSERT_GT(smooth_views, 2);
  // Over the smooth half, looking away from the rough one, far fewer triangles than the whole map's layout.
  EXPECT_LT(smooth_tris * 3, smooth_fixed) << smooth_tris << " against " << smooth_fixed;
}

TEST(RingsTest, TheCpuTwinMatchesTheHeightUpdate) {
  const Heightfield& f = gentle();
  auto m = built(f, forError(2.0f));
  std::mt19937 rng(4);
  for (int i = 0; i < 3; ++i) {
    const View view = View::fromCamera(randomCamera(rng, f), kWidth, kHeight, false);
    std::map<std::pair<float, float>, float> drawn_y;
    for (const glm::vec3& p : drawn(*m, view).positions) drawn_y[{p.x, p.z}] = p.y;  // selects the layout
    std::vector<float> heights;
    m->updateHeights(view, heights);
    const glm::ivec2 o = ringOrigin(m->layout(), f.spacing(), view.position_m.x, view.position_m.z);
    int compared = 0;
    const RingMesh& mesh = m->ringMesh();
    for (std::size_t v = 0; v < mesh.vertices(); ++v) {
      const glm::ivec2 s = o + mesh.local_samples[v];
      if (s.x < 0 || s.y < 0 || s.x > f.width() - 1 || s.y > f.height() - 1) continue;  // clamped
      const auto it = drawn_y.find({float(s.x) * f.spacing(), float(s.y) * f.spacing()});
      ASSERT_NE(it, drawn_y.end());
      EXPECT_NEAR(it->second, heights[v], 1e-3f);
      ++compared;
    }
    EXPECT_GT(compared, 1000);
  }
}

TEST(RingsTest, RejectsBadSettingsAndIsRegistered) {
  const Heightfield& f = gentle();
  RingsLod m;
  LodConfig c;
  c.ringDuplicateVariant = 4;
  EXPECT_FALSE(m.build(f, c).ok());
  c = {};
  c.ringErrorPx = -1.0f;
  EXPECT_FALSE(m.build(f, c).ok());
  c = {};
  c.ringTriangles = -5;
  EXPECT_FALSE(m.build(f, c).ok());
  auto named = makeLodMethod("rings");
  ASSERT_TRUE(named.ok());
  EXPECT_EQ((*named)->name(), "rings");
  ASSERT_TRUE((*named)->build(f, {}).ok());
  EXPECT_LE((*named)->stats().triangles, std::uint64_t(LodConfig{}.ringTriangles));
  EXPECT_GT((*named)->stats().meshBytes, 0u);
}

}  // namespace
}  // namespace krajina
