// The built-in procedural landscape (generator.h).
//
// Sources: F. K. Musgrave's ridged multifractal and fBm (Ebert et al., "Texturing & Modeling: A Procedural
// Approach", 3rd ed., ch. 16); domain warping (I. Quilez, "Domain warping", 2002); stb_perlin for the
// gradient noise; droplet hydraulic erosion after H. T. Beyer 2015 (erosion.cpp).
//
// The recipe, tuned by looking at hillshaded 1025² previews:
//   height = 0.6 · hills + mask · ridges, evaluated at a domain-warped position,
//   hills  = 6-octave fBm, 9 km wavelength (the rolling ground the mountains stand on, tilting the basins),
//   ridges = 7-octave ridged multifractal, 4 km wavelength (crests, spurs, basins between them),
//   mask   = smoothstep of a 4-octave fBm, 8 km wavelength (where the mountains rise: most of the map),
// normalised to [0, heightRange_m], then eroded coarse-to-fine: droplets on a 4× coarser grid carve the
// valleys and spurs of the flanks, a lighter full-resolution pass adds gullies.
//
// Sections: [validation] [noise layers] [height synthesis] [erosion] [entry point]
#include "krajina/core/generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "generator/erosion.h"
#include "generator/noise.h"
#include "generator/parallel.h"
#include "generator/random.h"
#include "generator/resample.h"
#include "generator/synthesis.h"

namespace krajina {
namespace {

using generator::OctaveNoise;
using generator::parallelFor;

// ---- [validation] ----------------------------------------------------------------------------------------

constexpr int kMinSize = 17;
constexpr int kMaxSize = 16385;

Status validate(const GeneratorOptions& o) {
  if (o.size < kMinSize || o.size > kMaxSize) {
    return Error{"generator: size = " + std::to_string(o.size) + ": must be between " +
                 std::to_string(kMinSize) + " and " + std::to_string(kMaxSize) + " samples per side"};
  }
  if (!std::isfinite(o.spacing_m) || o.spacing_m <= 0.0f) {
    return Error{"generator: spacing_m = " + std::to_string(o.spacing_m) + ": must be a finite number > 0"};
  }
  if (!std::isfinite(o.heightRange_m) || o.heightRange_m <= 0.0f) {
    return Error{"generator: heightRange_m = " + std::to_string(o.heightRange_m) +
                 ": must be a finite number > 0"};
  }
  if (o.threads < 0) {
    return Error{"generator: threads = " + std::to_string(o.threads) + ": must be >= 0 (0 = all cores)"};
  }
  return Ok{};
}

// ---- [noise layers] --------------------------------------------------------------------------------------

// Feature sizes are in metres, so a finer spacing gives the same mountains in more detail and a larger map
// more of them. (The result is then stretched to heightRange_m, so a small map's slopes get steeper.)
constexpr float kRidgeWavelength_m = 4000.0f;
constexpr float kHillWavelength_m = 9000.0f;
constexpr float kMaskWavelength_m = 8000.0f;
constexpr float kWarpWavelength_m = 6000.0f;
// The warp must stay well below a Jacobian of 1, or it folds the ridges into combed streaks: with 3 octaves
// at gain 0.4 and perlin's gradients, 1 km of displacement over 6 km keeps it near 0.4.
constexpr float kWarpAmplitude_m = 1000.0f;
constexpr float kWarpGain = 0.4f;
constexpr float kHillWeight = 0.6f;
constexpr float kMaskLow = -0.8f, kMaskHigh = 0.2f;  // fBm values where mountains start and are full

// The warp, the mask and the hills' lowest octaves have no detail below ~1 km: they are evaluated every
// kCoarseStep samples and interpolated (Catmull-Rom, so the slope stays continuous). That leaves 9 of the
// 23 noise evaluations per sample at full resolution.
constexpr int kCoarseStep = 4;
constexpr int kHillOctaves = 6;
constexpr int kCoarseHillOctaves = 4;  // the finest has a 1.1 km wavelength: 28 coarse nodes at 10 m

struct Layers {
  explicit Layers(std::uint64_t seed)
      : ridges(generator::mixSeed(seed, 1), 7),
        hills(generator::mixSeed(seed, 2), kHillOctaves),
        mask(generator::mixSeed(seed, 3), 4),
        warp_x(generator::mixSeed(seed, 4), 3),
        warp_z(generator::mixSeed(seed, 5), 3) {}
  OctaveNoise ridges, hills, mask, warp_x, warp_z;
};

float smoothstep(float edge0, float edge1, float x) {
  const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// ---- [height synthesis] ----------------------------------------------------------------------------------

struct Coarse {
  float warp_x_m, warp_z_m, mask, hills;  // hills: the low octaves, at the warped position
};

Coarse coarseAt(const Layers& layers, float x_m, float z_m) {
  const float wx = x_m / kWarpWavelength_m, wz = z_m / kWarpWavelength_m;
  const float mx = x_m / kMaskWavelength_m, mz = z_m / kMaskWavelength_m;
  const float warp_x_m = kWarpAmplitude_m * layers.warp_x.fbm(wx, wz, kWarpGain);
  const float warp_z_m = kWarpAmplitude_m * layers.warp_z.fbm(wx, wz, kWarpGain);
  const float hx = (x_m + warp_x_m) / kHillWavelength_m, hz = (z_m + warp_z_m) / kHillWavelength_m;
  return {warp_x_m, warp_z_m, smoothstep(kMaskLow, kMaskHigh, layers.mask.fbm(mx, mz)),
          layers.hills.fbm(hx, hz, 0.5f, 0, kCoarseHillOctaves)};
}

// Unscaled height at a warped position, given the interpolated coarse layers; the caller normalises the
// whole map to heightRange_m.
float heightAt(const Layers& layers, float x_m, float z_m, const Coarse& coarse) {
  const float ridges = layers.ridges.ridged(x_m / kRidgeWavelength_m, z_m / kRidgeWavelength_m);
  const float hills = coarse.hills + layers.hills.fbm(x_m / kHillWavelength_m, z_m / kHillWavelength_m, 0.5f,
                                                      kCoarseHillOctaves, kHillOctaves);
  return kHillWeight * hills + std::clamp(coarse.mask, 0.0f, 1.0f) * ridges;
}

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

}  // namespace

namespace generator {

// Every sample is a function of its global index alone (the coarse nodes sit on global multiples of
// kCoarseStep), so two regions agree bit for bit where they overlap.
void synthesiseRegion(std::uint64_t seed, float spacing_m, std::int64_t i0, std::int64_t j0, int w, int h,
                      std::span<float> out, int threads) {
  synthesiseRegionStepped(seed, spacing_m, 1, i0, j0, w, h, out, threads);
}

void synthesiseRegionStepped(std::uint64_t seed, float spacing_m, int step, std::int64_t i0, std::int64_t j0,
                             int w, int h, std::span<float> out, int threads) {
  const Layers layers(seed);
  const std::int64_t s = step;
  // Coarse node c sits on global sample c·kCoarseStep of the finest grid; one node before and two after the
  // region feed the cubic. With step ≥ kCoarseStep every sample sits on a node (its cubic weights are 0, 1,
  // 0, 0, exactly): the nodes are evaluated at the samples alone.
  const std::int64_t node_step = s >= kCoarseStep ? s : kCoarseStep;
  const std::int64_t c0x = floorDiv(i0 * s, node_step) - 1, c0z = floorDiv(j0 * s, node_step) - 1;
  const int coarse_w = int(floorDiv((i0 + w - 1) * s, node_step) + 3 - c0x);
  const int coarse_h = int(floorDiv((j0 + h - 1) * s, node_step) + 3 - c0z);
  std::vector<Coarse> coarse(std::size_t(coarse_w) * std::size_t(coarse_h));
  parallelFor(coarse_h, threads, [&](int row) {
    for (int col = 0; col < coarse_w; ++col) {
      coarse[std::size_t(row) * std::size_t(coarse_w) + std::size_t(col)] = coarseAt(
          layers, float((c0x + col) * node_step) * spacing_m, float((c0z + row) * node_step) * spacing_m);
    }
  });

  parallelFor(h, threads, [&](int row) {
    const std::int64_t j = (j0 + row) * s;  // in the finest grid
    const std::int64_t cj = floorDiv(j, node_step);
    float wz[4];
    catmullRomWeights(float(j - cj * node_step) / float(node_step), wz);
    for (int col = 0; col < w; ++col) {
      const std::int64_t i = (i0 + col) * s;
      const std::int64_t ci = floorDiv(i, node_step);
      float wx[4];
      catmullRomWeights(float(i - ci * node_step) / float(node_step), wx);
      Coarse c{0.0f, 0.0f, 0.0f, 0.0f};
      for (int b = 0; b < 4; ++b) {
        for (int a = 0; a < 4; ++a) {
          const Coarse& node =
              coarse[std::size_t(cj + b - 1 - c0z) * std::size_t(coarse_w) + std::size_t(ci + a - 1 - c0x)];
          const float weight = wx[a] * wz[b];
          c.warp_x_m += weight * node.warp_x_m;
          c.warp_z_m += weight * node.warp_z_m;
          c.mask += weight * node.mask;
          c.hills += weight * node.hills;
        }
      }
      const float x_m = float(i) * spacing_m + c.warp_x_m;
      const float z_m = float(j) * spacing_m + c.warp_z_m;
      out[std::size_t(row) * std::size_t(w) + std::size_t(col)] = heightAt(layers, x_m, z_m, c);
    }
  });
}

}  // namespace generator

namespace {

std::vector<float> synthesise(const GeneratorOptions& o, int threads) {
  const int n = o.size;
  std::vector<float> heights(std::size_t(n) * std::size_t(n));
  generator::synthesiseRegion(o.seed, o.spacing_m, 0, 0, n, n, heights, threads);

  // Normalise to [0, heightRange_m]. Min and max are exact, so this does not depend on the thread count.
  const auto [lo, hi] = std::minmax_element(heights.begin(), heights.end());
  const float low = *lo;
  const float scale = *hi > low ? o.heightRange_m / (*hi - low) : 0.0f;
  for (float& h : heights) h = (h - low) * scale;
  return heights;
}

// ---- [erosion] -------------------------------------------------------------------------------------------

// Gentler than Beyer's published set (capacity 4, erosion and deposition 0.3, gravity 4): his heights are a
// fraction of the map width, ours are in grid cells (slopes near 1 on the flanks), where his values strip
// the ridges and fill every basin flat within a droplet per cell.
generator::DropletErosionParams erosionParams(float droplets_per_cell) {
  generator::DropletErosionParams p;
  p.dropletsPerCell = droplets_per_cell;
  p.capacity = 1.0f;
  p.erodeRate = 0.1f;
  p.depositRate = 0.1f;
  p.gravity = 1.0f;
  return p;
}

// Raises every interior sample that lies below all eight neighbours to the lowest of them. Droplets that die
// in a hollow leave one-sample pits (a 1025² map gets ~2500); they catch the light as speckles and trap any
// later water simulation. Two such pits are never neighbours, so raising one cannot change another: finding
// them in parallel and raising them afterwards gives the same map for any thread count.
void fillSinglePits(std::vector<float>& heights, int n, int threads) {
  struct Raise {
    std::size_t index;
    float height_m;
  };
  std::vector<std::vector<Raise>> raises(std::size_t(std::max(n - 2, 0)));
  parallelFor(n - 2, threads, [&](int row) {
    const int j = row + 1;
    for (int i = 1; i + 1 < n; ++i) {
      const std::size_t k = std::size_t(j) * std::size_t(n) + std::size_t(i);
      float lowest = std::numeric_limits<float>::max();
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          if (di != 0 || dj != 0) lowest = std::min(lowest, heights[k + std::size_t(dj * n + di)]);
        }
      }
      if (heights[k] < lowest) raises[std::size_t(row)].push_back({k, lowest});
    }
  });
  for (const std::vector<Raise>& row : raises) {
    for (const Raise& r : row) heights[r.index] = r.height_m;
  }
}

void erode(std::vector<float>& heights, const GeneratorOptions& o, int threads) {
  // 2 droplets per coarse cell are 1/8 droplet per sample; with 0.2 per sample at full resolution that is
  // ~0.34 M droplets for a 1025² map. (0.3 looks the same from a distance and costs a third more.)
  generator::erodeAtScale(heights, o.size, o.size, o.spacing_m, 4, erosionParams(2.0f),
                          generator::mixSeed(o.seed, 100), threads);
  generator::erodeAtScale(heights, o.size, o.size, o.spacing_m, 1, erosionParams(0.2f),
                          generator::mixSeed(o.seed, 101), threads);
  fillSinglePits(heights, o.size, threads);
}

}  // namespace

// ---- [entry point] ---------------------------------------------------------------------------------------

Result<Heightfield> generateTerrain(const GeneratorOptions& options) {
  if (Status status = validate(options); !status) return status.error();
  const int threads =
      options.threads > 0 ? options.threads : std::max(1, int(std::thread::hardware_concurrency()));

  std::vector<float> heights = synthesise(options, threads);
  if (options.erosion) erode(heights, options, threads);

  Heightfield field(options.size, options.size, options.spacing_m, std::move(heights));
  field.updateRange();
  return field;
}

}  // namespace krajina
