// Sky visibility (ambient occlusion) from horizon sweeps: for each of 8 or 16 azimuths the horizon angle of
// every texel, from a per-line upper convex hull of the heights behind it — amortised O(1) per texel and
// azimuth, exact along each line, no range limit (Timonen & Westerholm, "Scalable Height Field
// Self-Shadowing", EG 2010; Barrett 2011; REFERENCES.md "Lighting and shadows").
//
// The azimuths are lattice directions, so every texel lies on a line and nothing is interpolated: 8 azimuths
// are the axes and diagonals, 16 add the knight moves (±2, ±1) and (±1, ±2) (at 26.57° and 63.43°, not 22.5°;
// each azimuth is weighted by the arc of directions it stands for). Per azimuth the visible part of the sky
// is cos²θ for a horizon at elevation θ (the cosine-weighted hemisphere seen by a horizontal surface), 1 when
// the horizon is below the horizontal; the result is the weighted mean, in [0, 1]: 1 on a plane or a peak,
// lower in pits and valleys.
//
// Memory: the output is 4 bytes per texel (float): 4.2 MB at 1025², 67 MB at 4097². Scratch: 24 bytes per
// sample of the longest line for each thread's batch of lines (100 KB at 4097²).
//
// Cost: 16 directions are 16 sweeps with a data-dependent hull walk each, some hundred times a shadow sweep
// (bake_bench.cpp); the map does not depend on the sun, so it is baked once per terrain.
#pragma once

#include <span>

#include "krajina/core/heightfield.h"

namespace krajina {

struct SkyVisibilityParams {
  int directions = 16;  // 8 or 16
  int threads = 0;      // 0: std::thread::hardware_concurrency()
};

// Preconditions: !field.empty(); out.size() == field.sampleCount(); params.directions is 8 or 16.
void computeSkyVisibility(const Heightfield& field, const SkyVisibilityParams& params, std::span<float> out);

}  // namespace krajina
