// Void filling: each void sample interpolated from the nearest valid samples along its row and its column.
//
// Linear interpolation across the gap along scan lines, the simplest of the DEM void-filling methods that
// Reuter, Nelson & Jarvis (2007, "An evaluation of void-filling interpolation methods for SRTM data", IJGIS
// 21(9)) compare with kriging and splines; it is exact on planes and never overshoots its neighbours. Per
// void:
//  - two-sided runs: the linear interpolation across the gap along the row and along the column, averaged
//    with weights 1/gap, so a short gap (better evidence) counts more;
//  - otherwise (the run reaches the border on one side): the nearest valid value on the other side, averaged
//    over row and column;
//  - a void whose whole row and whole column are void gets nothing in the first pass; a second pass, which
//    treats the first pass's fills as valid, always reaches it (its row now crosses a filled column), so at
//    most two passes run.
// Estimates use only samples valid at the start of a pass, never fills of the same pass: the result does not
// depend on the order of work. Cost: O(width · height) per pass, about 20 bytes of scratch per void.
#include <fmt/format.h>

#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "krajina/core/heightmap_io.h"

namespace krajina {
namespace {

struct Estimate {
  float sum2 = 0.0f;     // Σ weight · two-sided interpolation
  float weight2 = 0.0f;  // Σ weight
  float sum1 = 0.0f;     // Σ one-sided nearest values
  std::uint8_t count1 = 0;
};

void addTwoSided(Estimate& e, float before, float after, int offset, int gap) {
  // offset: distance from the valid sample before; gap: distance between the two valid samples.
  const float t = float(offset) / float(gap);
  const float weight = 1.0f / float(gap);
  e.sum2 += (before + (after - before) * t) * weight;
  e.weight2 += weight;
}

void addOneSided(Estimate& e, float value) {
  e.sum1 += value;
  ++e.count1;
}

// One pass over the `voids` NaN samples (ranked in row-major order); returns how many are still void.
std::size_t fillPass(std::span<float> h, int width, int height, std::size_t voids) {
  std::vector<Estimate> est(voids);
  const auto at = [&](int i, int j) -> float& {
    return h[std::size_t(j) * std::size_t(width) + std::size_t(i)];
  };

  // Rows: runs of voids [s, e) with valid samples at s - 1 and e when inside the row.
  std::size_t rank = 0;
  for (int j = 0; j < height; ++j) {
    int i = 0;
    while (i < width) {
      if (!std::isnan(at(i, j))) {
        ++i;
        continue;
      }
      const int s = i;
      while (i < width && std::isnan(at(i, j))) ++i;
      const int e = i;
      for (int k = s; k < e; ++k) {
        Estimate& estimate = est[rank++];
        if (s > 0 && e < width) {
          addTwoSided(estimate, at(s - 1, j), at(e, j), k - (s - 1), e - (s - 1));
        } else if (s > 0) {
          addOneSided(estimate, at(s - 1, j));
        } else if (e < width) {
          addOneSided(estimate, at(e, j));
        }
      }
    }
  }
  assert(rank == voids);

  // Columns, in row-major sweeps (cache-friendly): bottom-up records each void's next valid row below, then
  // top-down pairs it with the last valid row above.
  {
    std::vector<std::int32_t> below(voids);
    std::vector<std::int32_t> next_valid(std::size_t(width), height);  // height: none
    for (int j = height - 1; j >= 0; --j) {
      for (int i = width - 1; i >= 0; --i) {
        if (std::isnan(at(i, j))) {
          below[--rank] = next_valid[std::size_t(i)];
        } else {
          next_valid[std::size_t(i)] = j;
        }
      }
    }
    std::vector<std::int32_t> last_valid(std::size_t(width), -1);  // -1: none
    for (int j = 0; j < height; ++j) {
      for (int i = 0; i < width; ++i) {
        if (!std::isnan(at(i, j))) {
          last_valid[std::size_t(i)] = j;
          continue;
        }
        const int above = last_valid[std::size_t(i)];
        const int under = below[rank];
        Estimate& estimate = est[rank++];
        if (above >= 0 && under < height) {
          addTwoSided(estimate, at(i, above), at(i, under), j - above, under - above);
        } else if (above >= 0) {
          addOneSided(estimate, at(i, above));
        } else if (under < height) {
          addOneSided(estimate, at(i, under));
        }
      }
    }
  }

  // Write the estimates only now, so none of this pass's fills fed another estimate.
  std::size_t remaining = 0;
  rank = 0;
  for (float& sample : h) {
    if (!std::isnan(sample)) continue;
    const Estimate& estimate = est[rank++];
    if (estimate.weight2 > 0.0f) {
      sample = estimate.sum2 / estimate.weight2;
    } else if (estimate.count1 > 0) {
      sample = estimate.sum1 / float(estimate.count1);
    } else {
      ++remaining;
    }
  }
  return remaining;
}

}  // namespace

Result<std::size_t> fillVoids(std::span<float> heights, int width, int height) {
  assert(width >= 1 && height >= 1);
  assert(heights.size() == std::size_t(width) * std::size_t(height));
  std::size_t voids = 0;
  for (float& h : heights) {
    if (!std::isfinite(h)) {
      h = std::numeric_limits<float>::quiet_NaN();  // ±Inf too: one marker for the passes
      ++voids;
    }
  }
  if (voids == 0) return std::size_t(0);
  if (voids == heights.size()) {
    return Error{fmt::format("all {} samples are void: nothing to interpolate from", voids)};
  }
  std::size_t remaining = voids;
  for ([[maybe_unused]] int pass = 0; remaining > 0; ++pass) {
    assert(pass < 2);  // see the file comment: two passes always suffice
    remaining = fillPass(heights, width, height, remaining);
  }
  return voids;
}

}  // namespace krajina
