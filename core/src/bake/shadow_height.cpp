// Shadow heights and sun visibility (thesis §2.1.3 "ShadowVolume-mapa"; the exact running-maximum sweep of
// REFERENCES.md "Lighting and shadows"; the penumbra from the sun's two limbs).
//
// [SECTION] Sweep geometry   the light direction as steps along the dominant axis and a shift across
// [SECTION] Exact sweep      bands of parallel lines, one running maximum per line and elevation
// [SECTION] Thesis march     per texel, a fixed number of samples towards the sun
// [SECTION] Entry points     parameter checks, set suns, threads
//
// The exact sweep. Number the steps q = 0, 1, ... along the dominant axis starting on the sun's side, and the
// cross coordinate r (rows for an x-dominant light, columns for a z-dominant one). Line k passes r = k + t·q
// at step q, t in [−1, 1], so at one step every line has the same fractional offset f: line k sits between
// samples k + ⌊t·q⌋ and the next, its height is their linear interpolation, and each texel r lies between two
// adjacent lines with weights f and 1 − f. Per line and elevation e' the sweep keeps the running maximum L =
// max(h_line, L − Δ·tan e'); before the update, U = L − Δ·tan e' is the shadow volume's height from upstream
// and c = U − h_line the line's clearance (> 0: in shadow). A texel's clearance is interpolated between its
// two lines; S = h + max(c, 0). The lines are split into bands that run in parallel; a band also carries the
// line just below its first (computed twice), so no band reads another's state.
//
// Edges: a line entering the grid has nothing upstream and starts with the clearance of flat ground; texels
// on the edge the lines enter through are lit (their way to the sun leaves the grid at once); texels on the
// other edges take their one line inside the grid.
//
// Memory traffic: when the cross coordinate is the column (a z-dominant light, north or south) a band reads
// and writes contiguous row segments and the loops vectorise. For an x-dominant light a step needs one sample
// from each row, so a band copies tiles of 32 columns into column-major scratch (8×8 register transposes),
// runs the same loops on them and copies its texels back; at 4097² on two cores that costs 1.5–1.9× the
// z-dominant sweep, most of it in the copy back (stores of 32 bytes into 8 rows at a time). Both prefetch the
// next rows by hand: the hardware prefetcher stops at 4 KB pages, and rows of 2^n + 1 floats put one column
// of every row into the same few L1 sets.
#include "krajina/core/shadow_height.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "bake/parallel_items.h"
#include "bake/vector_math.h"

namespace krajina {
namespace {

// The per-line arrays of a band are distinct; with three elevations GCC has too many pointer pairs to check
// at run time and would give up vectorising without being told.
#if defined(__clang__)
#define KRAJINA_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define KRAJINA_IVDEP _Pragma("GCC ivdep")
#else
#define KRAJINA_IVDEP
#endif

// A line's running maximum before it enters the grid; finite, so that 0 · it = 0.
constexpr float kNoTerrain = -1e30f;

// ---------------------------------------------------------------------------------------------------------------
// [SECTION] Sweep geometry

struct Sweep {
  int steps = 0;                   // along the dominant axis
  int cross = 0;                   // across it
  std::ptrdiff_t origin = 0;       // element index of (q = 0, r = 0)
  std::ptrdiff_t stepStride = 0;   // elements per step (±1 or ±width)
  std::ptrdiff_t crossStride = 0;  // elements per cross unit (width or 1)
  double slope = 0.0;              // t: cross shift per step
  double stepLength_m = 0.0;       // horizontal distance along the light per step
};

Sweep makeSweep(const Heightfield& field, double azimuth_deg) {
  const double az = azimuth_deg * (std::numbers::pi / 180.0);
  // Horizontal direction the light travels in (away from the sun), in (x, z): the sun is at (sin a, −cos a).
  const double wx = -std::sin(az);
  const double wz = std::cos(az);
  const int w = field.width(), h = field.height();
  Sweep s;
  // A diagonal sun (|wx| = |wz| up to rounding: sin 135° and cos 135° differ in the last bit) has t = ±1 on
  // either axis; it takes the z-dominant sweep, whose rows are contiguous, at half the x-dominant's cost.
  const bool diagonal = std::abs(std::abs(wx) - std::abs(wz)) < 1e-12;
  if (!diagonal && std::abs(wx) > std::abs(wz)) {  // x-dominant: one step per column, lines across the rows
    s.steps = w;
    s.cross = h;
    s.stepStride = wx < 0 ? -1 : 1;
    s.origin = wx < 0 ? w - 1 : 0;
    s.crossStride = w;
    s.slope = wz / std::abs(wx);
  } else {  // z-dominant: one step per row, lines across the columns
    s.steps = h;
    s.cross = w;
    s.stepStride = wz < 0 ? -std::ptrdiff_t(w) : std::ptrdiff_t(w);
    s.origin = wz < 0 ? std::ptrdiff_t(h - 1) * w : 0;
    s.crossStride = 1;
    s.slope = wx / std::abs(wz);
  }
  // Axis-aligned and diagonal suns put every texel on a line; do not let cos(90°) = 6e-17 spoil that.
  if (std::abs(s.slope) < 1e-12) s.slope = 0.0;
  if (std::abs(std::abs(s.slope) - 1.0) < 1e-12) s.slope = s.slope < 0 ? -1.0 : 1.0;
  s.stepLength_m = double(field.spacing()) * std::sqrt(1.0 + s.slope * s.slope);
  return s;
}

// Which elevations a sweep or march tracks: kHard → index 0 (the sun's centre), kSoft → the upper then the
// lower limb after it.
template <bool kHard, bool kSoft>
struct Limbs {
  static constexpr int kCount = (kHard ? 1 : 0) + (kSoft ? 2 : 0);
  static constexpr int kTop = kHard ? 1 : 0;
  static constexpr int kBottom = kTop + 1;
};

struct Outputs {
  float* shadowHeight = nullptr;
  float* visibility = nullptr;
};

// Writes one texel from its clearances c[] (> 0: that far below the shadow volume) to shadow[i] and/or
// visibility[i].
template <bool kHard, bool kSoft>
inline void emit(const float* c, float h, float* __restrict shadow, float* __restrict visibility,
                 std::ptrdiff_t i) {
  using Li = Limbs<kHard, kSoft>;
  if constexpr (kHard) shadow[i] = h + std::max(c[0], 0.0f);
  if constexpr (kSoft) {
    const float top = c[Li::kTop], bottom = c[Li::kBottom];  // top <= bottom: the upper limb is easier to see
    // Visible fraction −top / (bottom − top): 1 when even the lower limb clears (bottom <= 0), 0 when the
    // upper limb is hidden too (top >= 0).
    const float ramp = std::min(std::max(-top / (bottom - top), 0.0f), 1.0f);
    visibility[i] = bottom <= 0.0f ? 1.0f : ramp;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// [SECTION] Exact sweep

// A band: the lines whose "upper" index kB lies in [kbBegin, kbEnd); it owns the texels r with r − ⌊t·q⌋ in
// that range. Slot m holds line kbBegin − 1 + m (the line below the first is computed by two bands).
template <int K>
struct Band {
  int kbBegin = 0, kbEnd = 0, slots = 0;
  float drop[K];  // Δ·tan e' per elevation
  std::vector<float> storage;
  float* L[K];  // running maxima
  float* C[K];  // clearances at the current step

  Band(int kb_begin, int kb_end, const float* drops)
      : kbBegin(kb_begin), kbEnd(kb_end), slots(kb_end - kb_begin + 1) {
    storage.resize(std::size_t(2 * K * slots));
    for (int e = 0; e < K; ++e) {
      drop[e] = drops[e];
      L[e] = storage.data() + std::size_t(e * slots);
      C[e] = storage.data() + std::size_t((K + e) * slots);
      std::fill(L[e], L[e] + slots, kNoTerrain);
      std::fill(C[e], C[e] + slots, 0.0f);
    }
  }
};

// ⌊t·q⌋ and t·q − ⌊t·q⌋, in double so that long sweeps do not drift. A shift within 1e-9 of a whole number is
// taken as whole: t = tan(atan(1/2)) comes out as 0.49999999999999994, and a line 1e-16 short of the first
// row would count as off the grid and skip that row.
inline void shiftAt(double slope, int q, int& n, float& f) {
  const double tq = slope * double(q);
  const double whole = std::round(tq);
  if (std::abs(tq - whole) < 1e-9) {
    n = int(whole);
    f = 0.0f;
    return;
  }
  const double fl = std::floor(tq);
  n = int(fl);
  f = float(tq - fl);
}

// shiftAt for every step of a sweep, computed once and shared by its bands; the transposed sweep also reads
// the next tile's ahead of time.
struct Shifts {
  std::vector<int> whole;
  std::vector<float> frac;
  explicit Shifts(const Sweep& s) : whole(std::size_t(s.steps)), frac(std::size_t(s.steps)) {
    for (int q = 0; q < s.steps; ++q) shiftAt(s.slope, q, whole[std::size_t(q)], frac[std::size_t(q)]);
  }
};

// One step q of a band, with nq, f = shiftAt(slope, q). Cross coordinate r is at index r − base of hq (the
// samples), shadow and visibility (the band's texels); hq must hold every r in [max(0, r0), min(R − 1, r0 +
// slots)], r0 = kbBegin − 1 + ⌊t·q⌋.
template <bool kHard, bool kSoft>
KRAJINA_VECTOR_CLONES void bandStep(Band<Limbs<kHard, kSoft>::kCount>& band, int R, double slope, int nq,
                                    float f, const float* __restrict hq, float* __restrict shadow,
                                    float* __restrict visibility, int base) {
  constexpr int K = Limbs<kHard, kSoft>::kCount;
  const int slots = band.slots;
  const int r0 = band.kbBegin - 1 + nq;  // the sample just before slot 0's line
  float* L[K];
  float* C[K];
  float D[K];
  for (int e = 0; e < K; ++e) L[e] = band.L[e], C[e] = band.C[e], D[e] = band.drop[e];

  // Advance every line of the band that is inside the grid at this step.
  const auto update = [&](int m, float hl) {
    for (int e = 0; e < K; ++e) {
      // A line entering the grid has nothing upstream; give it the clearance of flat ground (−Δ·tan e) rather
      // than −∞, so that interpolating with its neighbour stays meaningful.
      const float u = (L[e][m] == kNoTerrain ? hl : L[e][m]) - D[e];
      C[e][m] = u - hl;
      L[e][m] = std::max(hl, u);
    }
  };
  const int m_lo = std::max(0, -r0);
  const int m_hi = std::min(slots - 1, R - 2 - r0);  // the line lies between samples r0 + m and r0 + m + 1
  const float* __restrict h0 = hq + (r0 - base);     // h0[m] is sample r0 + m
  KRAJINA_IVDEP
  for (int m = m_lo; m <= m_hi; ++m) update(m, h0[m] + f * (h0[m + 1] - h0[m]));
  if (f == 0.0f) {  // a line exactly on the last sample
    const int m = R - 1 - r0;
    if (m >= 0 && m < slots) update(m, h0[m]);
  }

  // Texels r owned by the band: between line A (slot r − r0 − 1, weight f) and line B (slot r − r0, 1 − f).
  const int r_lo = std::max(0, band.kbBegin + nq);
  const int r_hi = std::min(R - 1, band.kbEnd - 1 + nq);
  const float wa = f, wb = 1.0f - f;
  const int i_lo = std::max(r_lo, 1), i_hi = std::min(r_hi, R - 2);
  KRAJINA_IVDEP
  for (int r = i_lo; r <= i_hi; ++r) {
    const int mb = r - r0;
    float c[K];
    for (int e = 0; e < K; ++e) c[e] = wa * C[e][mb - 1] + wb * C[e][mb];
    emit<kHard, kSoft>(c, hq[r - base], shadow, visibility, r - base);
  }
  // The border texels. On the edge the lines enter through (r = 0 for t > 0, r = R − 1 for t < 0) a texel's
  // way to the sun leaves the grid at once: it is lit, exactly. On the other edges one of its lines is off
  // the grid; take the other one.
  if (r_lo == 0 && r_hi >= 0) {
    float c[K];
    for (int e = 0; e < K; ++e) c[e] = slope > 0.0 ? kNoTerrain : C[e][-r0];  // line B, at 0 + f
    emit<kHard, kSoft>(c, hq[-base], shadow, visibility, -base);
  }
  if (r_hi == R - 1 && r_lo <= r_hi) {
    const int m = f > 0.0f ? R - 2 - r0 : R - 1 - r0;  // A at R − 2 + f, or B exactly on R − 1
    float c[K];
    for (int e = 0; e < K; ++e) c[e] = slope < 0.0 ? kNoTerrain : C[e][m];
    emit<kHard, kSoft>(c, hq[R - 1 - base], shadow, visibility, R - 1 - base);
  }
}

// A band whose cross coordinate is contiguous in memory (z-dominant light: r is the column): straight from
// the heightfield's rows to the outputs' rows.
template <bool kHard, bool kSoft>
void sweepContiguous(const Sweep& s, const Shifts& shifts, const float* heights, const Outputs& out,
                     Band<Limbs<kHard, kSoft>::kCount>& band) {
  // The band's part of each row: its lines' samples and texels lie within [kbBegin − 1 + ⌊t·q⌋, + slots].
  const int reach = band.slots + 2;
  for (int q = 0; q < s.steps; ++q) {
    const std::ptrdiff_t step_off = s.origin + std::ptrdiff_t(q) * s.stepStride;
    // The next step's row segments: the hardware prefetcher stops at every 4 KB page, and a 4097-sample row
    // is four pages.
    if (q + 1 < s.steps) {
      const int n = shifts.whole[std::size_t(q + 1)];
      const int lo = std::clamp(band.kbBegin - 1 + n, 0, s.cross - 1);
      const int hi = std::clamp(band.kbBegin - 1 + n + reach, 0, s.cross - 1);
      const std::ptrdiff_t next = step_off + s.stepStride;
      for (int r = lo; r <= hi; r += 16) {
        __builtin_prefetch(heights + next + r, 0, 3);
        if constexpr (kHard) __builtin_prefetch(out.shadowHeight + next + r, 1, 3);
        if constexpr (kSoft) __builtin_prefetch(out.visibility + next + r, 1, 3);
      }
    }
    bandStep<kHard, kSoft>(band, s.cross, s.slope, shifts.whole[std::size_t(q)], shifts.frac[std::size_t(q)],
                           heights + step_off, kHard ? out.shadowHeight + step_off : nullptr,
                           kSoft ? out.visibility + step_off : nullptr, 0);
  }
}

// [8×8 transposes] for the x-dominant sweep. GCC/clang vector extensions: in the AVX clones a transpose is 24
// shuffles, in the baseline one twice as many SSE ones.
using V8 = float __attribute__((vector_size(32)));

inline __attribute__((always_inline)) void transpose8(V8* a) {
  V8 t[8], u[8];
  for (int i = 0; i < 8; i += 2) {
    t[i] = __builtin_shufflevector(a[i], a[i + 1], 0, 8, 1, 9, 4, 12, 5, 13);
    t[i + 1] = __builtin_shufflevector(a[i], a[i + 1], 2, 10, 3, 11, 6, 14, 7, 15);
  }
  for (int i = 0; i < 8; i += 4) {
    u[i] = __builtin_shufflevector(t[i], t[i + 2], 0, 1, 8, 9, 4, 5, 12, 13);
    u[i + 1] = __builtin_shufflevector(t[i], t[i + 2], 2, 3, 10, 11, 6, 7, 14, 15);
    u[i + 2] = __builtin_shufflevector(t[i + 1], t[i + 3], 0, 1, 8, 9, 4, 5, 12, 13);
    u[i + 3] = __builtin_shufflevector(t[i + 1], t[i + 3], 2, 3, 10, 11, 6, 7, 14, 15);
  }
  for (int i = 0; i < 4; ++i) {
    a[i] = __builtin_shufflevector(u[i], u[i + 4], 0, 1, 2, 3, 8, 9, 10, 11);
    a[i + 4] = __builtin_shufflevector(u[i], u[i + 4], 4, 5, 6, 7, 12, 13, 14, 15);
  }
}

// A tile: steps [q0, q1) × cross [rMin, rMax] of a map, stored column-major (one step after the other).
struct Tile {
  int q0, q1, rMin, rMax, pitch;
  std::size_t at(int q, int r) const {
    return std::size_t(q - q0) * std::size_t(pitch) + std::size_t(r - rMin);
  }
};

// Map element of (q, r): origin + q·ss + r·cs. Eight steps q..q+7 start, in ascending addresses, at step
// `first` and go the other way when ss < 0.
inline int firstStep(int q, std::ptrdiff_t ss) {
  return ss > 0 ? q : q + 7;
}
inline int stepAt(int q, int j, std::ptrdiff_t ss) {
  return ss > 0 ? q + j : q + 7 - j;
}

// dst[j · dstride + i] = src[i · sstride + j] for i, j < 8: one 8×8 block, transposed.
inline __attribute__((always_inline)) void transposeBlock(const float* __restrict src, std::ptrdiff_t sstride,
                                                          float* __restrict dst, std::ptrdiff_t dstride) {
  V8 a[8];
  for (int i = 0; i < 8; ++i) std::memcpy(&a[i], src + i * sstride, sizeof(V8));
  transpose8(a);
  for (int j = 0; j < 8; ++j) std::memcpy(dst + j * dstride, &a[j], sizeof(V8));
}

// tile(q, r) = map(q, r) over the whole tile. Steps are one element apart (ss = ±1): column c of the tile in
// ascending addresses is step q_lo + c·ss, at map + c in each row and at tile + c·(±pitch). The last block of
// a run of rows or columns overlaps the one before it rather than being partial (the overlap is copied twice,
// to the same values).
KRAJINA_VECTOR_CLONES void gatherTile(const float* __restrict map, std::ptrdiff_t origin, std::ptrdiff_t ss,
                                      std::ptrdiff_t cs, const Tile& t, float* __restrict tile) {
  assert(ss == 1 || ss == -1);
  const int q_lo = ss > 0 ? t.q0 : t.q1 - 1;  // the step at the lowest address
  const float* const src = map + origin + std::ptrdiff_t(q_lo) * ss + std::ptrdiff_t(t.rMin) * cs;
  float* const dst = tile + std::ptrdiff_t(q_lo - t.q0) * t.pitch;
  const std::ptrdiff_t stride = ss > 0 ? t.pitch : -std::ptrdiff_t(t.pitch);
  const int cols = t.q1 - t.q0, rows = t.rMax - t.rMin + 1;
  if (rows < 8 || cols < 8) {
    for (int i = 0; i < rows; ++i)
      for (int c = 0; c < cols; ++c) dst[c * stride + i] = src[i * cs + c];
    return;
  }
  for (int i0 = 0;; i0 += 8) {
    const int i = std::min(i0, rows - 8);
    for (int c0 = 0;; c0 += 8) {
      const int c = std::min(c0, cols - 8);
      transposeBlock(src + i * cs + c, cs, dst + c * stride + i, stride);
      if (c == cols - 8) break;
    }
    if (i == rows - 8) break;
  }
}

// map(q, r) = tile(q, r) where the band owns (q, r): kbBegin <= r − shift[q − q0] < kbEnd. Blocks of 8×8 are
// transposed whole; a row of a block is stored whole when the band owns both its ends (⌊t·q⌋ is monotonic, so
// then all of it), else element by element.
KRAJINA_VECTOR_CLONES void scatterTile(const float* __restrict tile, const Tile& t, const int* shift,
                                       int kb_begin, int kb_end, float* __restrict map, std::ptrdiff_t origin,
                                       std::ptrdiff_t ss, std::ptrdiff_t cs) {
  const auto owned = [&](int q, int r) {
    const int kb = r - shift[q - t.q0];
    return kb >= kb_begin && kb < kb_end;
  };
  const auto one = [&](int q, int r) {
    if (owned(q, r)) map[origin + q * ss + std::ptrdiff_t(r) * cs] = tile[t.at(q, r)];
  };
  const int rows = t.rMax - t.rMin + 1;
  if (rows < 8) {
    for (int r = t.rMin; r <= t.rMax; ++r)
      for (int q = t.q0; q < t.q1; ++q) one(q, r);
    return;
  }
  for (int rb = t.rMin;; rb += 8) {
    const int r = std::min(rb, t.rMax - 7);
    int q = t.q0;
    for (; q + 8 <= t.q1; q += 8) {
      const int qa = firstStep(q, ss),
                qz = ss > 0 ? q + 7 : q;  // the steps at the lowest and highest address
      V8 a[8];
      for (int j = 0; j < 8; ++j) std::memcpy(&a[j], tile + t.at(stepAt(q, j, ss), r), sizeof(V8));
      transpose8(a);  // a[i]: row r + i at the 8 steps, in ascending addresses
      float* dst = map + origin + std::ptrdiff_t(qa) * ss + std::ptrdiff_t(r) * cs;
      for (int i = 0; i < 8; ++i) {
        float* row = dst + std::ptrdiff_t(i) * cs;
        if (owned(qa, r + i) && owned(qz, r + i)) {
          std::memcpy(row, &a[i], sizeof(V8));
        } else {
          for (int j = 0; j < 8; ++j)
            if (owned(stepAt(q, j, ss), r + i)) row[j] = a[i][j];
        }
      }
    }
    for (; q < t.q1; ++q)
      for (int i = 0; i < 8; ++i) one(q, r + i);
    if (r == t.rMax - 7) break;
  }
}

// The tile of a band's steps [q0, q1): every row that one of its lines samples there (rMin > rMax when the
// band is off the grid in these columns).
template <int K>
Tile bandTile(const Band<K>& band, const Shifts& shifts, int R, int q0, int q1) {
  const int n0 = shifts.whole[std::size_t(q0)], n1 = shifts.whole[std::size_t(q1 - 1)];
  Tile t{q0, q1, std::max(0, band.kbBegin - 1 + std::min(n0, n1)),
         std::min(R - 1, band.kbBegin - 1 + std::max(n0, n1) + band.slots), 0};
  t.pitch = t.rMax - t.rMin + 1;
  return t;
}

// A band whose cross coordinate is the row (x-dominant light): a step reads one sample from each of the
// band's rows, so the band works on tiles of kTileSteps columns copied into column-major scratch (8×8
// transposes), runs the same vector loops on them, and copies its texels back.
template <bool kHard, bool kSoft>
void sweepTransposed(const Sweep& s, const Shifts& shifts, const float* heights, const Outputs& out,
                     Band<Limbs<kHard, kSoft>::kCount>& band) {
  constexpr int kTileSteps = 32;
  const int R = s.cross;
  const std::ptrdiff_t ss = s.stepStride, cs = s.crossStride;
  std::vector<float> tile_h, tile_s, tile_v;
  for (int q0 = 0; q0 < s.steps; q0 += kTileSteps) {
    const int q1 = std::min(s.steps, q0 + kTileSteps);
    const Tile t = bandTile(band, shifts, R, q0, q1);
    if (t.rMin > t.rMax) continue;  // the whole band is off the grid in these columns
    const std::size_t size = std::size_t(t.pitch) * std::size_t(q1 - q0);
    tile_h.resize(size);
    if (kHard) tile_s.resize(size);
    if (kSoft) tile_v.resize(size);
    gatherTile(heights, s.origin, ss, cs, t, tile_h.data());
    // The next tile's rows, into L2: a row is visited 128 bytes at a time, too little for the hardware
    // prefetcher to see a stream, and this tile's work hides the latency. Spread over the tile's steps, a few
    // rows each, so as not to flood the miss queues; exactly the rows the next tile gathers (a looser range
    // cost 8–11 % at 4097²). (Not into L1: at widths of 2^n + 1 one column of every row falls into the same
    // few L1 sets.)
    const Tile next = q1 < s.steps ? bandTile(band, shifts, R, q1, std::min(s.steps, q1 + kTileSteps))
                                   : Tile{q1, q1, 0, -1, 0};
    const int next_cols = next.q1 - next.q0;
    const int rows_per_step = std::max(0, (next.pitch + kTileSteps - 1) / kTileSteps);
    const int* shift = shifts.whole.data() + q0;  // of step q at [q − q0]
    const float* frac = shifts.frac.data() + q0;
    for (int q = q0; q < q1; ++q) {
      const int r_begin = next.rMin + (q - q0) * rows_per_step;
      const int r_end = std::min(next.rMax, r_begin + rows_per_step - 1);
      for (int r = r_begin; r <= r_end; ++r) {
        const std::ptrdiff_t e = s.origin + std::ptrdiff_t(next.q0) * ss + std::ptrdiff_t(r) * cs;
        for (const int k : {0, std::min(16, next_cols - 1), next_cols - 1}) {  // 128 bytes span 3 lines
          __builtin_prefetch(heights + e + k * ss, 0, 2);
          if constexpr (kHard) __builtin_prefetch(out.shadowHeight + e + k * ss, 1, 2);
          if constexpr (kSoft) __builtin_prefetch(out.visibility + e + k * ss, 1, 2);
        }
      }
      const std::size_t col = t.at(q, t.rMin);
      bandStep<kHard, kSoft>(band, R, s.slope, shift[q - q0], frac[q - q0], tile_h.data() + col,
                             kHard ? tile_s.data() + col : nullptr, kSoft ? tile_v.data() + col : nullptr,
                             t.rMin);
    }
    if constexpr (kHard)
      scatterTile(tile_s.data(), t, shift, band.kbBegin, band.kbEnd, out.shadowHeight, s.origin, ss, cs);
    if constexpr (kSoft)
      scatterTile(tile_v.data(), t, shift, band.kbBegin, band.kbEnd, out.visibility, s.origin, ss, cs);
  }
}

template <bool kHard, bool kSoft>
void runSweep(const Heightfield& field, const Sweep& s, const float* drops, int threads, const Outputs& out) {
  const Shifts shifts(s);
  const int n_end = shifts.whole.back();  // ⌊t·q⌋ is monotonic: its extremes are at the ends
  const int nq_min = std::min(0, n_end);
  const int nq_max = std::max(0, n_end);
  const int kb_first = -nq_max;
  const int kb_count = (s.cross - 1 - nq_min) - kb_first + 1;
  const bool contiguous = s.crossStride == 1;
  // Contiguous bands: one per thread. Each band walks every row of the maps, so more bands would mean more
  // passes over memory (and, at 4097², more TLB misses: a 67 MB map is 16 K pages); a band's state is 2·K
  // floats per line (K elevations), 98 KB for 4097 lines and three elevations, within L2. Transposed bands
  // are 128 to 256 lines, so that a tile (up to 256 + 2 + 32 rows × 32 columns per map, 37 KB) stays in L2;
  // the longer bands pay less in per-step and per-tile overheads and re-read border rows, and are taken
  // while there are still four bands per thread.
  const int band_lines = contiguous ? std::max(256, (kb_count + threads - 1) / threads)
                                    : std::clamp(kb_count / (4 * threads), 128, 256);
  const int bands = (kb_count + band_lines - 1) / band_lines;
  const float* heights = field.heights().data();
  bake::parallelItems(bands, threads, [&](int b) {
    const int begin = kb_first + b * band_lines;
    Band<Limbs<kHard, kSoft>::kCount> band(begin, std::min(kb_first + kb_count, begin + band_lines), drops);
    if (contiguous)
      sweepContiguous<kHard, kSoft>(s, shifts, heights, out, band);
    else
      sweepTransposed<kHard, kSoft>(s, shifts, heights, out, band);
  });
}

// ---------------------------------------------------------------------------------------------------------------
// [SECTION] Thesis march

template <bool kHard, bool kSoft>
void runMarch(const Heightfield& field, double azimuth_deg, const double* tans,
              const ShadowMarchParams& march, int threads, const Outputs& out) {
  using Li = Limbs<kHard, kSoft>;
  constexpr int K = Li::kCount;
  const int w = field.width(), h = field.height();
  const float* heights = field.heights().data();
  const double az = azimuth_deg * (std::numbers::pi / 180.0);
  // Towards the sun, texels per sample; an axis-aligned sun must not drift off the border row by cos(90°) =
  // 6e-17.
  const auto snap = [](double v) {
    return std::abs(v) < 1e-12 ? 0.0 : v;
  };
  const float dx = float(snap(std::sin(az))) * march.step_texels;
  const float dz = float(snap(-std::cos(az))) * march.step_texels;
  float drop[K];  // per sample, metres
  for (int e = 0; e < K; ++e) drop[e] = float(double(march.step_texels) * field.spacing() * tans[e]);
  const float x_max = float(w - 1), z_max = float(h - 1);
  bake::parallelItems(h, threads, [&](int j) {
    for (int i = 0; i < w; ++i) {
      const std::ptrdiff_t off = std::ptrdiff_t(j) * w + i;
      const float h0 = heights[off];
      float u[K];
      for (int e = 0; e < K; ++e) u[e] = kNoTerrain;
      for (int k = 1; k <= march.samples; ++k) {
        const float x = float(i) + float(k) * dx, z = float(j) + float(k) * dz;
        if (!(x >= 0.0f && z >= 0.0f && x <= x_max && z <= z_max)) break;
        const int x0 = std::min(int(x), w - 2), z0 = std::min(int(z), h - 2);
        const float fx = x - float(x0), fz = z - float(z0);
        const float* p = heights + std::ptrdiff_t(z0) * w + x0;
        const float top = p[0] + fx * (p[1] - p[0]);
        const float bottom = p[w] + fx * (p[w + 1] - p[w]);
        const float hs = top + fz * (bottom - top);
        for (int e = 0; e < K; ++e) u[e] = std::max(u[e], hs - float(k) * drop[e]);
      }
      float c[K];
      for (int e = 0; e < K; ++e) c[e] = u[e] - h0;
      emit<kHard, kSoft>(c, h0, out.shadowHeight, out.visibility, off);
    }
  });
}

// ---------------------------------------------------------------------------------------------------------------
// [SECTION] Entry points

Status checkParams(const SunShadowParams& p) {
  if (!std::isfinite(p.sunAzimuth_deg))
    return Error{fmt::format("sun azimuth {}: not finite", p.sunAzimuth_deg)};
  if (!std::isfinite(p.sunElevation_deg) || p.sunElevation_deg > 90.0)
    return Error{fmt::format("sun elevation {}: expected a finite value <= 90 degrees", p.sunElevation_deg)};
  if (!std::isfinite(p.sunAngularRadius_deg) || p.sunAngularRadius_deg < 0.0 || p.sunAngularRadius_deg > 45.0)
    return Error{fmt::format("sun angular radius {}: expected 0..45 degrees", p.sunAngularRadius_deg)};
  return Ok{};
}

double tanDeg(double deg) {
  return std::tan(std::min(deg, 90.0) * (std::numbers::pi / 180.0));
}

// Fills the outputs of a set sun, then calls run(hard, soft, tans) for what is left; tans[] in Limbs order.
template <typename Run>
Status dispatch([[maybe_unused]] const Heightfield& field, const SunShadowParams& p, const SunShadowMaps& out,
                Run&& run) {
  assert(!field.empty());
  assert(out.shadowHeight_m.empty() || out.shadowHeight_m.size() == field.sampleCount());
  assert(out.sunVisibility.empty() || out.sunVisibility.size() == field.sampleCount());
  if (auto st = checkParams(p); !st) return st;
  const double e = p.sunElevation_deg, delta = p.sunAngularRadius_deg;
  bool hard = !out.shadowHeight_m.empty();
  bool soft = !out.sunVisibility.empty();
  if (hard && e <= 0.0) {
    std::fill(out.shadowHeight_m.begin(), out.shadowHeight_m.end(), std::numeric_limits<float>::infinity());
    hard = false;
  }
  if (soft && e + delta <= 0.0) {
    std::fill(out.sunVisibility.begin(), out.sunVisibility.end(), 0.0f);
    soft = false;
  }
  // The upper limb above the zenith would be a sun on the other side; 90° already lights every texel.
  const double tans[3] = {tanDeg(e), tanDeg(std::min(e + delta, 90.0)), tanDeg(std::max(e - delta, 0.0))};
  const Outputs o{out.shadowHeight_m.data(), out.sunVisibility.data()};
  if (hard && soft) run.template operator()<true, true>(tans, o);
  if (hard && !soft) run.template operator()<true, false>(tans, o);
  if (!hard && soft) run.template operator()<false, true>(tans + 1, o);
  return Ok{};
}

}  // namespace

Status computeSunShadows(const Heightfield& field, const SunShadowParams& params, const SunShadowMaps& out) {
  const int threads = bake::resolveThreads(params.threads, field.sampleCount());
  return dispatch(field, params, out, [&]<bool kHard, bool kSoft>(const double* tans, const Outputs& o) {
    const Sweep s = makeSweep(field, params.sunAzimuth_deg);
    float drops[3];
    for (int e = 0; e < Limbs<kHard, kSoft>::kCount; ++e) drops[e] = float(s.stepLength_m * tans[e]);
    runSweep<kHard, kSoft>(field, s, drops, threads, o);
  });
}

Status computeSunShadowsMarch(const Heightfield& field, const SunShadowParams& params,
                              const ShadowMarchParams& march, const SunShadowMaps& out) {
  if (march.samples < 1) return Error{fmt::format("shadow march: {} samples, expected >= 1", march.samples)};
  if (!std::isfinite(march.step_texels) || !(march.step_texels > 0.0f))
    return Error{fmt::format("shadow march: step {} texels, expected > 0", march.step_texels)};
  const int threads = bake::resolveThreads(params.threads, field.sampleCount());
  return dispatch(field, params, out, [&]<bool kHard, bool kSoft>(const double* tans, const Outputs& o) {
    runMarch<kHard, kSoft>(field, params.sunAzimuth_deg, tans, march, threads, o);
  });
}

}  // namespace krajina
