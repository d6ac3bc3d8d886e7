// Shared by the LOD methods' tests: a landscape gentle enough for τ = 1..4 px to select several levels, and
// random cameras over it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "krajina/core/camera.h"
#include "krajina/core/generator.h"
#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"
#include "krajina/core/lod_checks.h"
#include "krajina/core/views.h"

namespace krajina::testing {

// A 2.56 km eroded landscape with 200 m of relief (10 m spacing: grid positions are exact in float, so shared
// vertices are bit-identical). The generator's default 1200 m on 2.56 km would keep every method at its
// finest.
inline const Heightfield& landscape() {
  static const Heightfield field = [] {
    GeneratorOptions o;
    o.size = 257;
    o.seed = 11;
    o.threads = 2;
    o.heightRange_m = 200.0f;
    Result<Heightfield> r = generateTerrain(o);
    EXPECT_TRUE(r.ok());
    return r.ok() ? std::move(r).value() : Heightfield(2, 2, 1.0f);
  }();
  return field;
}

// Cameras over (and a little beyond) the terrain, 2 to 400 m above the ground, looking anywhere from steeply
// down to slightly up. Deterministic for a seed.
inline Camera randomCamera(const Heightfield& f, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Camera c;
  const double x = (-0.1 + 1.2 * unit(rng)) * f.extentX(), z = (-0.1 + 1.2 * unit(rng)) * f.extentZ();
  const double above = 2.0 * std::pow(200.0, unit(rng));
  c.position_m = {x, double(f.sampleBilinear(float(x), float(z))) + above, z};
  c.yaw_deg = 360.0 * unit(rng);
  c.pitch_deg = -70.0 + 85.0 * unit(rng);
  return c;
}

// 203 × 150 samples, not a multiple of any level's step: the border clamps cells (rings, clipmaps).
inline Heightfield oddSizedTerrain() {
  Heightfield f(203, 150, 4.0f);
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i)
      f.at(i, j) =
          12.0f * std::sin(0.07f * float(i)) * std::cos(0.05f * float(j)) + 0.3f * float((i * 7 + j * 3) % 5);
  f.updateRange();
  return f;
}

// What `method` draws for `view` (its CPU twin), after select() with τ = error_px.
inline TriangleMesh drawnMesh(LodMethod& method, const View& view, float error_px) {
  DrawList list;
  method.select(view, error_px, list);
  TriangleMesh mesh;
  method.drawnTriangles(view, list, mesh);
  return mesh;
}

// The shared watertight check of one camera, unculled (something is drawn) and culled: no open edge but on
// the outline, no non-manifold edge, no T-junction, no degenerate triangle.
inline void expectWatertight(LodMethod& method, const Heightfield& field, const Camera& cam, int width_px,
                             int height_px, const std::string& what) {
  for (bool cull : {false, true}) {
    const View view = View::fromCamera(cam, width_px, height_px, cull);
    const TriangleMesh mesh = drawnMesh(method, view, 1.0f);
    if (!cull) {
      EXPECT_GT(mesh.indices.size(), 0u) << what;
    }
    const WatertightReport r = checkWatertight(mesh, field, cull);
    EXPECT_TRUE(r.watertight()) << what << (cull ? " culled" : "") << ": open " << r.openEdges
                                << " non-manifold " << r.nonManifoldEdges << " T " << r.tJunctions;
    EXPECT_EQ(r.degenerate, 0u) << what;
  }
}

// The drawn height under (x, z), or NaN where no triangle covers it.
class HeightProbe {
 public:
  explicit HeightProbe(const TriangleMesh& mesh) : mesh_(mesh) {}
  float at(float x, float z) const {
    const auto& p = mesh_.positions;
    for (std::size_t t = 0; t < mesh_.indices.size(); t += 3) {
      const glm::vec3 &a = p[mesh_.indices[t]], &b = p[mesh_.indices[t + 1]], &c = p[mesh_.indices[t + 2]];
      const float d = (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x);
      const float u = ((x - a.x) * (c.z - a.z) - (z - a.z) * (c.x - a.x)) / d;
      const float v = ((b.x - a.x) * (z - a.z) - (b.z - a.z) * (x - a.x)) / d;
      if (u >= -1e-6f && v >= -1e-6f && u + v <= 1.0f + 1e-6f) return a.y + u * (b.y - a.y) + v * (c.y - a.y);
    }
    return std::nanf("");
  }

 private:
  const TriangleMesh& mesh_;
};

// The shared contract: over `trials` random cameras (τ 1 or 3 px), culling on and off, every mesh `m` draws
// is watertight after welding, with no degenerate triangle; returns the triangles drawn in all.
inline std::uint64_t expectWatertightOverRandomCameras(LodMethod& m, const Heightfield& f, int trials = 50) {
  std::mt19937 rng(1);
  std::uint64_t degenerate = 0, triangles = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Camera cam = randomCamera(f, rng);
    const float error_px = trial % 3 == 0 ? 1.0f : 3.0f;
    for (bool cull : {true, false}) {
      const View view = View::fromCamera(cam, 480, 270, cull);
      const WatertightReport r = checkWatertight(drawnMesh(m, view, error_px), f, /*cull_outline_ok=*/cull);
      EXPECT_TRUE(r.watertight()) << m.name() << " trial " << trial << " cull " << cull << ": open "
                                  << r.openEdges << ", non-manifold " << r.nonManifoldEdges << ", T "
                                  << r.tJunctions;
      degenerate += r.degenerate;
      triangles += r.triangles;
    }
  }
  EXPECT_EQ(degenerate, 0u) << m.name();
  return triangles;
}

// Four random cameras and four along the flight: the views the screen-space error tests measure.
inline std::vector<Camera> errorTestCameras(const Heightfield& f) {
  std::mt19937 rng(3);
  std::vector<Camera> cameras;
  for (int k = 0; k < 4; ++k) cameras.push_back(randomCamera(f, rng));
  for (int k = 0; k < 4; ++k) cameras.push_back(flightCamera(f, k, 4));
  return cameras;
}

// The largest measured screen-space error of what `m` draws at τ over the cameras (640×360, every other
// sample); each view must be covered and sample enough of the terrain.
inline double worstScreenErrorPx(LodMethod& m, const Heightfield& f, const std::vector<Camera>& cameras,
                                 float tau) {
  double worst = 0.0;
  std::uint64_t samples = 0;
  for (const Camera& cam : cameras) {
    const View view = View::fromCamera(cam, 640, 360);
    const ScreenErrorReport r = measureScreenSpaceError(f, drawnMesh(m, view, tau), view, 2);
    worst = std::max(worst, r.maxErrorPx);
    samples += r.samples;
    EXPECT_EQ(r.uncovered, 0u) << m.name();
  }
  EXPECT_GT(samples, 1000u) << m.name();
  return worst;
}

// The drawn triangles as sorted tuples of positions: equal sets are equal meshes whatever the vertex order.
inline std::vector<std::tuple<float, float, float, float, float, float, float, float, float>> triangleSet(
    const TriangleMesh& mesh) {
  std::vector<std::tuple<float, float, float, float, float, float, float, float, float>> out;
  for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
    glm::vec3 p[3] = {mesh.positions[mesh.indices[k]], mesh.positions[mesh.indices[k + 1]],
                      mesh.positions[mesh.indices[k + 2]]};
    std::rotate(
        p,
        std::min_element(p, p + 3, [](auto& a, auto& b) { return std::tie(a.x, a.z) < std::tie(b.x, b.z); }),
        p + 3);
    out.emplace_back(p[0].x, p[0].y, p[0].z, p[1].x, p[1].y, p[1].z, p[2].x, p[2].y, p[2].z);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace krajina::testing
