// Shadow heights and sun visibility: the exact sweep against brute-force ray marches on random terrains,
// against the thesis's march, and on shapes whose shadows are known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "krajina/core/shadow_height.h"

namespace krajina {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Value noise: a few octaves of bilinearly interpolated random lattices plus a little white noise, so the
// terrain has ridges, pits and rough patches. 10 m spacing, heights 0..~400 m.
Heightfield randomTerrain(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> heights(std::size_t(w) * std::size_t(h), 0.0f);
  for (const auto& [cell, amplitude] : {std::pair{23, 250.0f}, std::pair{9, 90.0f}, std::pair{4, 30.0f}}) {
    const int gw = w / cell + 2, gh = h / cell + 2;
    std::vector<float> lattice(std::size_t(gw) * std::size_t(gh));
    for (float& v : lattice) v = u(rng) * amplitude;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const float x = float(i) / float(cell), z = float(j) / float(cell);
        const int x0 = int(x), z0 = int(z);
        const float fx = x - float(x0), fz = z - float(z0);
        const auto at = [&](int a, int b) {
          return lattice[std::size_t(b) * std::size_t(gw) + std::size_t(a)];
        };
        heights[std::size_t(j) * std::size_t(w) + std::size_t(i)] +=
            (at(x0, z0) * (1 - fx) + at(x0 + 1, z0) * fx) * (1 - fz) +
            (at(x0, z0 + 1) * (1 - fx) + at(x0 + 1, z0 + 1) * fx) * fz;
      }
  }
  for (float& v : heights) v += 3.0f * u(rng);
  Heightfield f(w, h, 10.0f, std::move(heights));
  f.updateRange();
  return f;
}

float bilinear(const Heightfield& f, double x, double z) {
  const int x0 = std::min(int(x), f.width() - 2), z0 = std::min(int(z), f.height() - 2);
  const double fx = x - x0, fz = z - z0;
  const double top = f.at(x0, z0) * (1 - fx) + f.at(x0 + 1, z0) * fx;
  const double bottom = f.at(x0, z0 + 1) * (1 - fx) + f.at(x0 + 1, z0 + 1) * fx;
  return float(top * (1 - fz) + bottom * fz);
}

// Brute force: the highest upstream shadow-volume point, marching from texel (i, j) by (dx, dz) texels per
// sample (towards the sun) until off the grid, each sample lowered by its distance · tan e. In double.
double upstream(const Heightfield& f, int i, int j, double dx, double dz, double tan_e) {
  const double step_m = std::sqrt(dx * dx + dz * dz) * f.spacing();
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 1;; ++k) {
    const double x = i + k * dx, z = j + k * dz;
    if (x < -1e-9 || z < -1e-9 || x > f.width() - 1 + 1e-9 || z > f.height() - 1 + 1e-9) break;
    const double hs = bilinear(f, std::clamp(x, 0.0, f.width() - 1.0), std::clamp(z, 0.0, f.height() - 1.0));
    best = std::max(best, hs - k * step_m * tan_e);
  }
  return best;
}

struct Maps {
  std::vector<float> shadow, visibility;
};

// The reference S and visibility by brute force; (dx, dz) the sample step, as for upstream().
Maps bruteForce(const Heightfield& f, double elevation_deg, double delta_deg, double dx, double dz) {
  Maps m;
  m.shadow.resize(f.sampleCount());
  m.visibility.resize(f.sampleCount());
  const double t = std::tan(elevation_deg * kDeg);
  const double t_top = std::tan((elevation_deg + delta_deg) * kDeg);
  const double t_bottom = std::tan(std::max(elevation_deg - delta_deg, 0.0) * kDeg);
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) {
      const double h = f.at(i, j);
      const std::size_t k = std::size_t(j) * std::size_t(f.width()) + std::size_t(i);
      m.shadow[k] = float(std::max(h, upstream(f, i, j, dx, dz, t)));
      const double top = upstream(f, i, j, dx, dz, t_top) - h,
                   bottom = upstream(f, i, j, dx, dz, t_bottom) - h;
      m.visibility[k] = bottom <= 0 ? 1.0f : float(std::clamp(-top / (bottom - top), 0.0, 1.0));
    }
  return m;
}

Maps exact(const Heightfield& f, double azimuth_deg, double elevation_deg, double delta_deg = 0.2665,
           int threads = 0) {
  Maps m;
  m.shadow.resize(f.sampleCount());
  m.visibility.resize(f.sampleCount());
  SunShadowParams p;
  p.sunAzimuth_deg = azimuth_deg;
  p.sunElevation_deg = elevation_deg;
  p.sunAngularRadius_deg = delta_deg;
  p.threads = threads;
  EXPECT_TRUE(computeSunShadows(f, p, {m.shadow, m.visibility}).ok());
  return m;
}

struct Diff {
  double max_m = 0, mean_m = 0;
  int visibility_off = 0;  // texels whose visibility differs by more than 0.02
};

Diff compare(const Maps& got, const Maps& want) {
  Diff d;
  for (std::size_t k = 0; k < got.shadow.size(); ++k) {
    const double e = std::abs(double(got.shadow[k]) - want.shadow[k]);
    d.max_m = std::max(d.max_m, e);
    d.mean_m += e;
    d.visibility_off += std::abs(got.visibility[k] - want.visibility[k]) > 0.02f;
  }
  d.mean_m /= double(got.shadow.size());
  return d;
}

// Float rounding of the running maximum: one subtraction per step, a few ulps of the heights (~400 m) per
// line.
constexpr double kRoundingTolerance_m = 2e-3;

TEST(ShadowHeightTest, AxisAlignedSunsEqualBruteForce) {
  const Heightfield f = randomTerrain(71, 53, 1);
  // Towards the sun: north = −z, east = +x, south = +z, west = −x.
  const double steps[4][2] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};
  for (int a = 0; a < 4; ++a)
    for (const double el : {2.0, 8.0, 25.0, 60.0}) {
      const Diff d = compare(exact(f, 90.0 * a, el), bruteForce(f, el, 0.2665, steps[a][0], steps[a][1]));
      EXPECT_LE(d.max_m, kRoundingTolerance_m) << "azimuth " << 90 * a << ", elevation " << el;
      EXPECT_EQ(d.visibility_off, 0) << "azimuth " << 90 * a << ", elevation " << el;
    }
}

TEST(ShadowHeightTest, DiagonalSunsEqualALatticeMarch) {
  // At 45° the lines run through texel centres too: exact for the sampled terrain.
  const Heightfield f = randomTerrain(64, 81, 2);
  const double steps[4][2] = {{1, -1}, {1, 1}, {-1, 1}, {-1, -1}};
  for (int a = 0; a < 4; ++a)
    for (const double el : {3.0, 20.0}) {
      const Diff d =
          compare(exact(f, 45.0 + 90.0 * a, el), bruteForce(f, el, 0.2665, steps[a][0], steps[a][1]));
      EXPECT_LE(d.max_m, kRoundingTolerance_m) << "azimuth " << 45 + 90 * a << ", elevation " << el;
      EXPECT_EQ(d.visibility_off, 0) << "azimuth " << 45 + 90 * a;
    }
}

// The largest height step between neighbouring texels, |h(i+1, j) − h(i, j)| or |h(i, j+1) − h(i, j)|.
double reliefPerTexel(const Heightfield& f) {
  double relief = 0;
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) {
      if (i + 1 < f.width()) relief = std::max(relief, double(std::abs(f.at(i + 1, j) - f.at(i, j))));
      if (j + 1 < f.height()) relief = std::max(relief, double(std::abs(f.at(i, j + 1) - f.at(i, j))));
    }
  return relief;
}

// Other azimuths against a fine (1/8 texel) march of the bilinear surface. The sweep samples each line once
// per column (row) and interpolates a texel's clearance between two lines less than a texel apart, so its
// error is a fraction of the terrain's relief over one texel. Stated tolerance: the largest error at most the
// relief per texel, the mean error at most 5 % of it, and at most 5 % of the texels with a visibility off by
// more than 0.02 (the penumbrae move with the interpolation). On this terrain — rough on purpose: a relief of
// 20 m per 10 m texel — the measured worst cases are 0.91, 3.1 % and 4 %; away from the two outermost rows
// and columns the largest error is 0.69 of the relief.
TEST(ShadowHeightTest, AnyAzimuthIsWithinOneTexelOfReliefOfAFineMarch) {
  const Heightfield f = randomTerrain(67, 59, 3);
  const double relief = reliefPerTexel(f);
  for (const double az : {10.0, 33.0, 77.0, 100.0, 160.0, 200.0, 251.0, 290.0, 333.0})
    for (const double el : {4.0, 15.0, 40.0}) {
      const double step = 0.125;
      const Maps want = bruteForce(f, el, 0.2665, std::sin(az * kDeg) * step, -std::cos(az * kDeg) * step);
      const Diff d = compare(exact(f, az, el), want);
      EXPECT_LE(d.max_m, relief) << "azimuth " << az << ", elevation " << el;
      EXPECT_LE(d.mean_m, 0.05 * relief) << "azimuth " << az << ", elevation " << el;
      EXPECT_LE(d.visibility_off, int(f.sampleCount() / 20)) << "azimuth " << az << ", elevation " << el;
    }
}

Maps march(const Heightfield& f, double azimuth_deg, double elevation_deg, ShadowMarchParams mp) {
  Maps m;
  m.shadow.resize(f.sampleCount());
  m.visibility.resize(f.sampleCount());
  SunShadowParams p;
  p.sunAzimuth_deg = azimuth_deg;
  p.sunElevation_deg = elevation_deg;
  EXPECT_TRUE(computeSunShadowsMarch(f, p, mp, {m.shadow, m.visibility}).ok());
  return m;
}

TEST(ShadowHeightTest, ThesisMarchWithEnoughSamplesAgreesWithTheSweep) {
  const Heightfield f = randomTerrain(61, 45, 4);
  const ShadowMarchParams enough{f.width() + f.height(),
                                 1.0f};  // one texel per sample, across the whole grid
  for (const double az : {0.0, 90.0, 180.0, 270.0}) {
    const Diff d = compare(exact(f, az, 6.0), march(f, az, 6.0, enough));
    EXPECT_LE(d.max_m, kRoundingTolerance_m) << "azimuth " << az;
    EXPECT_EQ(d.visibility_off, 0) << "azimuth " << az;
  }
  // Elsewhere both interpolate, differently (the march samples the bilinear surface along each texel's own
  // ray): the tolerance above, doubled.
  const double relief = reliefPerTexel(f);
  for (const double az : {30.0, 120.0, 222.0, 300.0}) {
    const Diff d = compare(exact(f, az, 6.0), march(f, az, 6.0, enough));
    EXPECT_LE(d.max_m, 2 * relief) << "azimuth " << az;
    EXPECT_LE(d.mean_m, 0.1 * relief) << "azimuth " << az;
  }
  // Too few samples cut long shadows off (the thesis's trade-off): at a low sun the short march misses
  // shadow.
  const Maps short_march = march(f, 90.0, 2.0, {4, 1.0f});
  const Maps full = exact(f, 90.0, 2.0);
  int missed = 0;
  for (std::size_t k = 0; k < full.shadow.size(); ++k)
    missed += short_march.shadow[k] < full.shadow[k] - 0.01f;
  EXPECT_GT(missed, 0);
}

TEST(ShadowHeightTest, SpikeCastsTheExactShadowWedge) {
  // Flat ground at 0 with a 100 m column at (30, 20); sun in the east at 20°: the texels west of it, k
  // samples away, get S = 100 − k · 10 m · tan 20° while that is positive; the rest of the ground is lit (S =
  // 0).
  Heightfield f(40, 41, 10.0f);
  f.at(30, 20) = 100.0f;
  f.updateRange();
  const Maps m = exact(f, 90.0, 20.0);
  const double t = std::tan(20.0 * kDeg);
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) {
      const float s = m.shadow[std::size_t(j) * 40 + std::size_t(i)];
      if (i == 30 && j == 20) {
        EXPECT_EQ(s, 100.0f);
      } else if (j == 20 && i < 30) {
        EXPECT_NEAR(s, std::max(0.0, 100.0 - (30 - i) * 10.0 * t), 1e-3) << i;
      } else {
        EXPECT_EQ(s, 0.0f) << i << ", " << j;
      }
    }
}

TEST(ShadowHeightTest, RidgeShadowsTheValleyBehindItAtLowSunNotAtHighSun) {
  // A north–south ridge 300 m high in the middle of flat ground; sun in the east. The valley floor just west
  // of the ridge (away from the sun) is dark at 5° and lit at 60°; the ground east of it is lit at both.
  const int w = 120, h = 40;
  std::vector<float> heights(std::size_t(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const float x = float(i - 60) / 6.0f;
      heights[std::size_t(j) * w + std::size_t(i)] = 300.0f * std::exp(-x * x);
    }
  Heightfield f(w, h, 10.0f, std::move(heights));
  f.updateRange();
  const Maps low = exact(f, 90.0, 5.0), high = exact(f, 90.0, 60.0);
  for (int j = 0; j < h; ++j) {
    const std::size_t west = std::size_t(j) * w + 30, east = std::size_t(j) * w + 90;
    EXPECT_EQ(low.visibility[west], 0.0f);
    EXPECT_GT(low.shadow[west], f.heights()[west] + 100.0f);
    EXPECT_EQ(high.visibility[west], 1.0f);
    EXPECT_EQ(high.shadow[west], f.heights()[west]);
    EXPECT_EQ(low.visibility[east], 1.0f);
    EXPECT_EQ(high.visibility[east], 1.0f);
  }
  // The same ridge with the sun in the west shadows the east side instead.
  const Maps evening = exact(f, 270.0, 5.0);
  EXPECT_EQ(evening.visibility[90], 0.0f);
  EXPECT_EQ(evening.visibility[30], 1.0f);
}

TEST(ShadowHeightTest, SoftShadowIsMonotonicInElevation) {
  const Heightfield f = randomTerrain(57, 49, 5);
  for (const double az : {0.0, 63.0, 135.0, 250.0}) {
    Maps previous = exact(f, az, -2.0, 1.5);  // both limbs down
    for (const float v : previous.visibility) EXPECT_EQ(v, 0.0f);
    int ramps = 0;  // texels in a penumbra somewhere along the way, so the test sees more than 0/1 steps
    for (double el = -0.5; el <= 50.0; el += 0.5) {
      const Maps m = exact(f, az, el, 1.5);
      for (std::size_t k = 0; k < m.visibility.size(); ++k) {
        ASSERT_GE(m.visibility[k], 0.0f);
        ASSERT_LE(m.visibility[k], 1.0f);
        ASSERT_GE(m.visibility[k], previous.visibility[k] - 1e-5f)
            << "azimuth " << az << ", elevation " << el;
        if (el > 0) {
          ASSERT_LE(m.shadow[k], previous.shadow[k] + 1e-3f) << "azimuth " << az << ", elevation " << el;
        }
        ramps += m.visibility[k] > 0.05f && m.visibility[k] < 0.95f;
      }
      previous = m;
    }
    EXPECT_GT(ramps, 100) << "azimuth " << az;
  }
}

TEST(ShadowHeightTest, SunBelowTheHorizonShadowsEverything) {
  const Heightfield f = randomTerrain(20, 30, 6);
  for (const double el : {0.0, -0.3, -10.0}) {
    const Maps m = exact(f, 120.0, el, 0.2665);
    for (const float s : m.shadow) EXPECT_EQ(s, std::numeric_limits<float>::infinity());
    if (el < -0.2665) {
      for (const float v : m.visibility) EXPECT_EQ(v, 0.0f);
    }
  }
  // The upper limb still up: light fades rather than switching off, and stays within [0, 1].
  const Maps setting = exact(f, 120.0, 0.1, 0.2665);
  double sum = 0;
  for (const float v : setting.visibility) sum += v;
  EXPECT_GT(sum, 0.0);
}

TEST(ShadowHeightTest, BadParametersAreErrorsAndLeaveOutputsAlone) {
  const Heightfield f = randomTerrain(16, 16, 7);
  std::vector<float> s(f.sampleCount(), 42.0f), v(f.sampleCount(), 42.0f);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const auto& [az, el, delta] :
       {std::tuple{nan, 10.0, 0.2}, std::tuple{inf, 10.0, 0.2}, std::tuple{0.0, nan, 0.2},
        std::tuple{0.0, 91.0, 0.2}, std::tuple{0.0, -inf, 0.2}, std::tuple{0.0, 10.0, -0.1},
        std::tuple{0.0, 10.0, nan}}) {
    SunShadowParams p;
    p.sunAzimuth_deg = az;
    p.sunElevation_deg = el;
    p.sunAngularRadius_deg = delta;
    const Status st = computeSunShadows(f, p, {s, v});
    ASSERT_FALSE(st.ok()) << az << " " << el << " " << delta;
    EXPECT_FALSE(st.error().message.empty());
    EXPECT_FALSE(computeSunShadowsMarch(f, p, {}, {s, v}).ok());
  }
  EXPECT_FALSE(computeSunShadowsMarch(f, {}, {0, 1.0f}, {s, v}).ok());
  EXPECT_FALSE(computeSunShadowsMarch(f, {}, {8, 0.0f}, {s, v}).ok());
  EXPECT_FALSE(computeSunShadowsMarch(f, {}, {8, float(nan)}, {s, v}).ok());
  for (const float x : s) EXPECT_EQ(x, 42.0f);
  for (const float x : v) EXPECT_EQ(x, 42.0f);
}

#ifndef NDEBUG
TEST(ShadowHeightTest, MismatchedSpanIsAnAssert) {
  const Heightfield f = randomTerrain(16, 16, 8);
  std::vector<float> s(f.sampleCount() - 1);
  EXPECT_DEATH((void)computeSunShadows(f, {}, {s, {}}), "");
}
#endif

TEST(ShadowHeightTest, OutputsAreIndependentAndThreadCountDoesNotMatter) {
  const Heightfield f = randomTerrain(90, 70, 9);
  for (const double az : {0.0, 37.0, 145.0, 260.0}) {
    const Maps one = exact(f, az, 7.0, 0.5, 1), many = exact(f, az, 7.0, 0.5, 5);
    EXPECT_EQ(one.shadow, many.shadow) << az;
    EXPECT_EQ(one.visibility, many.visibility) << az;
    // Asking for one output gives the same values as asking for both.
    std::vector<float> s_only(f.sampleCount()), v_only(f.sampleCount());
    SunShadowParams p;
    p.sunAzimuth_deg = az;
    p.sunElevation_deg = 7.0;
    p.sunAngularRadius_deg = 0.5;
    ASSERT_TRUE(computeSunShadows(f, p, {s_only, {}}).ok());
    ASSERT_TRUE(computeSunShadows(f, p, {{}, v_only}).ok());
    EXPECT_EQ(s_only, one.shadow) << az;
    EXPECT_EQ(v_only, one.visibility) << az;
  }
}

// A metamorphic check of the bands, tiles and long sweeps: embed a terrain in a much larger grid of deep low
// ground, which casts no shadow on it. With t = ±1/2 and even offsets along the sweep the lines pass the
// terrain's texels at the same fractions, so away from its border (where the edge rules apply) the shadows
// must not change: the large grid splits its lines into several bands and tiles where the small one has one.
TEST(ShadowHeightTest, PaddingWithLowGroundDoesNotChangeTheInterior) {
  const Heightfield small = randomTerrain(67, 59, 10);
  const int left = 120, right = 150, top = 78, bottom = 200;  // even, so the lines keep their fractions
  const int w = small.width() + left + right, h = small.height() + top + bottom;
  std::vector<float> heights(std::size_t(w) * std::size_t(h), -10000.0f);
  for (int j = 0; j < small.height(); ++j)
    for (int i = 0; i < small.width(); ++i)
      heights[std::size_t(j + top) * std::size_t(w) + std::size_t(i + left)] = small.at(i, j);
  Heightfield big(w, h, small.spacing(), std::move(heights));
  big.updateRange();
  const double half = std::atan(0.5) / kDeg;  // 26.57°: tan = 1/2 off the z axis; 90° − it off the x axis
  for (const double az :
       {half, 90 - half, 90 + half, 180 - half, 180 + half, 270 - half, 270 + half, 360 - half}) {
    for (const double el : {3.0, 20.0}) {
      const Maps a = exact(small, az, el, 0.5), b = exact(big, az, el, 0.5, 2);
      double worst = 0;
      int visibility_off = 0;
      for (int j = 2; j < small.height() - 2; ++j)
        for (int i = 2; i < small.width() - 2; ++i) {
          const std::size_t ks = std::size_t(j) * std::size_t(small.width()) + std::size_t(i);
          const std::size_t kb = std::size_t(j + top) * std::size_t(w) + std::size_t(i + left);
          worst = std::max(worst, double(std::abs(a.shadow[ks] - b.shadow[kb])));
          visibility_off += std::abs(a.visibility[ks] - b.visibility[kb]) > 1e-3f;
        }
      EXPECT_LE(worst, kRoundingTolerance_m) << "azimuth " << az << ", elevation " << el;
      EXPECT_EQ(visibility_off, 0) << "azimuth " << az << ", elevation " << el;
    }
  }
}

// The two kernels against each other: transposing the terrain (x <-> z) and the sun (azimuth a -> 270° − a)
// turns an x-dominant sweep (tiles transposed) into a z-dominant one (rows contiguous) with the same lines,
// so the maps must be each other's transposes. The sines and cosines of a and 270° − a may differ in the last
// bit, so the slopes may too: the rounding tolerance, and visibilities within 1e-4.
void expectTransposedMaps(const Heightfield& f, std::initializer_list<double> azimuths) {
  std::vector<float> transposed(f.sampleCount());
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i)
      transposed[std::size_t(i) * std::size_t(f.height()) + std::size_t(j)] = f.at(i, j);
  Heightfield ft(f.height(), f.width(), f.spacing(), std::move(transposed));
  ft.updateRange();
  for (const double az : azimuths) {
    const Maps a = exact(f, az, 9.0, 0.5, 3), b = exact(ft, 270.0 - az, 9.0, 0.5, 2);
    double worst_m = 0, worst_visibility = 0;
    for (int j = 0; j < f.height(); ++j)
      for (int i = 0; i < f.width(); ++i) {
        const std::size_t ka = std::size_t(j) * std::size_t(f.width()) + std::size_t(i);
        const std::size_t kb = std::size_t(i) * std::size_t(f.height()) + std::size_t(j);
        worst_m = std::max(worst_m, double(std::abs(a.shadow[ka] - b.shadow[kb])));
        worst_visibility = std::max(worst_visibility, double(std::abs(a.visibility[ka] - b.visibility[kb])));
      }
    EXPECT_LE(worst_m, kRoundingTolerance_m) << f.width() << "x" << f.height() << " azimuth " << az;
    EXPECT_LE(worst_visibility, 1e-4) << f.width() << "x" << f.height() << " azimuth " << az;
  }
}

TEST(ShadowHeightTest, TransposedTerrainAndSunGiveTheTransposedMaps) {
  expectTransposedMaps(randomTerrain(203, 141, 11),
                       {45.0, 63.0, 90.0, 110.0, 135.0, 200.0, 250.0, 277.0, 315.0, 340.0});
  // A field this tall has several bands of lines (one per thread or 128 to 256 lines), and lines crossing
  // their seams.
  expectTransposedMaps(randomTerrain(150, 700, 12), {50.0, 70.0, 93.0, 101.0, 128.0, 233.0, 260.0, 301.0});
  // Every x-dominant azimuth (|sin a| > |cos a|: tiles transposed) on a field whose width is not a multiple
  // of the tiles' 32 steps nor of the 8×8 blocks.
  const Heightfield small = randomTerrain(61, 37, 13);
  for (int az = 46; az < 135; ++az) expectTransposedMaps(small, {double(az), double(az + 180)});
}

TEST(ShadowHeightTest, ThinAndTinyFieldsAtEveryOctant) {
  for (const auto& [w, h] : {std::pair{2, 2}, std::pair{2, 37}, std::pair{41, 2}, std::pair{3, 5}}) {
    const Heightfield f = randomTerrain(w, h, unsigned(w * 100 + h));
    for (double az = 0; az < 360; az += 22.5) {
      const Maps m = exact(f, az, 10.0);
      const Maps ref = bruteForce(f, 10.0, 0.2665, std::sin(az * kDeg) / 8, -std::cos(az * kDeg) / 8);
      for (std::size_t k = 0; k < m.shadow.size(); ++k) {
        EXPECT_GE(m.shadow[k], f.heights()[k]);
        EXPECT_TRUE(m.visibility[k] >= 0.0f && m.visibility[k] <= 1.0f);
      }
      EXPECT_LE(compare(m, ref).max_m, f.maxHeight() - f.minHeight()) << w << "x" << h << " azimuth " << az;
    }
  }
}

}  // namespace
}  // namespace krajina
