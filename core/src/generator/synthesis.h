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

}  // namespace krajina::generator
