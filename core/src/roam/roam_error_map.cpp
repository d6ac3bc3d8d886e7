// ROAM's diamonds and error map (roam.h): Duchaineau et al. 1997 (nested wedgies); the thesis's
// RecurseCalculateError (§3.2.2), which took the max of a triangle's and its children's errors, made
// conservative with the sum of Duchaineau's recurrence, and computed bottom-up over the grid in one pass
// instead of one recursion per segment.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <memory>
#include <new>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

namespace {

using Entry = RoamErrorMap::Entry;

// The lowest and highest of the heights (SSE2 where there is one: a float min/max reduction does not
// vectorise by itself, NaNs being ordered).
template <bool kSimd>
std::pair<float, float> heightRange(const float* h, std::size_t count) {
  float lowest = h[0], highest = h[0];
  std::size_t s = 0;
#if defined(__SSE2__)
  if constexpr (kSimd) {
    __m128 lo = _mm_set1_ps(h[0]), hi = lo;
    for (; s + 4 <= count; s += 4) {
      const __m128 v = _mm_loadu_ps(h + s);
      lo = _mm_min_ps(lo, v), hi = _mm_max_ps(hi, v);
    }
    alignas(16) float l[4], u[4];
    _mm_store_ps(l, lo), _mm_store_ps(u, hi);
    for (int k = 0; k < 4; ++k) lowest = std::min(lowest, l[k]), highest = std::max(highest, u[k]);
  }
#endif
  for (; s < count; ++s) lowest = std::min(lowest, h[s]), highest = std::max(highest, h[s]);
  return {lowest, highest};
}

// Heights to 16-bit quanta, rounded out (buildRoamErrorMap).
struct Quant {
  float base, inv;
  std::uint16_t low(float h) const { return std::uint16_t(int((h - base) * inv - 0.05f)); }
  std::uint16_t high(float h) const { return std::uint16_t(int((h - base) * inv + 0.05f) + 1); }
};

// While the map is built, each entry holds its diamond's bound in float (the quantum is fixed only by the
// largest, the root's, at the end) beside its quantised interval: one 8 B record per sample, so that a level
// reads a child's bound and interval in one look, and the map is quantised in place at the end (a table of
// float bounds beside the entries was 4 MB more to write and read again at 1025²).
struct Build {
  float bound;
  std::uint16_t low, high;
};
static_assert(sizeof(Build) == sizeof(Entry) && offsetof(Build, low) == 4 && offsetof(Build, high) == 6);

// The passes below work on whole rows of one level (h = 2^k; H = 1 is the finest level, spelled out so that
// the compiler sees unit strides and vectorises; H = 0: h at run time). Rows are pointers into the grid
// (heights, records) at the row's start. A child or apex outside the map is replaced by one inside (or by
// the centre), which leaves a max or a hull unchanged, so the loops have no branches.
struct Rows {
  const float* hgt;
  Build* rec;
  std::size_t stride;
  const float* h(int j) const { return hgt + std::size_t(j) * stride; }
  Build* r(int j) const { return rec + std::size_t(j) * stride; }
};

// The finest edges (k = 0): no children; the interval is the hull of the diamond's own corners.
// x-edges of row j (j even): hypotenuse (i ∓ 1, j), apexes (i, j ∓ 1).
void finestEdgesX(const Rows& g, int j, int size, Quant q) {
  const float* row = g.h(j);
  const float* up = j > 0 ? g.h(j - 1) : row;
  const float* down = j < size ? g.h(j + 1) : row;
  Build* out = g.r(j);
  for (int i = 1; i < size; i += 2) {
    const float c = row[i], l = row[i - 1], r = row[i + 1], u = up[i], d = down[i];
    const float mn = std::min(std::min(std::min(l, r), std::min(u, d)), c);
    const float mx = std::max(std::max(std::max(l, r), std::max(u, d)), c);
    out[i] = {std::abs(c - 0.5f * (l + r)), q.low(mn), q.high(mx)};
  }
}
// z-edges of row j (j odd): hypotenuse (i, j ∓ 1), apexes (i ∓ 1, j), i even.
void finestEdgeZ(const Rows& g, int i, int j, int size, Quant q) {
  const float* row = g.h(j);
  const float c = row[i], u = g.h(j - 1)[i], d = g.h(j + 1)[i];
  const float l = i > 0 ? row[i - 1] : c, r = i < size ? row[i + 1] : c;
  const float mn = std::min(std::min(std::min(l, r), std::min(u, d)), c);
  const float mx = std::max(std::max(std::max(l, r), std::max(u, d)), c);
  g.r(j)[i] = {std::abs(c - 0.5f * (u + d)), q.low(mn), q.high(mx)};
}
void finestEdgesZ(const Rows& g, int j, int size, Quant q) {
  const float* row = g.h(j);
  const float* up = g.h(j - 1);
  const float* down = g.h(j + 1);
  Build* out = g.r(j);
  finestEdgeZ(g, 0, j, size, q);
  for (int i = 2; i < size; i += 2) {
    const float c = row[i], l = row[i - 1], r = row[i + 1], u = up[i], d = down[i];
    const float mn = std::min(std::min(std::min(l, r), std::min(u, d)), c);
    const float mx = std::max(std::max(std::max(l, r), std::max(u, d)), c);
    out[i] = {std::abs(c - 0.5f * (u + d)), q.low(mn), q.high(mx)};
  }
  finestEdgeZ(g, size, j, size, q);
}

// A diamond of level k ≥ 1 from its four children (l, r, u, d: a missing child is one of the others) and
// its own δ: the bound |δ| + the children's largest, the hull of their intervals.
inline Build parentOf(float delta, const Build& l, const Build& r, const Build& u, const Build& d) {
  return {std::abs(delta) + std::max(std::max(l.bound, r.bound), std::max(u.bound, d.bound)),
          std::min(std::min(l.low, r.low), std::min(u.low, d.low)),
          std::max(std::max(l.high, r.high), std::max(u.high, d.high))};
}

// Edges of level k ≥ 1: children are the squares of level k − 1 at the legs' midpoints.
// x-edges of row j (an even multiple of h): i odd multiples of h, children (i ± h/2, j ± h/2).
template <int H>
void edgesX(const Rows& g, int j, int size, int h_runtime) {
  const int h = H > 0 ? H : h_runtime, h2 = h / 2;
  const float* row = g.h(j);
  const int ju = j > 0 ? j - h2 : j + h2, jd = j < size ? j + h2 : j - h2;
  const Build *ru = g.r(ju), *rd = g.r(jd);
  Build* out = g.r(j);
  for (int i = h; i < size; i += 2 * h)
    out[i] =
        parentOf(row[i] - 0.5f * (row[i - h] + row[i + h]), ru[i - h2], ru[i + h2], rd[i - h2], rd[i + h2]);
}
// z-edges of row j (an odd multiple of h): i even multiples of h, children (i ± h/2, j ± h/2) inside the map.
template <int H>
void edgesZ(const Rows& g, int j, int size, int h_runtime) {
  const int h = H > 0 ? H : h_runtime, h2 = h / 2;
  const float *row = g.h(j), *up = g.h(j - h), *down = g.h(j + h);
  const Build *ru = g.r(j - h2), *rd = g.r(j + h2);
  Build* out = g.r(j);
  auto one = [&](int i, int il, int ir) {
    out[i] = parentOf(row[i] - 0.5f * (up[i] + down[i]), ru[il], ru[ir], rd[il], rd[ir]);
  };
  one(0, h2, h2);
  for (int i = 2 * h; i < size; i += 2 * h) one(i, i - h2, i + h2);
  one(size, size - h2, size - h2);
}
// Squares of row j (an odd multiple of h), i odd multiples of h: children (i ± h, j), (i, j ± h), the edges
// of level k; the diagonal is the main one where (i >> (k+1)) + (j >> (k+1)) is even, so it alternates
// along the row.
template <int H>
void squares(const Rows& g, int j, int k, int size, int h_runtime) {
  const int h = H > 0 ? H : h_runtime;
  const float *row = g.h(j), *up = g.h(j - h), *down = g.h(j + h);
  const Build *ru = g.r(j - h), *rd = g.r(j + h);
  Build* out = g.r(j);
  const int jpar = (j >> (k + 1)) & 1;
  for (int i = h, m = 0; i < size; i += 2 * h, ++m) {
    const bool main = ((m + jpar) & 1) == 0;  // i >> (k + 1) == m
    const float ends = main ? up[i - h] + down[i + h] : up[i + h] + down[i - h];
    out[i] = parentOf(row[i] - 0.5f * ends, out[i - h], out[i + h], ru[i], rd[i]);
  }
}

template <bool kSimd>
Result<RoamErrorMap> buildErrorMap(const Heightfield& field) {
  const int w = field.width();
  if (field.height() != w || w < 3 || !std::has_single_bit(unsigned(w - 1)))
    return Error{
        fmt::format("roam: the heightmap is {}x{} samples; ROAM's bintree needs a square of 2^n + 1 "
                    "samples a side (257, 513, 1025, 2049, 4097, ...)",
                    field.width(), field.height())};
  const int n = std::countr_zero(unsigned(w - 1)), size = w - 1;
  const auto heights = field.heights();
  const auto [lowest, highest] = heightRange<kSimd>(heights.data(), heights.size());

  RoamErrorMap map;
  map.levels = n;
  map.size = w;
  // 65000 of 65535 quanta for the range: room for the rounding margins below.
  const double range = std::max(1e-3, double(highest) - double(lowest));
  const double hq = range / 65000.0;
  map.heightQuantum_m = float(hq);
  map.heightBase_m = float(double(lowest) - 4.0 * hq);
  map.entries.resize(field.sampleCount());  // not zeroed: every entry is written below
  // Rounded out: truncation of a positive value (the base lies 4 quanta below the lowest sample) is the
  // floor; the floor + 1 is at least the ceiling. ±5 % of a quantum keeps decoding in float outside the true
  // value.
  const Quant quant{map.heightBase_m, float(1.0 / hq)};

  // Bounds in float until the largest fixes the error quantum (Build, in the entries' storage). Every
  // diamond's bound and interval is written by the passes below; the four corners are not diamonds: zero.
  const std::size_t count = field.sampleCount();
  Entry* entry = map.entries.data();
  for (std::size_t s = 0; s < count; ++s) ::new (static_cast<void*>(entry + s)) Build;  // no code
  Build* const rec = std::launder(reinterpret_cast<Build*>(entry));
  for (const std::size_t corner :
       {std::size_t(0), std::size_t(size), count - 1 - std::size_t(size), count - 1})
    rec[corner] = Build{0.0f, 0, 0};
  const Rows g{heights.data(), rec, std::size_t(w)};

  // All levels in one sweep down the map, each diamond after its children, so that what a level reads is
  // still in the cache from the level below. Level k's step at row j (an odd multiple of h): the x-edges of
  // row j + h (reading the squares of level k − 1 up to row j + 3h/2), then row j's z-edges and squares
  // (which read the x-edges of rows j ± h). After each row of the finest level, every coarser level runs
  // the steps whose rows below it are done. next[k]: level k's next step; rows above it are done.
  std::array<int, 32> next{};
  for (int k = 0; k < n; ++k) next[k] = 1 << k;
  auto step = [&](int k) {
    const int h = 1 << k, j = next[k];
    auto rowX = [&](int row) {
      if (k == 0)
        finestEdgesX(g, row, size, quant);
      else if (k == 1)
        edgesX<2>(g, row, size, h);
      else
        edgesX<0>(g, row, size, h);
    };
    if (j == h) rowX(0);
    rowX(j + h);
    if (k == 0) {
      finestEdgesZ(g, j, size, quant);
      squares<1>(g, j, k, size, h);
    } else {
      if (k == 1)
        edgesZ<2>(g, j, size, h);
      else
        edgesZ<0>(g, j, size, h);
      squares<0>(g, j, k, size, h);
    }
    next[k] = j + 2 * h;
  };
  auto ready = [&](int k) {
    const int h = 1 << k;
    return next[k] < size && next[k - 1] > std::min(next[k] + 3 * h / 2, size - h / 2);
  };
  while (next[0] < size) {
    step(0);
    for (int k = 1; k < n; ++k)
      while (ready(k)) step(k);
  }

  // The largest bound is the root's: every diamond descends from the root (the map's centre) and a
  // parent's bound, |δ| + max over its children, is at least each child's, in float too.
  const float max_bound = rec[map.index(size / 2, size / 2)].bound;
  const double eq = std::max(1e-6, double(max_bound) / 65000.0);
  const float inv_eq = float(1.0 / eq);
  map.errorQuantum_m = float(eq);
  // Each record as one 64-bit word, the float bound in its low 32 bits, the interval above, into an entry:
  // the error in its low 16 bits, the interval shifted down beside it, the state bytes (the top 16 bits)
  // zeroed.
  static_assert(sizeof(Entry) == 8 && offsetof(Entry, error) == 0 && offsetof(Entry, low) == 2 &&
                offsetof(Entry, split) == 6);
  std::size_t s = 0;
#if defined(__SSE2__)
  if constexpr (kSimd) {
    const __m128 scale = _mm_set1_ps(inv_eq), margin = _mm_set1_ps(0.05f), zero = _mm_setzero_ps();
    const __m128i one = _mm_set1_epi32(1), keep = _mm_set1_epi64x(0x0000FFFFFFFF0000);
    for (; s + 4 <= count; s += 4) {
      __m128i* words = reinterpret_cast<__m128i*>(static_cast<void*>(entry + s));
      const __m128i w0 = _mm_loadu_si128(words), w1 = _mm_loadu_si128(words + 1);
      const __m128 v = _mm_shuffle_ps(_mm_castsi128_ps(w0), _mm_castsi128_ps(w1), _MM_SHUFFLE(2, 0, 2, 0));
      const __m128i q =
          _mm_and_si128(_mm_castps_si128(_mm_cmpgt_ps(v, zero)),
                        _mm_add_epi32(_mm_cvttps_epi32(_mm_add_ps(_mm_mul_ps(v, scale), margin)), one));
      _mm_storeu_si128(words, _mm_or_si128(_mm_and_si128(_mm_srli_epi64(w0, 16), keep),
                                           _mm_unpacklo_epi32(q, _mm_setzero_si128())));
      _mm_storeu_si128(words + 1, _mm_or_si128(_mm_and_si128(_mm_srli_epi64(w1, 16), keep),
                                               _mm_unpackhi_epi32(q, _mm_setzero_si128())));
    }
  }
#endif
  for (; s < count; ++s) {
    std::uint64_t word;
    float b;
    std::memcpy(&word, &entry[s], sizeof word);
    std::memcpy(&b, &entry[s], sizeof b);
    const std::uint64_t q = b > 0.0f ? std::uint64_t(int(b * inv_eq + 0.05f) + 1) : 0u;
    word = ((word >> 16) & std::uint64_t(0x0000FFFFFFFF0000)) | q;
    std::memcpy(&entry[s], &word, sizeof word);
  }
  return map;
}

}  // namespace

Result<RoamErrorMap> buildRoamErrorMap(const Heightfield& field) {
  return buildErrorMap<true>(field);
}
Result<RoamErrorMap> buildRoamErrorMapScalar(const Heightfield& field) {
  return buildErrorMap<false>(field);
}

}  // namespace krajina
