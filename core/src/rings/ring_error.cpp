// How far the rings stray from the heightmap, and ring extents from a screen-space error τ. The thesis's
// method is distance-only with hand-picked extents; here the extents follow from the error each level can
// show where it can first appear, in the spirit of de Boer's D_n = δ·C (thesis eq. 1–4) but with the whole
// map's δ, since the rings travel everywhere.
//
// Sections:
//   [error profile]   δ_k and ε_k, bottom-up over the nested cells
//   [layout from τ]   extents, bands, the level count with fewest triangles
//   [bound]           the error a layout can show for a projection
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "krajina/core/rings.h"

namespace krajina {
namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ---- [error profile] ----

RingErrorProfile analyseRingErrors(const Heightfield& field, int max_level) {
  const auto t0 = std::chrono::steady_clock::now();
  RingErrorProfile p;
  p.levelError_m.assign(std::size_t(max_level) + 1, 0.0f);
  p.morphDelta_m.assign(std::size_t(max_level) + 1, 0.0f);
  const int cells_x = field.width() - 1, cells_z = field.height() - 1;
  const int last_x = cells_x, last_z = cells_z;
  // Signed bounds on (heightmap − level surface) per cell of the previous level; level 0 is exact (empty =
  // 0).
  std::vector<float> prev_hi, prev_lo, hi, lo;
  int prev_nx = cells_x, prev_nz = cells_z;
  for (int k = 1; k <= max_level; ++k) {
    const int s = 1 << k, h = s / 2;
    const int nx = (cells_x + s - 1) / s, nz = (cells_z + s - 1) / s;
    hi.assign(std::size_t(nx) * nz, 0.0f);
    lo.assign(std::size_t(nx) * nz, 0.0f);
    float delta = 0.0f, eps = 0.0f;
    for (int cj = 0; cj < nz; ++cj)
      for (int ci = 0; ci < nx; ++ci) {
        // The nine level-(k−1) lattice points of the cell (clamped to the terrain); the corners are level-k
        // vertices and never move, the others move by their height minus the coarse edge's or diagonal's
        // midpoint (the GPU formula's h0 − h1).
        float v[3][3];
        for (int b = 0; b < 3; ++b) {
          const int z = std::min(cj * s + b * h, last_z);
          for (int a = 0; a < 3; ++a) v[b][a] = field.at(std::min(ci * s + a * h, last_x), z);
        }
        const bool even = ((ci + cj) & 1) == 0;
        float e[3][3] = {};
        e[0][1] = v[0][1] - 0.5f * (v[0][0] + v[0][2]);
        e[1][0] = v[1][0] - 0.5f * (v[0][0] + v[2][0]);
        e[1][2] = v[1][2] - 0.5f * (v[0][2] + v[2][2]);
        e[2][1] = v[2][1] - 0.5f * (v[2][0] + v[2][2]);
        e[1][1] = v[1][1] - 0.5f * (even ? v[0][0] + v[2][2] : v[0][2] + v[2][0]);
        eps = std::max({eps, std::abs(e[0][1]), std::abs(e[1][0]), std::abs(e[1][2]), std::abs(e[2][1]),
                        std::abs(e[1][1])});
        float c_hi = -std::numeric_limits<float>::infinity(), c_lo = std::numeric_limits<float>::infinity();
        for (int b = 0; b < 2; ++b)
          for (int a = 0; a < 2; ++a) {
            const int si = 2 * ci + a, sj = 2 * cj + b;
            if (si >= prev_nx || sj >= prev_nz) continue;  // beyond the terrain: no samples
            const float e_hi = std::max({e[b][a], e[b][a + 1], e[b + 1][a], e[b + 1][a + 1]});
            const float e_lo = std::min({e[b][a], e[b][a + 1], e[b + 1][a], e[b + 1][a + 1]});
            const std::size_t sub = std::size_t(sj) * prev_nx + si;
            c_hi = std::max(c_hi, (prev_hi.empty() ? 0.0f : prev_hi[sub]) + e_hi);
            c_lo = std::min(c_lo, (prev_lo.empty() ? 0.0f : prev_lo[sub]) + e_lo);
          }
        hi[std::size_t(cj) * nx + ci] = c_hi;
        lo[std::size_t(cj) * nx + ci] = c_lo;
        delta = std::max({delta, c_hi, -c_lo});
      }
    p.levelError_m[std::size_t(k)] = delta;
    p.morphDelta_m[std::size_t(k)] = eps;
    prev_hi.swap(hi), prev_lo.swap(lo);
    prev_nx = nx, prev_nz = nz;
  }
  p.ms = msSince(t0);
  return p;
}

float projectionScalePx(const View& view) {
  return float(view.viewportHeight_px) / (2.0f * std::tan(0.5f * view.fovY_rad));
}

// ---- [layout from τ] ----

RingLayout ringLayoutForError(const RingErrorProfile& profile, const Heightfield& field, float error_px,
                              float projection_scale_px) {
  const int extent = std::max(field.width(), field.height()) - 1;
  const double spacing = field.spacing();
  // The Chebyshev distance (samples) from which an error of err_m metres shows ≤ τ pixels.
  auto distance = [&](double err_m) {
    return err_m * projection_scale_px / (double(error_px) * spacing);
  };
  auto round_up = [](double v, int m) {
    return int(std::ceil(std::max(v, 0.0) / m - 1e-9)) * m;
  };
  auto delta = [&](int k) {
    return double(profile.levelError_m[std::size_t(k)]);
  };
  auto eps = [&](int k) {
    return double(profile.morphDelta_m[std::size_t(k)]);
  };

  RingLayout best;
  const int max_levels = int(profile.levelError_m.size());
  for (int levels = 1; levels <= max_levels; ++levels) {
    RingLayout layout;
    layout.popFree = true;
    const double half = 0.5 * double(1 << (levels - 1));  // how far the camera can be from the snapped centre
    int prev = 0;
    for (int k = 0; k < levels; ++k) {
      RingLevel l;
      l.step_samples = 1 << k;
      if (k + 1 < levels) {
        const int next_step = 2 * l.step_samples;
        // The band starts where no jump reaches back to the inner edge and the morphing surface's error
        // (δ_k + ε_{k+1}) is small enough; it is at least two coarser steps wide and ends where a jump can
        // reach the outer edge; level k+1 starts a_k − S/2 away, where its own δ must be small enough.
        const double start = std::max(k == 0 ? 0.0 : prev + half, distance(delta(k) + eps(k + 1)));
        const double a = std::max(
            {distance(delta(k + 1)) + half, start + 2.0 * next_step + half, double(prev + next_step)});
        l.extent_samples = round_up(a, next_step);
        l.morphStart_samples = float(start);
        l.morphEnd_samples = float(l.extent_samples - half);
      } else {
        // The coarsest level reaches across the terrain from anywhere on it.
        l.extent_samples = round_up(std::max(extent + half, double(prev + l.step_samples)), l.step_samples);
      }
      prev = l.extent_samples;
      layout.levels.push_back(l);
    }
    if (best.levels.empty() || layout.triangles() < best.triangles()) best = std::move(layout);
  }
  return best;
}

RingLayout ringLayoutForTriangles(const RingErrorProfile& profile, const Heightfield& field,
                                  std::uint64_t triangles, float projection_scale_px, float* error_px) {
  // Triangles fall as τ grows (every extent does): bisect log τ between a sub-pixel and an absurd error.
  double lo = std::log(1e-3), hi = std::log(1e6);
  RingLayout best = ringLayoutForError(profile, field, float(std::exp(hi)), projection_scale_px);
  double best_tau = std::exp(hi);
  for (int it = 0; it < 48 && best.triangles() <= triangles; ++it) {
    const double mid = 0.5 * (lo + hi);
    RingLayout layout = ringLayoutForError(profile, field, float(std::exp(mid)), projection_scale_px);
    if (layout.triangles() <= triangles)
      hi = mid, best = std::move(layout), best_tau = std::exp(mid);
    else
      lo = mid;
  }
  if (error_px) *error_px = float(best_tau);
  return best;
}

// ---- [bound] ----

float ringErrorBoundPx(const RingLayout& layout, const RingErrorProfile& profile, float spacing_m,
                       float projection_scale_px) {
  const double half = 0.5 * layout.snapStep_samples();
  double bound = 0.0;
  auto add = [&](double err_m, double d_samples) {
    if (err_m <= 0.0) return;
    bound = std::max(bound, d_samples <= 0.0 ? std::numeric_limits<double>::infinity()
                                             : err_m * projection_scale_px / (d_samples * spacing_m));
  };
  const auto n = layout.levels.size();
  for (std::size_t k = 0; k < n; ++k) {
    const RingLevel& l = layout.levels[k];
    const double delta = k < profile.levelError_m.size() ? profile.levelError_m[k] : 0.0;
    if (k > 0) add(delta, layout.levels[k - 1].extent_samples - half);
    if (l.morphEnd_samples > l.morphStart_samples && k + 1 < profile.morphDelta_m.size())
      add(delta + profile.morphDelta_m[k + 1], l.morphStart_samples);
  }
  return float(bound);
}

}  // namespace krajina
