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
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "krajina/core/rings.h"

namespace krajina {
namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ---- [error profile] ----

RingErrorProfile analyseRingErrors(const Heightfield& field, int max_level, int block_samples) {
  const auto t0 = std::chrono::steady_clock::now();
  RingErrorProfile p;
  p.levelError_m.assign(std::size_t(max_level) + 1, 0.0f);
  p.morphDelta_m.assign(std::size_t(max_level) + 1, 0.0f);
  const int cells_x = field.width() - 1, cells_z = field.height() - 1;
  const int last_x = cells_x, last_z = cells_z;
  int bs = block_samples;
  if (bs <= 0) {
    bs = 64;
    while ((std::max(field.width(), field.height()) + bs - 1) / bs > 64) bs *= 2;
  }
  p.blockSamples = bs;
  p.blocksX = (field.width() + bs - 1) / bs;
  p.blocksZ = (field.height() + bs - 1) / bs;
  const std::size_t blocks = std::size_t(p.blocksX) * std::size_t(p.blocksZ);
  p.blockError_m.assign(std::size_t(max_level) + 1, std::vector<float>(blocks, 0.0f));
  p.blockMorph_m.assign(std::size_t(max_level) + 1, std::vector<float>(blocks, 0.0f));
  p.blockMinH_m.assign(blocks, std::numeric_limits<float>::infinity());
  p.blockMaxH_m.assign(blocks, -std::numeric_limits<float>::infinity());
  for (int z = 0; z <= last_z; ++z)
    for (int x = 0; x <= last_x; ++x) {
      const std::size_t b = std::size_t(z / bs) * std::size_t(p.blocksX) + std::size_t(x / bs);
      p.blockMinH_m[b] = std::min(p.blockMinH_m[b], field.at(x, z));
      p.blockMaxH_m[b] = std::max(p.blockMaxH_m[b], field.at(x, z));
    }
  // A closed cell [x0, x0 + s]² (clamped to the terrain) raises every block it touches.
  auto raise = [&](std::vector<float>& grid, int x0, int z0, int s, float value) {
    const int bx1 = std::min(x0 + s, last_x) / bs, bz1 = std::min(z0 + s, last_z) / bs;
    for (int bz = z0 / bs; bz <= bz1; ++bz)
      for (int bx = x0 / bs; bx <= bx1; ++bx) {
        float& g = grid[std::size_t(bz) * std::size_t(p.blocksX) + std::size_t(bx)];
        g = std::max(g, value);
      }
  };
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
        raise(p.blockMorph_m[std::size_t(k)], ci * s, cj * s, s,
              std::max({std::abs(e[0][1]), std::abs(e[1][0]), std::abs(e[1][2]), std::abs(e[2][1]),
                        std::abs(e[1][1])}));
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
        raise(p.blockError_m[std::size_t(k)], ci * s, cj * s, s, std::max(c_hi, -c_lo));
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
  // The Chebyshev distance (samples) from which an error of err_m metres shows ≤ τ pixels.
  auto distance = [&](double err_m) {
    return err_m * projection_scale_px / (double(error_px) * field.spacing());
  };
  RingViewReach reach;
  const std::size_t n = profile.levelError_m.size();
  reach.appear_samples.assign(n, 0.0);
  reach.morph_samples.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    reach.appear_samples[k] = k == 0 ? 0.0 : distance(profile.levelError_m[k]);
    if (k + 1 < n) reach.morph_samples[k] = distance(profile.levelError_m[k] + profile.morphDelta_m[k + 1]);
  }
  return ringLayoutForReach(reach, field);
}

RingLayout ringLayoutForReach(const RingViewReach& reach, const Heightfield& field) {
  const int extent = std::max(field.width(), field.height()) - 1;
  auto round_up = [](double v, int m) {
    return int(std::ceil(std::max(v, 0.0) / m - 1e-9)) * m;
  };
  RingLayout best;
  const int max_levels = int(reach.appear_samples.size());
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
        const double start = std::max(k == 0 ? 0.0 : prev + half, reach.morph_samples[std::size_t(k)]);
        const double a = std::max({reach.appear_samples[std::size_t(k) + 1] + half,
                                   start + 2.0 * next_step + half, double(prev + next_step)});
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

// ---- [per view] ----

namespace {

// What the region bounds need of a view, once per view (ring_error.h's per-view section has the formula).
struct ViewGeometry {
  glm::dvec3 eye;
  glm::dvec3 w_dir;  // clip w = w_dir · (p − eye) + w0
  double w0 = 0.0;
  double g_px = 0.0;     // G
  double w_slope = 0.0;  // |VP₁₃|: how much the clip w of a point moves per metre it moves up
  double cos_theta = 1.0;
  double spacing = 1.0;
};

ViewGeometry viewGeometry(const View& view, double spacing) {
  ViewGeometry g;
  const glm::mat4& m = view.viewProjectionRelative;
  g.eye = view.position_m;
  g.w_dir = glm::dvec3(m[0][3], m[1][3], m[2][3]);
  g.w0 = m[3][3];
  g.g_px = 0.5 * double(view.viewportHeight_px) * (std::abs(double(m[1][1])) + std::abs(double(m[1][3])));
  g.w_slope = std::abs(double(m[1][3]));
  const double ty = std::tan(0.5 * double(view.fovY_rad));
  const double tx = ty * double(view.viewportWidth_px) / double(std::max(view.viewportHeight_px, 1));
  g.cos_theta = 1.0 / std::sqrt(1.0 + tx * tx + ty * ty);
  g.spacing = spacing;
  return g;
}

// One block's box in metres (world x, z over its samples, its height range) and where the camera is.
struct BlockBox {
  double x0, x1, z0, z1, y0, y1;
  double cheb_min_m, cheb_max_m;  // Chebyshev distance from the camera to the nearest / farthest point
};

double minW(const ViewGeometry& g, double x0, double x1, double y0, double y1, double z0, double z1) {
  const glm::dvec3 c(0.5 * (x0 + x1) - g.eye.x, 0.5 * (y0 + y1) - g.eye.y, 0.5 * (z0 + z1) - g.eye.z);
  return glm::dot(g.w_dir, c) + g.w0 - std::abs(g.w_dir.x) * 0.5 * (x1 - x0) -
         std::abs(g.w_dir.y) * 0.5 * (y1 - y0) - std::abs(g.w_dir.z) * 0.5 * (z1 - z0);
}

// A lower bound on the clip w of the visible points of the block at Chebyshev distance ≥ r_m from the
// camera; +∞ when there are none.
double zoneDepth(const ViewGeometry& g, const BlockBox& b, double r_m) {
  if (r_m > b.cheb_max_m) return std::numeric_limits<double>::infinity();
  double w = std::numeric_limits<double>::infinity();
  const double cx = g.eye.x, cz = g.eye.z;
  if (b.x1 >= cx + r_m) w = std::min(w, minW(g, std::max(b.x0, cx + r_m), b.x1, b.y0, b.y1, b.z0, b.z1));
  if (b.x0 <= cx - r_m) w = std::min(w, minW(g, b.x0, std::min(b.x1, cx - r_m), b.y0, b.y1, b.z0, b.z1));
  if (b.z1 >= cz + r_m) w = std::min(w, minW(g, b.x0, b.x1, b.y0, b.y1, std::max(b.z0, cz + r_m), b.z1));
  if (b.z0 <= cz - r_m) w = std::min(w, minW(g, b.x0, b.x1, b.y0, b.y1, b.z0, std::min(b.z1, cz - r_m)));
  return std::max(w, g.cos_theta * std::max(r_m, b.cheb_min_m));
}

// The error (px) an error of e metres shows at the block's points ≥ r_m from the camera.
double zoneErrorPx(const ViewGeometry& g, const BlockBox& b, double e, double r_m) {
  if (e <= 0.0) return 0.0;
  const double w = zoneDepth(g, b, r_m);
  if (std::isinf(w)) return 0.0;
  const double denom = w - e * g.w_slope;
  return denom <= 0.0 ? std::numeric_limits<double>::infinity() : e * g.g_px / denom;
}

// The smallest r (metres) from which an error of e metres shows ≤ τ over the block (bisection: the zone
// shrinks as r grows, so its depth bound only rises).
double zoneReach_m(const ViewGeometry& g, const BlockBox& b, double e, double tau) {
  if (zoneErrorPx(g, b, e, 0.0) <= tau) return 0.0;
  double lo = 0.0, hi = std::min(b.cheb_max_m, e * (g.g_px / tau + g.w_slope) / g.cos_theta) + 1e-6;
  for (int it = 0; it < 14; ++it) {
    const double mid = 0.5 * (lo + hi);
    (zoneErrorPx(g, b, e, mid) <= tau ? hi : lo) = mid;
  }
  return hi;
}

// The visible blocks' boxes.
std::vector<std::pair<std::size_t, BlockBox>> visibleBlocks(const RingErrorProfile& p, const Heightfield& f,
                                                            const View& view, const ViewGeometry& g) {
  std::vector<std::pair<std::size_t, BlockBox>> out;
  const double s = f.spacing();
  const int bs = p.blockSamples;
  for (int bz = 0; bz < p.blocksZ; ++bz)
    for (int bx = 0; bx < p.blocksX; ++bx) {
      const std::size_t i = std::size_t(bz) * std::size_t(p.blocksX) + std::size_t(bx);
      BlockBox b;
      b.x0 = double(bx * bs) * s, b.x1 = double(std::min(bx * bs + bs - 1, f.width() - 1)) * s;
      b.z0 = double(bz * bs) * s, b.z1 = double(std::min(bz * bs + bs - 1, f.height() - 1)) * s;
      b.y0 = p.blockMinH_m[i], b.y1 = p.blockMaxH_m[i];
      const glm::vec3 lo(float(b.x0 - g.eye.x), float(b.y0 - g.eye.y), float(b.z0 - g.eye.z));
      const glm::vec3 hi(float(b.x1 - g.eye.x), float(b.y1 - g.eye.y), float(b.z1 - g.eye.z));
      if (!view.frustumRelative.intersectsBox(lo, hi)) continue;
      const double dx_min = std::max({b.x0 - g.eye.x, 0.0, g.eye.x - b.x1});
      const double dz_min = std::max({b.z0 - g.eye.z, 0.0, g.eye.z - b.z1});
      b.cheb_min_m = std::max(dx_min, dz_min);
      b.cheb_max_m = std::max({std::abs(b.x0 - g.eye.x), std::abs(b.x1 - g.eye.x), std::abs(b.z0 - g.eye.z),
                               std::abs(b.z1 - g.eye.z)});
      out.emplace_back(i, b);
    }
  return out;
}

}  // namespace

RingViewReach ringViewReach(const RingErrorProfile& profile, const Heightfield& field, const View& view,
                            float error_px) {
  const ViewGeometry g = viewGeometry(view, field.spacing());
  const std::size_t n = profile.levelError_m.size();
  RingViewReach reach;
  reach.appear_samples.assign(n, 0.0);
  reach.morph_samples.assign(n, 0.0);
  if (profile.blockSamples <= 0) return reach;
  const double tau = error_px;
  for (const auto& [i, b] : visibleBlocks(profile, field, view, g))
    for (std::size_t k = 0; k < n; ++k) {
      if (k > 0)
        reach.appear_samples[k] =
            std::max(reach.appear_samples[k], zoneReach_m(g, b, profile.blockError_m[k][i], tau) / g.spacing);
      if (k + 1 < n)
        reach.morph_samples[k] = std::max(
            reach.morph_samples[k],
            zoneReach_m(g, b, profile.blockError_m[k][i] + profile.blockMorph_m[k + 1][i], tau) / g.spacing);
    }
  return reach;
}

float ringViewErrorBoundPx(const RingLayout& layout, const RingErrorProfile& profile,
                           const Heightfield& field, const View& view) {
  const ViewGeometry g = viewGeometry(view, field.spacing());
  const double half = 0.5 * layout.snapStep_samples();
  const std::size_t n = std::min(layout.levels.size(), profile.blockError_m.size());
  double bound = 0.0;
  for (const auto& [i, b] : visibleBlocks(profile, field, view, g))
    for (std::size_t k = 0; k < n; ++k) {
      const RingLevel& l = layout.levels[k];
      if (k > 0)
        bound = std::max(bound, zoneErrorPx(g, b, profile.blockError_m[k][i],
                                            (layout.levels[k - 1].extent_samples - half) * g.spacing));
      if (l.morphEnd_samples > l.morphStart_samples && k + 1 < profile.blockMorph_m.size())
        bound = std::max(bound, zoneErrorPx(g, b, profile.blockError_m[k][i] + profile.blockMorph_m[k + 1][i],
                                            double(l.morphStart_samples) * g.spacing));
    }
  return float(bound);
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
