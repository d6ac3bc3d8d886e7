// The built-in procedural landscape: krajina's default scene when no heightmap is given.
//
// A domain-warped blend of fBm hills and a Musgrave ridged multifractal (stb_perlin noise), with mountains
// raised where an fBm mask says, then droplet hydraulic erosion, coarse to fine. Sample (i, j) is at
// x = i·spacing_m, z = j·spacing_m (Heightfield's convention); feature sizes are in metres (ridges ~4 km
// apart), so a larger spacing shows more mountains, and the heights are stretched to [0, heightRange_m]
// before erosion (erosion lowers the mean by a few percent and the peaks slightly).
// Cost (2-core machine): ~0.3 s without and ~1 s with erosion for 1025²; see core/bench/generator_bench.cpp.
#pragma once

#include <cstdint>

#include "krajina/core/heightfield.h"
#include "krajina/core/result.h"

namespace krajina {

struct GeneratorOptions {
  int size = 1025;  // samples per side (>= 17)
  std::uint64_t seed = 1;
  float spacing_m = 10.0f;        // 1025 samples -> a 10.24 km square
  float heightRange_m = 1200.0f;  // lowest valley to highest peak, before erosion
  bool erosion = true;            // droplet hydraulic erosion pass
  int threads = 0;                // 0: std::thread::hardware_concurrency()
};

// Deterministic for (options): the same options give bit-identical heights on every run and thread count.
// Errors: size outside [17, 16385], spacing_m or heightRange_m not finite and > 0, threads < 0.
Result<Heightfield> generateTerrain(const GeneratorOptions& options);

}  // namespace krajina
