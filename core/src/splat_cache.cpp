#include "krajina/core/splat_cache.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <glm/common.hpp>

namespace krajina {
namespace {

bool powerOfTwo(int v) {
  return v > 0 && (v & (v - 1)) == 0;
}

// floor(a / b) for b > 0, for negative a too.
int floorDiv(int a, int b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

constexpr int kMaxLevel = 40;  // t0 · 2^40: beyond any terrain

}  // namespace

Result<SplatCacheLayout> SplatCacheLayout::make(const SplatCacheParams& p) {
  if (!powerOfTwo(p.texels) || p.texels < 16 || p.texels > 4096)
    return Error{fmt::format("splat cache: texels {}: expected a power of two in 16..4096", p.texels)};
  if (p.slots < 1 || p.slots > 16)
    return Error{fmt::format("splat cache: slots {}: expected 1..16", p.slots)};
  if (!std::isfinite(p.finestTexel_m) || p.finestTexel_m <= 0.0 || p.finestTexel_m > 1000.0)
    return Error{fmt::format("splat cache: finest texel {} m: expected (0, 1000]", p.finestTexel_m)};
  if (!powerOfTwo(p.snap) || p.snap > p.texels / 4)
    return Error{fmt::format("splat cache: snap {}: expected a power of two in 1..{} (texels / 4)", p.snap,
                             p.texels / 4)};
  SplatCacheLayout l;
  l.p_ = p;
  return l;
}

double SplatCacheLayout::texel_m(int level) const {
  return std::ldexp(p_.finestTexel_m, level);
}

glm::ivec2 SplatCacheLayout::origin(int level, glm::dvec2 ground_m) const {
  const double t = texel_m(level);
  // Far outside any terrain the window stops moving rather than overflowing an int.
  constexpr double kLimit = double(1 << 29);
  const auto axis = [&](double c) {
    const int g = int(std::clamp(std::floor(c / t), -kLimit, kLimit));
    return floorDiv(g, p_.snap) * p_.snap - p_.texels / 2;
  };
  return {axis(ground_m.x), axis(ground_m.y)};
}

namespace {
// log2 of the nearest ground's footprint over the finest texel, in [0, kMaxLevel] (firstLevel's argument).
double footprintLevel(const SplatCacheParams& p, double height_m, double pixel_angle_rad,
                      double steepest_down_rad) {
  const double steepest = std::isfinite(steepest_down_rad)
                              ? std::clamp(steepest_down_rad, 0.17453292519943295, 1.5707963267948966)
                              : 1.5707963267948966;
  const double footprint = height_m * pixel_angle_rad / (std::sin(steepest) * std::sin(steepest));
  if (!std::isfinite(footprint) || footprint <= p.finestTexel_m) return 0.0;
  return std::min(double(kMaxLevel), std::log2(footprint / p.finestTexel_m));
}
}  // namespace

int SplatCacheLayout::firstLevel(double height_m, double pixel_angle_rad, double steepest_down_rad) const {
  return int(std::floor(footprintLevel(p_, height_m, pixel_angle_rad, steepest_down_rad)));
}

int SplatCacheLayout::firstLevel(double height_m, double pixel_angle_rad, double steepest_down_rad,
                                 int previous, double margin) const {
  const double f = footprintLevel(p_, height_m, pixel_angle_rad, steepest_down_rad);
  const int level = int(std::floor(f));
  if (previous < 0 || level == previous || !std::isfinite(margin)) return level;
  return f >= double(previous) - margin && f < double(previous + 1) + margin ? previous : level;
}

int SplatCacheLayout::lastLevel(int first, double reach_m) const {
  int l = first;
  while (l < first + p_.slots - 1 && 0.5 * p_.texels * texel_m(l) < reach_m) ++l;
  return l;
}

void splatCacheStaleRects(int n, glm::ivec2 from, glm::ivec2 to, std::vector<TexelRect>& out) {
  if (from == to) return;
  const glm::ivec2 d = to - from;
  if (std::abs(d.x) >= n || std::abs(d.y) >= n) {
    out.push_back({to, to + n});
    return;
  }
  // The columns the move brings in, over the new window's rows ...
  if (d.x != 0) {
    const int x0 = d.x > 0 ? from.x + n : to.x, x1 = d.x > 0 ? to.x + n : from.x;
    out.push_back({{x0, to.y}, {x1, to.y + n}});
  }
  // ... then the rows it brings in, over the columns both windows hold.
  if (d.y != 0) {
    const int y0 = d.y > 0 ? from.y + n : to.y, y1 = d.y > 0 ? to.y + n : from.y;
    out.push_back({{std::max(from.x, to.x), y0}, {std::min(from.x, to.x) + n, y1}});
  }
}

void splatCacheToroidal(int n, const TexelRect& world, std::vector<ToroidalPiece>& out) {
  const int mask = n - 1;
  // Per axis: the world range cut where its address passes n − 1 → 0 (at most once: the range is ≤ n).
  struct Span {
    int world0, addr0, length;
  };
  const auto spans = [&](int lo, int hi, Span* s) {
    const int a = lo & mask, len = hi - lo;
    if (a + len <= n) {
      s[0] = {lo, a, len};
      return 1;
    }
    s[0] = {lo, a, n - a};
    s[1] = {lo + n - a, 0, len - (n - a)};
    return 2;
  };
  if (world.area() == 0) return;
  Span sx[2], sz[2];
  const int nx = spans(world.lo.x, world.hi.x, sx), nz = spans(world.lo.y, world.hi.y, sz);
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i)
      out.push_back({{{sx[i].addr0, sz[j].addr0}, {sx[i].addr0 + sx[i].length, sz[j].addr0 + sz[j].length}},
                     {sx[i].world0, sz[j].world0}});
}

SplatCacheSchedule::SplatCacheSchedule(const SplatCacheLayout& layout)
    : layout_(layout), slots_(std::size_t(layout.slots())) {}

void SplatCacheSchedule::invalidate() {
  std::fill(slots_.begin(), slots_.end(), Slot{});
}

std::size_t SplatCacheSchedule::plan(glm::dvec2 ground_m, int first, int last, std::size_t budget,
                                     std::vector<Fill>& out) {
  const int n = layout_.texels();
  last = std::min(last, first + layout_.slots() - 1);
  // A budget under one row could never fill a row.
  const bool limited = budget > 0;
  if (limited) budget = std::max(budget, std::size_t(n));
  std::size_t left = budget, planned = 0;
  std::vector<TexelRect> stale;
  // The camera's last move, in metres along its longer axis (0 on the first plan).
  const glm::dvec2 moved = last_ground_ ? glm::abs(ground_m - *last_ground_) : glm::dvec2(0.0);
  last_ground_ = ground_m;
  const double speed_m = std::max(moved.x, moved.y);
  // How far off the camera's window `desired` a refill of `level` with `rows_filled` rows done at `origin`
  // would end: its offset now plus the camera's last move over the frames the budget's rows take.
  const std::size_t budget_rows = budget / std::size_t(n);
  const auto drift = [&](int level, glm::ivec2 origin, int rows_filled, glm::ivec2 desired) {
    const std::size_t frames = (std::size_t(n - rows_filled) + budget_rows - 1) / budget_rows;
    const glm::ivec2 off = glm::abs(desired - origin);
    return double(std::max(off.x, off.y)) + speed_m / layout_.texel_m(level) * double(frames);
  };
  // A refill starts only where it would end within n/4 of the camera and goes on while it would end within
  // n/2 (the hysteresis covers the snap's rounding, at most n/4: a refill that started is not restarted
  // forever by it).
  const auto fillRows = [&](Slot& sl, int level, int s) {
    if (limited) {
      const glm::ivec2 desired = layout_.origin(level, ground_m);
      const bool started = sl.rowsFilled > 0;
      if (!started || drift(level, sl.origin, sl.rowsFilled, desired) > 0.5 * double(n)) {
        if (drift(level, desired, 0, desired) > 0.25 * double(n)) return;  // outrun: nothing this frame
        sl = Slot{level, false, desired, 0};  // a fresh refill where the camera is
      }
    }
    const int rows_left = n - sl.rowsFilled;
    const int rows =
        limited ? int(std::min<std::size_t>(std::size_t(rows_left), left / std::size_t(n))) : rows_left;
    if (rows <= 0) return;
    const glm::ivec2 lo = sl.origin + glm::ivec2(0, sl.rowsFilled);
    out.push_back({level, s, {lo, lo + glm::ivec2(n, rows)}});
    const std::size_t texels = std::size_t(rows) * std::size_t(n);
    planned += texels;
    if (limited) left -= texels;
    sl.rowsFilled += rows;
    sl.valid = sl.rowsFilled == n;
  };
  for (int level = last; level >= first; --level) {
    const int s = slotOf(level);
    Slot& sl = slots_[std::size_t(s)];
    const glm::ivec2 desired = layout_.origin(level, ground_m);
    if (sl.level != level) sl = Slot{level, false, desired, 0};
    if (!sl.valid) {
      fillRows(sl, level, s);
      continue;
    }
    if (desired == sl.origin) continue;
    stale.clear();
    splatCacheStaleRects(n, sl.origin, desired, stale);
    std::size_t area = 0;
    for (const TexelRect& r : stale) area += r.area();
    if (!limited || area <= left) {
      for (const TexelRect& r : stale) out.push_back({level, s, r});
      sl.origin = desired;
      planned += area;
      if (limited) left -= area;
    } else if (area > budget) {
      // A move no frame's budget holds: the level is refilled whole at its new place.
      sl = Slot{level, false, desired, 0};
      fillRows(sl, level, s);
    }
    // Else it lags a frame where it is, still valid there.
  }
  return planned;
}

}  // namespace krajina
