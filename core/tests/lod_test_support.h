// Shared by the LOD methods' tests: a landscape gentle enough for τ = 1..4 px to select several levels, and
// random cameras over it.
#pragma once

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "krajina/core/camera.h"
#include "krajina/core/generator.h"
#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"
#include "krajina/core/lod_checks.h"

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

}  // namespace krajina::testing
