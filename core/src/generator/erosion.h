// Droplet hydraulic erosion (Hans Theobald Beyer, "Implementation of a method for hydraulic erosion",
// bachelor's thesis, TU München 2015; the parameter set follows his and Sebastian Lague's widely used
// version). Deterministic for (heights, params, seed) whatever the thread count.
#pragma once

#include <cstdint>
#include <span>

namespace krajina::generator {

struct DropletErosionParams {
  float dropletsPerCell = 0.3f;  // droplets released per grid cell, over all rounds
  int lifetime = 30;             // steps; each step moves the droplet one cell
  float inertia = 0.05f;         // 0: follows the gradient, 1: keeps its direction
  float capacity = 4.0f;         // sediment a droplet can carry per unit of (drop × speed × water)
  float minCapacity = 0.01f;     // floor of the capacity on flat ground (height units)
  float depositRate = 0.3f;      // fraction of the excess sediment dropped per step
  float erodeRate = 0.3f;        // fraction of the free capacity picked up per step
  float evaporation = 0.01f;     // fraction of the water lost per step
  float gravity = 4.0f;
  int radius = 3;  // erosion brush radius in cells
  int rounds = 4;  // droplets are released in this many interleaved rounds
};

// Erodes `heights` (width × height, row-major) in place. Heights are in units of the grid spacing, so a
// height difference between neighbours is a slope. Precondition: width, height >= 2, heights.size() ==
// width * height, radius >= 1, lifetime >= 1.
//
// Parallel and still deterministic: the map is cut into tiles of at least 2 × (lifetime + radius + 2) cells
// and coloured like a 2×2 checkerboard; tiles of one colour are far enough apart that no droplet started in
// one can touch cells another can touch, so they run concurrently, each tile's droplets in a fixed order from
// a PRNG stream seeded by (seed, round, tile). Colours run one after another.
void erodeDroplets(std::span<float> heights, int width, int height, const DropletErosionParams& params,
                   std::uint64_t seed, int threads);

// Erodes `heights_m` (metres, grid spacing `spacing_m`) on a grid `factor` times coarser and adds the
// change, interpolated (Catmull-Rom), back to the full-resolution map: the coarse pass carves the broad
// valleys that would take far more droplets at full resolution. factor 1 erodes in place.
void erodeAtScale(std::span<float> heights_m, int width, int height, float spacing_m, int factor,
                  const DropletErosionParams& params, std::uint64_t seed, int threads);

}  // namespace krajina::generator
