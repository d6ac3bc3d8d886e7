// Sky visibility from horizon sweeps (Timonen & Westerholm 2010, "Scalable Height Field Self-Shadowing";
// Barrett 2011). Each lattice direction (a, b) splits the grid into lines b·x − a·z = const; every texel is
// on exactly one, so a sweep needs no resampling. Walking a line, the upper convex hull of the samples behind
// the current one is a stack; popping the points that the current sample sees past leaves the tangent point
// on top, the horizon. Each sample is pushed and popped at most once: amortised O(1) per texel and direction.
// Both ways along a line give the two opposite azimuths. Lines of one direction are independent and run in
// parallel; the directions run one after the other (each texel's sum gets one term per direction, so no two
// threads write the same texel).
#include "krajina/core/sky_visibility.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <numbers>
#include <vector>

#include "bake/parallel_items.h"

namespace krajina {
namespace {

struct Direction {
  int a, b;       // lattice step (x, z), b >= 0, coprime
  double weight;  // of each of its two azimuths: the arc of directions it stands for / 360°
};

std::vector<Direction> directions(int count) {
  std::vector<std::array<int, 2>> steps = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};
  if (count == 16) steps = {{1, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 1}, {-1, 2}, {-1, 1}, {-2, 1}};
  // Azimuths of the steps and their opposites, sorted; each weighs half the gaps to its neighbours.
  const int n = int(steps.size());
  std::vector<double> angle(std::size_t(2 * n));
  for (int k = 0; k < n; ++k) {
    angle[std::size_t(k)] = std::atan2(double(steps[std::size_t(k)][1]), double(steps[std::size_t(k)][0]));
    angle[std::size_t(k + n)] = angle[std::size_t(k)] + std::numbers::pi;
  }
  std::vector<Direction> out;
  for (int k = 0; k < n; ++k) {
    const double prev =
        k > 0 ? angle[std::size_t(k - 1)] : angle[std::size_t(2 * n - 1)] - 2 * std::numbers::pi;
    const double next = angle[std::size_t(k + 1)];
    const double arc = 0.5 * (next - prev);
    out.push_back({steps[std::size_t(k)][0], steps[std::size_t(k)][1], arc / (2 * std::numbers::pi)});
  }
  return out;
}

struct LineScratch {
  std::vector<std::ptrdiff_t> index;
  std::vector<float> height, hull_s, hull_h, forward;
  explicit LineScratch(std::size_t n) : index(n), height(n), hull_s(n), hull_h(n), forward(n) {}
};

// Visible sky towards the samples behind each sample of h[0..n): 1 / (1 + tan²θ) = cos²θ for a horizon at θ >
// 0. `reverse` walks from the end. step2 = (step length in metres)².
inline float horizonVisibility(float dh, float ds, float step2) {
  if (!(dh > 0.0f)) return 1.0f;
  const float run2 = ds * ds * step2;
  return run2 / (run2 + dh * dh);
}

void sweepLine(LineScratch& sc, int n, float step2, float weight, float* out) {
  // Forward: the horizon behind, towards −(a, b).
  int top = 0;
  for (int s = 0; s < n; ++s) {
    const float hs = sc.height[std::size_t(s)];
    const float fs = float(s);
    while (top >= 2) {
      const float st = sc.hull_s[std::size_t(top - 1)], ht = sc.hull_h[std::size_t(top - 1)];
      const float su = sc.hull_s[std::size_t(top - 2)], hu = sc.hull_h[std::size_t(top - 2)];
      // slope(s → t) <= slope(s → u): t is not on the hull seen from here or from anything further on.
      if ((ht - hs) * (fs - su) <= (hu - hs) * (fs - st))
        --top;
      else
        break;
    }
    sc.forward[std::size_t(s)] = top > 0 ? horizonVisibility(sc.hull_h[std::size_t(top - 1)] - hs,
                                                             fs - sc.hull_s[std::size_t(top - 1)], step2)
                                         : 1.0f;
    sc.hull_s[std::size_t(top)] = fs;
    sc.hull_h[std::size_t(top)] = hs;
    ++top;
  }
  // Backward: the horizon towards +(a, b); positions counted from the end.
  top = 0;
  for (int s = n - 1; s >= 0; --s) {
    const float hs = sc.height[std::size_t(s)];
    const float fs = float(n - 1 - s);
    while (top >= 2) {
      const float st = sc.hull_s[std::size_t(top - 1)], ht = sc.hull_h[std::size_t(top - 1)];
      const float su = sc.hull_s[std::size_t(top - 2)], hu = sc.hull_h[std::size_t(top - 2)];
      if ((ht - hs) * (fs - su) <= (hu - hs) * (fs - st))
        --top;
      else
        break;
    }
    const float back = top > 0 ? horizonVisibility(sc.hull_h[std::size_t(top - 1)] - hs,
                                                   fs - sc.hull_s[std::size_t(top - 1)], step2)
                               : 1.0f;
    sc.hull_s[std::size_t(top)] = fs;
    sc.hull_h[std::size_t(top)] = hs;
    ++top;
    out[sc.index[std::size_t(s)]] += weight * (sc.forward[std::size_t(s)] + back);
  }
}

}  // namespace

void computeSkyVisibility(const Heightfield& field, const SkyVisibilityParams& params, std::span<float> out) {
  assert(!field.empty());
  assert(out.size() == field.sampleCount());
  assert(params.directions == 8 || params.directions == 16);
  const int w = field.width(), h = field.height();
  const float* heights = field.heights().data();
  const int threads = bake::resolveThreads(params.threads, field.sampleCount(), 4096);
  std::fill(out.begin(), out.end(), 0.0f);
  const std::size_t longest = std::size_t(std::max(w, h));
  for (const Direction& d : directions(params.directions)) {
    // Line starts: the samples whose predecessor (x − a, z − b) is off the grid, in an order where
    // consecutive lines are neighbours (they share cache lines).
    std::vector<std::array<int, 2>> starts;
    if (d.b == 0) {
      for (int z = 0; z < h; ++z) starts.push_back({0, z});
    } else {
      for (int z = 0; z < std::min(d.b, h); ++z)
        for (int x = 0; x < w; ++x) starts.push_back({x, z});
      const int side = std::min(std::abs(d.a), w);
      for (int z = d.b; z < h; ++z)
        for (int k = 0; k < side; ++k) starts.push_back({d.a > 0 ? k : w - side + k, z});
    }
    const float step_m = field.spacing() * float(std::sqrt(double(d.a * d.a + d.b * d.b)));
    const float step2 = step_m * step_m;
    const float weight = float(d.weight);
    constexpr int kLinesPerChunk = 32;
    const int chunks = int((starts.size() + kLinesPerChunk - 1) / kLinesPerChunk);
    bake::parallelItems(chunks, threads, [&](int c) {
      LineScratch sc(longest);
      const std::size_t end = std::min(starts.size(), std::size_t(c + 1) * kLinesPerChunk);
      for (std::size_t l = std::size_t(c) * kLinesPerChunk; l < end; ++l) {
        int x = starts[l][0], z = starts[l][1];
        int n = 0;
        for (; x >= 0 && x < w && z < h; x += d.a, z += d.b, ++n) {
          const std::ptrdiff_t idx = std::ptrdiff_t(z) * w + x;
          sc.index[std::size_t(n)] = idx;
          sc.height[std::size_t(n)] = heights[idx];
        }
        sweepLine(sc, n, step2, weight, out.data());
      }
    });
  }
}

}  // namespace krajina
