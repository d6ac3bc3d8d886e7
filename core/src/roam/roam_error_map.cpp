// ROAM's diamonds and error map (roam.h): Duchaineau et al. 1997 (nested wedgies); the thesis's
// RecurseCalculateError (§3.2.2), which took the max of a triangle's and its children's errors, made
// conservative with the sum of Duchaineau's recurrence, and computed bottom-up over the grid in one pass
// instead of one recursion per segment.
#include <algorithm>
#include <bit>
#include <cmath>

#include <fmt/format.h>

#include "krajina/core/roam.h"

namespace krajina {
namespace {

int trailingZeros(int v, int if_zero) {
  return v == 0 ? if_zero : std::countr_zero(unsigned(v));
}

}  // namespace

RoamDiamond roamDiamond(int i, int j, int n) {
  RoamDiamond d;
  const int size = 1 << n;
  if (i < 0 || j < 0 || i > size || j > size) return d;
  const int ci = trailingZeros(i, n + 1), cj = trailingZeros(j, n + 1), k = std::min(ci, cj);
  if (k >= n) return d;  // a corner
  const int h = 1 << k;
  d.valid = true;
  d.half = h;
  d.centre = {i, j};
  d.square = ci == cj;
  d.depth = 2 * (n - 1 - k) + (d.square ? 0 : 1);
  glm::ivec2 apex[2];
  if (d.square) {
    const bool main = (((i >> (k + 1)) + (j >> (k + 1))) & 1) == 0;
    if (main) {
      d.end[0] = {i - h, j - h}, d.end[1] = {i + h, j + h};
      apex[0] = {i + h, j - h}, apex[1] = {i - h, j + h};
    } else {
      d.end[0] = {i + h, j - h}, d.end[1] = {i - h, j + h};
      apex[0] = {i - h, j - h}, apex[1] = {i + h, j + h};
    }
  } else if (ci == k) {  // i an odd multiple of h: the hypotenuse runs along x
    d.end[0] = {i - h, j}, d.end[1] = {i + h, j};
    apex[0] = {i, j - h}, apex[1] = {i, j + h};
  } else {
    d.end[0] = {i, j - h}, d.end[1] = {i, j + h};
    apex[0] = {i - h, j}, apex[1] = {i + h, j};
  }
  for (const glm::ivec2& a : apex) {
    if (a.x < 0 || a.y < 0 || a.x > size || a.y > size) continue;
    d.apex[d.apexes++] = a;
    for (const glm::ivec2& e : d.end) {
      const glm::ivec2 sum = a + e;
      if ((sum.x & 1) == 0 && (sum.y & 1) == 0) d.child[d.children++] = sum / 2;
    }
  }
  return d;
}

Result<RoamErrorMap> buildRoamErrorMap(const Heightfield& field) {
  const int w = field.width();
  if (field.height() != w || w < 3 || !std::has_single_bit(unsigned(w - 1)))
    return Error{
        fmt::format("roam: the heightmap is {}x{} samples; ROAM's bintree needs a square of 2^n + 1 "
                    "samples a side (257, 513, 1025, 2049, 4097, ...)",
                    field.width(), field.height())};
  const int n = std::countr_zero(unsigned(w - 1)), size = w - 1;
  const std::size_t stride = std::size_t(w);
  const auto heights = field.heights();
  const auto [lo_it, hi_it] = std::minmax_element(heights.begin(), heights.end());

  RoamErrorMap map;
  map.levels = n;
  map.size = w;
  // 65000 of 65535 quanta for the range: room for the rounding margins below.
  const double range = std::max(1e-3, double(*hi_it) - double(*lo_it));
  const double hq = range / 65000.0;
  map.heightQuantum_m = float(hq);
  map.heightBase_m = float(double(*lo_it) - 4.0 * hq);
  map.entries.assign(field.sampleCount(), {});
  // Rounded out: truncation of a positive value (the base lies 4 quanta below the lowest sample) is the
  // floor; the floor + 1 is at least the ceiling. ±5 % of a quantum keeps decoding in float outside the true
  // value.
  const float base = map.heightBase_m, inv_hq = float(1.0 / hq);
  auto quant_low = [&](float h) {
    return std::uint16_t(int((h - base) * inv_hq - 0.05f));
  };
  auto quant_high = [&](float h) {
    return std::uint16_t(int((h - base) * inv_hq + 0.05f) + 1);
  };

  std::vector<float> bound(field.sampleCount(), 0.0f);
  RoamErrorMap::Entry* entry = map.entries.data();
  const float* hgt = heights.data();
  auto at = [&](int i, int j) {
    return std::size_t(j) * stride + std::size_t(i);
  };

  for (int k = 0; k < n; ++k) {
    const int h = 1 << k, h2 = h / 2;
    // An edge diamond (children: squares of level k − 1 at its legs' midpoints); axis 0: the hypotenuse along
    // x (i an odd multiple of h), axis 1: along z (j odd).
    auto edge = [&](int i, int j, int axis) {
      const int di = axis == 0 ? h : 0, dj = axis == 0 ? 0 : h;
      const std::size_t c = at(i, j);
      const float delta = hgt[c] - 0.5f * (hgt[at(i - di, j - dj)] + hgt[at(i + di, j + dj)]);
      // The apexes are (i ∓ dj, j ∓ di).
      const bool apex0 = axis == 0 ? j - h >= 0 : i - h >= 0,
                 apex1 = axis == 0 ? j + h <= size : i + h <= size;
      float e = 0.0f;
      std::uint16_t lo, hi;
      if (k == 0) {
        float mn = std::min({hgt[c], hgt[at(i - di, j - dj)], hgt[at(i + di, j + dj)]});
        float mx = std::max({hgt[c], hgt[at(i - di, j - dj)], hgt[at(i + di, j + dj)]});
        if (apex0) mn = std::min(mn, hgt[at(i - dj, j - di)]), mx = std::max(mx, hgt[at(i - dj, j - di)]);
        if (apex1) mn = std::min(mn, hgt[at(i + dj, j + di)]), mx = std::max(mx, hgt[at(i + dj, j + di)]);
        lo = quant_low(mn), hi = quant_high(mx);
      } else {
        lo = 0xFFFF, hi = 0;
        auto take = [&](std::size_t child) {
          e = std::max(e, bound[child]);
          lo = std::min(lo, entry[child].low), hi = std::max(hi, entry[child].high);
        };
        // Children at the midpoints of apex–end: centre ± (h/2 along the hypotenuse) ± (h/2 towards the
        // apex).
        const int p = h2 * (di + dj) / h, q = h2 * (di - dj) / h;
        if (apex0) take(at(i - p, j - p)), take(at(i + q, j - q));
        if (apex1) take(at(i - q, j + q)), take(at(i + p, j + p));
      }
      bound[c] = std::abs(delta) + e;
      entry[c].low = lo, entry[c].high = hi;
    };
    // A square diamond (children: the edges of level k at the square's edge midpoints).
    auto square = [&](int i, int j) {
      const bool main = (((i >> (k + 1)) + (j >> (k + 1))) & 1) == 0;
      const std::size_t c = at(i, j);
      const float ends = main ? hgt[at(i - h, j - h)] + hgt[at(i + h, j + h)]
                              : hgt[at(i + h, j - h)] + hgt[at(i - h, j + h)];
      const std::size_t ch[4] = {at(i - h, j), at(i + h, j), at(i, j - h), at(i, j + h)};
      float e = 0.0f;
      std::uint16_t lo = 0xFFFF, hi = 0;
      for (const std::size_t child : ch) {
        e = std::max(e, bound[child]);
        lo = std::min(lo, entry[child].low), hi = std::max(hi, entry[child].high);
      }
      bound[c] = std::abs(hgt[c] - 0.5f * ends) + e;
      entry[c].low = lo, entry[c].high = hi;
    };
    // One sweep down the rows, each diamond after its children: the x-edges of row j + h, then row j's
    // z-edges and squares (which read the x-edges of rows j ± h), so the level streams through memory once.
    auto edges_x = [&](int j) {
      for (int i = h; i < size; i += 2 * h) edge(i, j, 0);
    };
    edges_x(0);
    for (int j = h; j < size; j += 2 * h) {
      edges_x(j + h);
      for (int i = 0; i <= size; i += 2 * h) edge(i, j, 1);
      for (int i = h; i < size; i += 2 * h) square(i, j);
    }
  }

  const float max_bound = *std::max_element(bound.begin(), bound.end());
  const double eq = std::max(1e-6, double(max_bound) / 65000.0);
  const float inv_eq = float(1.0 / eq);
  map.errorQuantum_m = float(eq);
  for (std::size_t s = 0; s < bound.size(); ++s)
    entry[s].error = bound[s] > 0.0f ? std::uint16_t(int(bound[s] * inv_eq + 0.05f) + 1) : 0;
  return map;
}

}  // namespace krajina
