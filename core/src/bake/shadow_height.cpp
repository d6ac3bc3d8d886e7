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
// Memory traffic: when the cross coordinate is the row (a z-dominant light, north or south) a band reads and
// writes contiguous row segments and the loops vectorise; for an x-dominant light a band of 32 lines walks 33
// rows side by side, one sample each per step, which stays in L1 but is scalar.
// std::sqrt may set errno, which keeps GCC from vectorising the loops that call it; nothing here reads errno.
// (Better as -fno-math-errno on the target: see the note to the maintainers.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-math-errno")
#endif
#include "krajina/core/shadow_height.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "generator/parallel.h"

namespace krajina {
namespace {

constexpr float kNoTerrain =
    -1e30f;  // a line's running maximum before it enters the grid (finite: 0 · it = 0)

int resolveThreads(int threads) {
  return threads > 0 ? threads : std::max(1, int(std::thread::hardware_concurrency()));
}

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
  if (std::abs(wx) >= std::abs(wz)) {  // x-dominant: one step per column, lines across the rows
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

// Writes one texel from its clearances c[] (> 0: that far below the shadow volume).
template <bool kHard, bool kSoft>
inline void emit(const float* c, float h, std::ptrdiff_t off, const Outputs& out) {
  using Li = Limbs<kHard, kSoft>;
  if constexpr (kHard) out.shadowHeight[off] = h + std::max(c[0], 0.0f);
  if constexpr (kSoft) {
    const float top = c[Li::kTop], bottom = c[Li::kBottom];  // top <= bottom: the upper limb is easier to see
    // Visible fraction −top / (bottom − top): 1 when even the lower limb clears (bottom <= 0), 0 when the
    // upper limb is hidden too (top >= 0).
    const float ramp = std::min(std::max(-top / (bottom - top), 0.0f), 1.0f);
    out.visibility[off] = bottom <= 0.0f ? 1.0f : ramp;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// [SECTION] Exact sweep

// Lines whose "upper" line index lies in [kb_begin, kb_end): the band owns the texels r with
// r − ⌊t·q⌋ in that range. Slot m holds line kb_begin − 1 + m.
template <bool kContiguous, bool kHard, bool kSoft>
void sweepBand(const Sweep& s, const float* __restrict heights, const float* drops, int kb_begin, int kb_end,
               const Outputs& out) {
  using Li = Limbs<kHard, kSoft>;
  constexpr int K = Li::kCount;
  const int slots = kb_end - kb_begin + 1;
  const int R = s.cross;
  const std::ptrdiff_t cs = kContiguous ? 1 : s.crossStride;
  std::vector<float> scratch(std::size_t(2 * K * slots));
  float* L[K];
  float* C[K];
  float D[K];
  for (int e = 0; e < K; ++e) {
    L[e] = scratch.data() + std::size_t(e * slots);
    C[e] = scratch.data() + std::size_t((K + e) * slots);
    std::fill(L[e], L[e] + slots, kNoTerrain);
    std::fill(C[e], C[e] + slots, 0.0f);
    D[e] = drops[e];
  }
  for (int q = 0; q < s.steps; ++q) {
    const double tq = s.slope * double(q);
    const double floor_tq = std::floor(tq);
    const int nq = int(floor_tq);
    const float f = float(tq - floor_tq);
    const std::ptrdiff_t step_off = s.origin + std::ptrdiff_t(q) * s.stepStride;
    const float* __restrict hq = heights + step_off;
    const int r0 = kb_begin - 1 + nq;  // the sample just before slot 0's line

    // Advance every line of the band that is inside the grid at this step.
    const auto update = [&](int m, float hl) {
      for (int e = 0; e < K; ++e) {
        // A line entering the grid has nothing upstream; give it the clearance of flat ground (−Δ·tan e)
        // rather than −∞, so that interpolating with its neighbour stays meaningful.
        const float u = (L[e][m] == kNoTerrain ? hl : L[e][m]) - D[e];
        C[e][m] = u - hl;
        L[e][m] = std::max(hl, u);
      }
    };
    const int m_lo = std::max(0, -r0);
    const int m_hi = std::min(slots - 1, R - 2 - r0);  // the line lies between samples r0 + m and r0 + m + 1
    for (int m = m_lo; m <= m_hi; ++m) {
      const float a = hq[std::ptrdiff_t(r0 + m) * cs];
      const float b = hq[std::ptrdiff_t(r0 + m + 1) * cs];
      update(m, a + f * (b - a));
    }
    if (f == 0.0f) {  // a line exactly on the last sample
      const int m = R - 1 - r0;
      if (m >= 0 && m < slots) update(m, hq[std::ptrdiff_t(R - 1) * cs]);
    }

    // Texels r owned by the band: between line A (slot r − r0 − 1, weight f) and line B (slot r − r0, 1 − f).
    const int r_lo = std::max(0, kb_begin + nq);
    const int r_hi = std::min(R - 1, kb_end - 1 + nq);
    const float wa = f, wb = 1.0f - f;
    const int i_lo = std::max(r_lo, 1), i_hi = std::min(r_hi, R - 2);
    for (int r = i_lo; r <= i_hi; ++r) {
      const int mb = r - r0;
      float c[K];
      for (int e = 0; e < K; ++e) c[e] = wa * C[e][mb - 1] + wb * C[e][mb];
      const std::ptrdiff_t off = step_off + std::ptrdiff_t(r) * cs;
      emit<kHard, kSoft>(c, heights[off], off, out);
    }
    // The border texels. On the edge the lines enter through (r = 0 for t > 0, r = R − 1 for t < 0) a texel's
    // way to the sun leaves the grid at once: it is lit, exactly. On the other edges one of its lines is off
    // the grid; take the other one.
    float lit[K];
    for (int e = 0; e < K; ++e) lit[e] = kNoTerrain;
    if (r_lo == 0 && r_hi >= 0) {
      const int mb = -r0;  // line B is at 0 + f, inside
      float c[K];
      for (int e = 0; e < K; ++e) c[e] = s.slope > 0.0 ? lit[e] : C[e][mb];
      emit<kHard, kSoft>(c, heights[step_off], step_off, out);
    }
    if (r_hi == R - 1 && r_lo <= r_hi) {
      const int m = f > 0.0f ? R - 2 - r0 : R - 1 - r0;  // A at R − 2 + f, or B exactly on R − 1
      float c[K];
      for (int e = 0; e < K; ++e) c[e] = s.slope < 0.0 ? lit[e] : C[e][m];
      const std::ptrdiff_t off = step_off + std::ptrdiff_t(R - 1) * cs;
      emit<kHard, kSoft>(c, heights[off], off, out);
    }
  }
}

template <bool kHard, bool kSoft>
void runSweep(const Heightfield& field, const Sweep& s, const float* drops, int threads, const Outputs& out) {
  const double t_end = s.slope * double(s.steps - 1);
  const int nq_min = std::min(0, int(std::floor(t_end)));
  const int nq_max = std::max(0, int(std::floor(t_end)));
  const int kb_first = -nq_max;
  const int kb_count = (s.cross - 1 - nq_min) - kb_first + 1;
  const bool contiguous = s.crossStride == 1;
  // Contiguous bands are long (vector loops); strided bands are 32 lines, 33 sample streams that stay in L1.
  const int band = contiguous ? std::clamp(kb_count / (4 * threads), 256, 4096) : 32;
  const int bands = (kb_count + band - 1) / band;
  const float* heights = field.heights().data();
  generator::parallelFor(bands, threads, [&](int b) {
    const int begin = kb_first + b * band;
    const int end = std::min(kb_first + kb_count, begin + band);
    if (contiguous)
      sweepBand<true, kHard, kSoft>(s, heights, drops, begin, end, out);
    else
      sweepBand<false, kHard, kSoft>(s, heights, drops, begin, end, out);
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
  generator::parallelFor(h, threads, [&](int j) {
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
      emit<kHard, kSoft>(c, h0, off, out);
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
  const int threads = resolveThreads(params.threads);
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
  const int threads = resolveThreads(params.threads);
  return dispatch(field, params, out, [&]<bool kHard, bool kSoft>(const double* tans, const Outputs& o) {
    runMarch<kHard, kSoft>(field, params.sunAzimuth_deg, tans, march, threads, o);
  });
}

}  // namespace krajina
