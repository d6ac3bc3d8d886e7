// Shared by the LOD methods' tests: a landscape gentle enough for τ = 1..4 px to select several levels, and
// random cameras over it.
#pragma once

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "krajina/core/camera.h"
#include "krajina/core/generator.h"
#include "krajina/core/heightfield.h"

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

}  // namespace krajina::testing
