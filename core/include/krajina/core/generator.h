// The built-in procedural landscape: krajina's default scene when no heightmap is given.
#pragma once

#include <cstdint>

#include "krajina/core/heightfield.h"
#include "krajina/core/result.h"

namespace krajina {

struct GeneratorOptions {
  int size = 1025;            // samples per side (>= 17)
  std::uint64_t seed = 1;
  float spacing_m = 10.0f;    // 1025 samples -> a 10.24 km square
  float heightRange_m = 1200.0f;  // lowest valley to highest peak, before erosion
  bool erosion = true;        // droplet hydraulic erosion pass
  int threads = 0;            // 0: std::thread::hardware_concurrency()
};

// Deterministic for (options): the same options give bit-identical heights on every run and thread count.
Result<Heightfield> generateTerrain(const GeneratorOptions& options);

}  // namespace krajina
