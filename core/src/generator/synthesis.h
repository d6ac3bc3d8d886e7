// The generator's height synthesis over any window of the infinite sample grid (generator.cpp), before the
// per-map normalisation and erosion: what generateTerrain runs over [0, size)² and the procedural tile
// source (core/procedural_tiles.h) over each tile.
#pragma once

#include <cstdint>
#include <span>

namespace krajina::generator {

// Unnormalised heights (about [−0.6, 2.3]) of global samples (i0 + col, j0 + row), col < w, row < h, at
// x = i·spacing_m, z = j·spacing_m, into out (w·h, row-major). A sample depends only on (seed, spacing_m, i,
// j): regions agree bit for bit where they overlap, for any thread count.
void synthesiseRegion(std::uint64_t seed, float spacing_m, std::int64_t i0, std::int64_t j0, int w, int h,
                      std::span<float> out, int threads);

// The same grid seen every `step` samples (a power of two ≥ 1: a coarser level of the tiled world): sample
// (i0 + col, j0 + row) of the result is global sample (step·(i0 + col), step·(j0 + row)) of the grid at
// spacing_m, bit for bit (the coarse layers' nodes stay where they are in that grid), so a coarser level
// agrees exactly with the finest at every sample they share. step 1 is synthesiseRegion.
void synthesiseRegionStepped(std::uint64_t seed, float spacing_m, int step, std::int64_t i0, std::int64_t j0,
                             int w, int h, std::span<float> out, int threads);

}  // namespace krajina::generator
