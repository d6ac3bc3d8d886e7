// Sky visibility: the convex-hull sweeps against a brute-force horizon search, and the shapes it must tell
// apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "krajina/core/sky_visibility.h"

namespace krajina {
namespace {

std::vector<float> skyVisibility(const Heightfield& f, int directions = 16, int threads = 0) {
  std::vector<float> out(f.sampleCount(), -1.0f);
  SkyVisibilityParams p;
  p.directions = directions;
  p.threads = threads;
  computeSkyVisibility(f, p, out);
  return out;
}

Heightfield gaussian(int n, float amplitude, float radius) {
  std::vector<float> heights(std::size_t(n) * std::size_t(n));
  const float c = float(n - 1) / 2;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float r2 =
          ((float(i) - c) * (float(i) - c) + (float(j) - c) * (float(j) - c)) / (radius * radius);
      heights[std::size_t(j) * std::size_t(n) + std::size_t(i)] = amplitude * std::exp(-r2);
    }
  Heightfield f(n, n, 5.0f, std::move(heights));
  f.updateRange();
  return f;
}

TEST(SkyVisibilityTest, PlaneSeesTheWholeSky) {
  for (const int dirs : {8, 16})
    for (const float v : skyVisibility(Heightfield(33, 20, 10.0f), dirs)) EXPECT_NEAR(v, 1.0f, 1e-6f);
}

TEST(SkyVisibilityTest, PitIsDarkerThanAPeak) {
  const Heightfield peak = gaussian(65, 200.0f, 8.0f), pit = gaussian(65, -200.0f, 8.0f);
  const std::size_t centre = 32 * 65 + 32;
  const std::vector<float> p = skyVisibility(peak), q = skyVisibility(pit);
  EXPECT_NEAR(p[centre], 1.0f, 1e-6f);  // nothing above the summit
  EXPECT_LT(q[centre], 0.5f);           // a pit 200 m deep and ~40 m wide sees a small patch of sky
  EXPECT_LT(q[centre], p[centre]);
  // The pit's rim is brighter than its floor.
  EXPECT_GT(q[32 * 65 + 50], q[centre]);
}

// Brute force: for every lattice direction, the steepest upward slope to any sample along it; the same
// azimuths and weights as the sweep (the 16 lattice steps, weighted by half the gaps to their neighbours).
std::vector<float> bruteForce(const Heightfield& f) {
  const int steps[16][2] = {{1, 0},  {2, 1},   {1, 1},   {1, 2},   {0, 1},  {-1, 2}, {-1, 1}, {-2, 1},
                            {-1, 0}, {-2, -1}, {-1, -1}, {-1, -2}, {0, -1}, {1, -2}, {1, -1}, {2, -1}};
  double angle[16], weight[16];
  for (int k = 0; k < 16; ++k) {
    angle[k] = std::atan2(double(steps[k][1]), double(steps[k][0]));
    if (angle[k] < 0) angle[k] += 2 * std::numbers::pi;
  }
  for (int k = 0; k < 16; ++k) {
    double prev = angle[(k + 15) % 16], next = angle[(k + 1) % 16];
    if (prev > angle[k]) prev -= 2 * std::numbers::pi;
    if (next < angle[k]) next += 2 * std::numbers::pi;
    weight[k] = 0.5 * (next - prev) / (2 * std::numbers::pi);
  }
  std::vector<float> out(f.sampleCount());
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) {
      double sum = 0;
      for (int k = 0; k < 16; ++k) {
        double best = 0;  // tan of the horizon, 0 when below the horizontal
        for (int s = 1;; ++s) {
          const int x = i + s * steps[k][0], z = j + s * steps[k][1];
          if (x < 0 || z < 0 || x >= f.width() || z >= f.height()) break;
          const double run = double(s) * f.spacing() * std::hypot(double(steps[k][0]), double(steps[k][1]));
          best = std::max(best, (double(f.at(x, z)) - f.at(i, j)) / run);
        }
        sum += weight[k] / (1 + best * best);
      }
      out[std::size_t(j) * std::size_t(f.width()) + std::size_t(i)] = float(sum);
    }
  return out;
}

TEST(SkyVisibilityTest, HullSweepsEqualABruteForceHorizonSearch) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (const auto& [w, h] : {std::pair{47, 39}, std::pair{2, 30}, std::pair{25, 3}}) {
    std::vector<float> heights(std::size_t(w) * std::size_t(h));
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)  // rough: smooth hills plus noise, so the hulls get pushed and popped a lot
        heights[std::size_t(j) * std::size_t(w) + std::size_t(i)] =
            40.0f * std::sin(float(i) / 5.0f) * std::cos(float(j) / 7.0f) + 25.0f * u(rng);
    Heightfield f(w, h, 4.0f, std::move(heights));
    f.updateRange();
    const std::vector<float> got = skyVisibility(f, 16, 2), want = bruteForce(f);
    for (std::size_t k = 0; k < got.size(); ++k)
      ASSERT_NEAR(got[k], want[k], 2e-5f) << w << "x" << h << " texel " << k;
  }
}

TEST(SkyVisibilityTest, RangeAndThreadIndependence) {
  const Heightfield f = gaussian(50, 150.0f, 6.0f);
  for (const int dirs : {8, 16}) {
    const std::vector<float> a = skyVisibility(f, dirs, 1), b = skyVisibility(f, dirs, 3);
    EXPECT_EQ(a, b);
    for (const float v : a) {
      EXPECT_GE(v, 0.0f);
      EXPECT_LE(v, 1.0f + 1e-6f);
    }
  }
}

}  // namespace
}  // namespace krajina
