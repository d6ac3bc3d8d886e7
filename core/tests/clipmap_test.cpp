// Geometry clipmaps (clipmap.h): the layout and its bad inputs, the static mesh's parts, the level corners,
// the toroidal height update against a full rebuild, watertightness and the measured screen-space error over
// random cameras, culling.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "krajina/core/clipmap.h"
#include "krajina/core/lod_checks.h"
#include "krajina/core/views.h"
#include "lod_test_support.h"

namespace krajina {
namespace {

using testing::HeightProbe;
using testing::landscape;
using testing::randomCamera;

constexpr int kWidth = 320, kHeight = 180;

float projectionScale() {
  return float(kHeight) / (2.0f * std::tan(0.5f * float(60.0 * 3.14159265358979 / 180.0)));
}

LodConfig forError(float error_px, int ring_size = 0) {
  LodConfig c;
  c.clipmapErrorPx = error_px;
  c.clipmapRingSize = ring_size;
  c.ringProjectionScale_px = projectionScale();
  return c;
}

std::unique_ptr<ClipmapLod> built(const Heightfield& f, const LodConfig& config) {
  auto m = std::make_unique<ClipmapLod>();
  const Status st = m->build(f, config);
  EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error().message);
  return m;
}

TriangleMesh drawn(ClipmapLod& m, const View& view) {
  return testing::drawnMesh(m, view, 2.0f);
}

double areaOf(const ClipmapMesh& mesh, ClipmapPart part, int trim = 0) {
  double area = 0.0;
  for (const ClipmapSection& s : mesh.sections) {
    if (s.part != part || (part == ClipmapPart::Trim && s.trim != trim)) continue;
    for (std::uint32_t k = s.firstIndex; k < s.firstIndex + s.indexCount; k += 3) {
      const glm::ivec2 a = mesh.local[mesh.indices[k]], b = mesh.local[mesh.indices[k + 1]],
                       c = mesh.local[mesh.indices[k + 2]];
      const int cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      EXPECT_LT(cross, 0) << "every triangle counter-clockwise seen from above, none degenerate";
      area += 0.5 * std::abs(cross);
    }
  }
  return area;
}

TEST(ClipmapTest, RejectsBadRingSizesAndIsRegistered) {
  for (int n : {0, 7, 16, 100, 2047, -31}) {
    const auto l = makeClipmapLayout(n, 256);
    ASSERT_FALSE(l.ok()) << n;
    EXPECT_NE(l.error().message.find(std::to_string(n)), std::string::npos) << l.error().message;
    EXPECT_NE(l.error().message.find("2^k - 1"), std::string::npos) << l.error().message;
  }
  for (int n : {15, 31, 255, 1023}) EXPECT_TRUE(makeClipmapLayout(n, 256).ok()) << n;
  ClipmapLod m;
  const Status st = m.build(landscape(), forError(2.0f, 100));
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("ring size 100"), std::string::npos) << st.error().message;
  EXPECT_FALSE(m.build(landscape(), forError(0.0f)).ok());
  EXPECT_FALSE(m.build(landscape(), forError(-1.0f)).ok());
  auto made = makeLodMethod("clipmap");
  ASSERT_TRUE(made.ok());
  EXPECT_EQ((*made)->name(), "clipmap");
  const auto names = lodMethodNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "clipmap"), names.end());
}

TEST(ClipmapTest, LevelsReachBeyondTheTerrainAndTheBandFitsTheRing) {
  for (int n : {15, 31, 63, 255}) {
    const ClipmapLayout l = makeClipmapLayout(n, 4096).value();
    const int h = l.half();
    EXPECT_GE(double(h - 1) * std::ldexp(1.0, l.levels - 1), 1.125 * 4096) << n;
    EXPECT_LT(double(h - 1) * std::ldexp(1.0, l.levels - 2), 1.125 * 4096) << n;
    EXPECT_GE(l.transitionWidth, 1);
    // The band ends by the outer edge and starts a cell beyond the farthest inner edge ((h + 1)/2 cells).
    EXPECT_GE(h - 1 - l.transitionWidth, (h + 1) / 2 + 1) << n;
  }
}

TEST(ClipmapTest, MeshPartsTileEachLevel) {
  for (int n : {15, 31, 63}) {
    const ClipmapMesh mesh = buildClipmapMesh(n, 4);
    const int cells = n - 1, fine = cells / 2;
    const double outer = areaOf(mesh, ClipmapPart::OuterStitched);
    EXPECT_EQ(outer, areaOf(mesh, ClipmapPart::OuterPlain)) << n;
    EXPECT_EQ(outer, double(cells * cells - (cells - 2) * (cells - 2))) << n;
    const double ring = areaOf(mesh, ClipmapPart::Ring), hole = areaOf(mesh, ClipmapPart::Hole);
    EXPECT_EQ(outer + ring + hole, double(cells * cells)) << n;  // level 0: the whole square
    for (int t = 0; t < 4; ++t)  // a coarser level: the square less the finer level's footprint
      EXPECT_EQ(outer + ring + areaOf(mesh, ClipmapPart::Trim, t), double(cells * cells - fine * fine)) << n;
    // The stitched outline uses only even vertices (level-(l+1) lattice points).
    for (const ClipmapSection& s : mesh.sections) {
      if (s.part != ClipmapPart::OuterStitched) continue;
      for (std::uint32_t k = s.firstIndex; k < s.firstIndex + s.indexCount; ++k) {
        const glm::ivec2 v = mesh.local[mesh.indices[k]];
        if (v.x == 0 || v.y == 0 || v.x == cells || v.y == cells) {
          EXPECT_EQ(v.x % 2, 0) << n;
          EXPECT_EQ(v.y % 2, 0) << n;
        }
      }
    }
  }
}

TEST(ClipmapTest, CornersNestWithTheTrimGapAndFollowTheCamera) {
  const ClipmapLayout l = makeClipmapLayout(31, 1000).value();
  const int m = (l.ringSize + 1) / 4, h = l.half();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-300.0, 1300.0);
  for (int k = 0; k < 200; ++k) {
    const glm::dvec2 c(u(rng), u(rng));
    const ClipmapOrigins o = clipmapOrigins(l, c);
    for (int lv = 0; lv < l.levels; ++lv) {
      const glm::ivec2 corner = o.corner[std::size_t(lv)];
      EXPECT_EQ(corner.x % 2, 0);
      EXPECT_EQ(corner.y % 2, 0);
      const double s = std::ldexp(1.0, lv);
      for (int a = 0; a < 2; ++a) {
        EXPECT_LE(std::abs((corner[a] + h) * s - c[a]), s + 1e-9) << "level " << lv;
        if (lv == 0) continue;
        const int f = o.corner[std::size_t(lv) - 1][a] / 2 - corner[a];
        EXPECT_EQ(f, o.trim[std::size_t(lv)][a] ? m - 1 : m);
      }
    }
  }
}

TEST(ClipmapTest, ToroidalUpdatesGiveTheHeightsOfAFullRebuild) {
  const Heightfield odd = testing::oddSizedTerrain();
  for (const Heightfield* f : {&landscape(), &odd}) {
    const ClipmapLayout l = makeClipmapLayout(31, std::max(f->width(), f->height()) - 1).value();
    ClipmapHeights walked, fresh;
    walked.reset(l, *f);
    fresh.reset(l, *f);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> step(-6.0, 6.0), unit(0.0, 1.0);
    glm::dvec2 c(0.3 * f->width(), 0.6 * f->height());
    std::size_t lines = 0;
    for (int k = 0; k < 150; ++k) {
      // Mostly flying steps, now and then a jump (a teleport across the map).
      if (unit(rng) < 0.05)
        c = glm::dvec2(unit(rng) * f->width(), unit(rng) * f->height());
      else
        c += glm::dvec2(step(rng), step(rng));
      const ClipmapOrigins o = clipmapOrigins(l, c);
      walked.update(o.corner);
      if (k > 0) lines += walked.lastLines().size();
      fresh.rebuild(o.corner);
      for (int lv = 0; lv < l.levels; ++lv) {
        const auto a = walked.level(lv), b = fresh.level(lv);
        ASSERT_TRUE(
            std::equal(a.begin(), a.end(), b.begin(), [](glm::vec2 x, glm::vec2 y) { return x == y; }))
            << "step " << k << " level " << lv;
        const glm::ivec2 corner = o.corner[std::size_t(lv)];
        for (int j = 0; j < l.ringSize; j += 5)
          for (int i = 0; i < l.ringSize; i += 5) {
            const glm::ivec2 g = corner + glm::ivec2(i, j);
            ASSERT_EQ(walked.at(lv, g), walked.compute(lv, g));
          }
      }
    }
    // The update rewrites lines, not levels: far fewer than rebuilding every level every step.
    EXPECT_LT(lines, std::size_t(149) * std::size_t(l.levels * l.textureSize()) / 4);
  }
}

TEST(ClipmapTest, WatertightOverRandomCameras) {
  const Heightfield& f = landscape();
  const Heightfield odd = testing::oddSizedTerrain();
  auto tau = built(f, forError(2.0f));
  auto small = built(odd, forError(2.0f, 15));
  std::mt19937 rng(20261220);
  for (int i = 0; i < 60; ++i) {
    const bool on_odd = i % 3 == 2;
    const Heightfield& field = on_odd ? odd : f;
    testing::expectWatertight(on_odd ? *small : *tau, field, randomCamera(field, rng), kWidth, kHeight,
                              "camera " + std::to_string(i) + (on_odd ? " odd terrain" : ""));
  }
}

TEST(ClipmapTest, ScreenSpaceErrorStaysWithinTheBoundOverRandomCameras) {
  const Heightfield& f = landscape();
  std::mt19937 rng(7);
  std::vector<Camera> cams = {defaultCamera(f), flightCamera(f, 10, 100), flightCamera(f, 55, 100)};
  while (cams.size() < 52) cams.push_back(randomCamera(f, rng));
  for (float tau : {1.0f, 2.0f, 4.0f}) {
    auto m = built(f, forError(tau));
    const View v0 = View::fromCamera(cams[0], kWidth, kHeight, true);
    const float bound = m->errorBoundPx(v0);
    EXPECT_LE(bound, tau) << "n " << m->layout().ringSize;
    EXPECT_FALSE(m->ringSizeGiven());
    // The smallest ring size that meets τ: the next smaller one does not (unless it is the smallest).
    if (m->layout().ringSize > kClipmapMinRingSize) {
      auto smaller = built(f, forError(tau, (m->layout().ringSize - 1) / 2));
      EXPECT_GT(smaller->errorBoundPx(v0), tau);
    }
    double worst = 0.0;
    for (std::size_t c = 0; c < cams.size(); ++c) {
      const View view = View::fromCamera(cams[c], kWidth, kHeight, true);
      const ScreenErrorReport r = measureScreenSpaceError(f, drawn(*m, view), view, 2);
      if (c < 3) {
        EXPECT_GT(r.samples, 20u);
      }
      EXPECT_EQ(r.uncovered, 0u) << "camera " << c;
      EXPECT_LE(r.maxErrorPx, tau + 1e-3) << "τ " << tau << " camera " << c;
      worst = std::max(worst, r.maxErrorPx);
    }
    EXPECT_GT(worst, 0.0) << "the clipmap is coarser than the heightmap somewhere";
  }
}

// The transition band: a small camera step (1 m, across level-0 and coarser snaps) moves the drawn surface
// by little more than the band's slope — each vertex by at most ε_{l+1}·step/(w·s_l), a point handed between
// levels at a snap by at most ε_{l+1}/w (it is nearly fully morphed there). Without the band the same steps
// pop by up to ε.
TEST(ClipmapTest, SmallStepsMoveTheSurfaceLittleAcrossSnaps) {
  const Heightfield& f = landscape();
  float worst_of[2] = {0.0f, 0.0f};  // without, with the band
  float bound = 0.0f;
  for (bool band : {true, false}) {
    auto m = built(f, forError(2.0f, 31));
    const RingErrorProfile p = analyseRingErrors(f, m->layout().levels);
    const float w = float(m->layout().transitionWidth);
    float eps = 0.0f;
    for (float e : p.morphDelta_m) eps = std::max(eps, e);
    const float axis_step = float(std::sqrt(0.5));  // 1 m diagonally
    bound = eps * (1.0f / w + axis_step / (w * f.spacing())) + 1e-3f;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Camera cam = defaultCamera(f);
    cam.position_m = {0.37 * f.extentX(), cam.position_m.y, 0.41 * f.extentZ()};
    std::vector<glm::vec2> probes;
    for (int k = 0; k < 200; ++k) probes.push_back({u(rng) * f.extentX(), u(rng) * f.extentZ()});
    std::vector<float> before;
    float worst = 0.0f;
    int snaps = 0;
    glm::ivec2 corner_before{0};
    for (int step = 0; step <= 80; ++step) {
      const View view = View::fromCamera(cam, kWidth, kHeight, false);
      DrawList list;
      m->select(view, 2.0f, list);
      if (!band)
        for (GridInstance& g : list.instances) g.morphEnd_m = g.morphStart_m;  // no transition band
      TriangleMesh mesh;
      m->drawnTriangles(view, list, mesh);
      const HeightProbe probe(mesh);
      std::vector<float> now;
      for (const glm::vec2& q : probes) now.push_back(probe.at(q.x, q.y));
      const glm::ivec2 corner = m->heights().corners()[0];
      if (step > 0) {
        snaps += corner != corner_before;
        for (std::size_t k = 0; k < probes.size(); ++k)
          if (!std::isnan(now[k]) && !std::isnan(before[k]))
            worst = std::max(worst, std::abs(now[k] - before[k]));
      }
      before = now, corner_before = corner;
      cam.position_m += glm::dvec3(axis_step, 0.0, axis_step);
    }
    EXPECT_GE(snaps, 5);
    worst_of[band] = worst;
  }
  // Measured: 0.013 m with the band, 1.71 m without (the whole-map bound: 12 m).
  EXPECT_LE(worst_of[1], bound);
  EXPECT_GT(worst_of[0], 0.5f) << "the path crosses snaps that pop without the band";
  EXPECT_LT(worst_of[1], 0.05f * worst_of[0]) << "the band turns the pops into small steps";
}

TEST(ClipmapTest, AGivenRingSizeStatesItsBound) {
  const Heightfield& f = landscape();
  auto m = built(f, forError(1.0f, 15));
  EXPECT_TRUE(m->ringSizeGiven());
  EXPECT_EQ(m->layout().ringSize, 15);
  std::mt19937 rng(11);
  for (int i = 0; i < 6; ++i) {
    const View view = View::fromCamera(randomCamera(f, rng), kWidth, kHeight, true);
    const ScreenErrorReport r = measureScreenSpaceError(f, drawn(*m, view), view, 2);
    EXPECT_LE(r.maxErrorPx, m->errorBoundPx(view) + 1e-3) << i;
  }
}

TEST(ClipmapTest, CullingDropsBlocksBehindTheCamera) {
  const Heightfield& f = landscape();
  auto m = built(f, forError(2.0f));
  Camera cam = defaultCamera(f);
  cam.position_m.x = 0.5 * f.extentX();
  cam.position_m.z = 0.5 * f.extentZ();
  DrawList all, culled;
  m->select(View::fromCamera(cam, kWidth, kHeight, false), 2.0f, all);
  m->select(View::fromCamera(cam, kWidth, kHeight, true), 2.0f, culled);
  EXPECT_GT(culled.triangles, 0u);
  EXPECT_LT(culled.triangles, all.triangles * 3 / 4);
  EXPECT_LT(culled.ranges.size(), all.ranges.size());
}

}  // namespace
}  // namespace krajina
