// The relighter against direct computeSunShadows() calls, and its hand-off rules: the newest request wins,
// poll() hands out only finished maps and never takes back the one the caller holds, errors come back,
// shutdown with work outstanding ends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "krajina/core/relight.h"

namespace krajina {
namespace {

// Hills and noise, so that every sun leaves a different pattern of shadows.
Heightfield hills(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(0.0f, 8.0f);
  Heightfield f(w, h, 10.0f);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      f.at(i, j) = 150.0f * std::sin(float(i) * 0.11f) * std::cos(float(j) * 0.07f) + noise(rng);
  f.updateRange();
  return f;
}

SunShadowParams baseParams() {
  SunShadowParams p;
  p.sunAngularRadius_deg = 0.8;  // wide penumbrae, so visibilities other than 0 and 1 are compared too
  p.threads = 2;
  return p;
}

std::vector<float> direct(const Heightfield& f, double azimuth_deg, double elevation_deg) {
  SunShadowParams p = baseParams();
  p.sunAzimuth_deg = azimuth_deg;
  p.sunElevation_deg = elevation_deg;
  std::vector<float> v(f.sampleCount());
  EXPECT_TRUE(computeSunShadows(f, p, {{}, v}).ok());
  return v;
}

// The map in the field's own layout (a transposed one, from an east–west sun, transposed back).
std::vector<float> copy(const RelitSunVisibility& m, const Heightfield& f) {
  if (!m.transposed) return {m.sunVisibility.begin(), m.sunVisibility.end()};
  std::vector<float> out(m.sunVisibility.size());
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i)
      out[std::size_t(j) * std::size_t(f.width()) + std::size_t(i)] =
          m.sunVisibility[std::size_t(i) * std::size_t(f.height()) + std::size_t(j)];
  return out;
}

// The transposed sweep interpolates the same terrain along mirrored lines: equal to the direct computation up
// to rounding (bake_shadow_test.cpp's transposition test holds the two kernels to 1e-4 in visibility).
void expectSameMap(const std::vector<float>& got, const std::vector<float>& want) {
  ASSERT_EQ(got.size(), want.size());
  float worst = 0.0f;
  for (std::size_t k = 0; k < got.size(); ++k) worst = std::max(worst, std::abs(got[k] - want[k]));
  EXPECT_LE(worst, 1e-4f);
}

TEST(SunRelighterTest, MapEqualsADirectComputation) {
  const Heightfield f = hills(97, 83, 1);
  SunRelighter relighter(f, baseParams());
  for (const auto& [az, el] : {std::pair{135.0, 12.0}, std::pair{250.0, 4.0}, std::pair{10.0, 30.0}}) {
    relighter.request(az, el);
    ASSERT_TRUE(relighter.waitIdle().ok());
    RelitSunVisibility m;
    ASSERT_TRUE(relighter.poll(m));
    EXPECT_EQ(m.sunAzimuth_deg, az);
    EXPECT_EQ(m.sunElevation_deg, el);
    ASSERT_EQ(m.sunVisibility.size(), f.sampleCount());
    const std::vector<float> want = direct(f, az, el);
    expectSameMap(copy(m, f), want);
    int penumbra = 0;
    for (const float v : want) penumbra += v > 0.0f && v < 1.0f;
    EXPECT_GT(penumbra, 0) << "azimuth " << az;
  }
}

TEST(SunRelighterTest, EastWestSunsSweepTheTransposedTerrain) {
  const Heightfield f = hills(97, 61, 4);  // not square: rows and columns must not be mixed up
  SunRelighter relighter(f, baseParams());
  for (const auto& [az, transposed] :
       {std::pair{90.0, true}, std::pair{250.0, true}, std::pair{110.0, true}, std::pair{200.0, false},
        std::pair{10.0, false}, std::pair{135.0, false}}) {
    relighter.request(az, 7.0);
    ASSERT_TRUE(relighter.waitIdle().ok());
    RelitSunVisibility m;
    ASSERT_TRUE(relighter.poll(m));
    EXPECT_EQ(m.transposed, transposed) << "azimuth " << az;
    expectSameMap(copy(m, f), direct(f, az, 7.0));
  }
}

TEST(SunRelighterTest, RapidRequestsEndWithTheNewestSun) {
  const Heightfield f = hills(129, 111, 2);
  SunRelighter relighter(f, baseParams());
  RelitSunVisibility m;
  std::uint64_t last_seen = 0;
  constexpr int kRequests = 60;
  for (int k = 1; k <= kRequests; ++k) {
    relighter.request(3.0 * k, 2.0 + 0.5 * k);
    // Whatever the render thread sees on the way is a finished map of some earlier request, in order.
    if (relighter.poll(m)) {
      EXPECT_GT(m.request, last_seen);
      EXPECT_LE(m.request, std::uint64_t(k));
      EXPECT_EQ(m.sunAzimuth_deg, 3.0 * double(m.request));
      last_seen = m.request;
    }
  }
  ASSERT_TRUE(relighter.waitIdle().ok());
  ASSERT_TRUE(relighter.poll(m));
  EXPECT_EQ(m.request, std::uint64_t(kRequests));
  EXPECT_EQ(m.sunAzimuth_deg, 3.0 * kRequests);
  expectSameMap(copy(m, f), direct(f, 3.0 * kRequests, 2.0 + 0.5 * kRequests));
  // Nothing new since: poll() says so rather than handing out the same map again or waiting.
  RelitSunVisibility untouched;
  EXPECT_FALSE(relighter.poll(untouched));
  EXPECT_TRUE(untouched.sunVisibility.empty());
}

TEST(SunRelighterTest, PollReturnsOnlyFinishedMapsAndTheHeldMapStaysIntact) {
  const Heightfield f = hills(101, 77, 3);
  SunRelighter relighter(f, baseParams());
  RelitSunVisibility held;
  // No request yet: nothing to hand out. (A poll that waited for a computation would never return here.)
  EXPECT_FALSE(relighter.poll(held));
  EXPECT_TRUE(relighter.waitIdle().ok());
  EXPECT_FALSE(relighter.poll(held));

  relighter.request(90.0, 6.0);
  ASSERT_TRUE(relighter.waitIdle().ok());
  ASSERT_TRUE(relighter.poll(held));
  const std::vector<float> first = direct(f, 90.0, 6.0);
  expectSameMap(copy(held, f), first);
  // The worker computes two more maps while the caller still holds the first: neither is written over it.
  relighter.request(200.0, 9.0);
  ASSERT_TRUE(relighter.waitIdle().ok());
  relighter.request(300.0, 15.0);
  ASSERT_TRUE(relighter.waitIdle().ok());
  expectSameMap(copy(held, f), first);
  EXPECT_NE(first, direct(f, 300.0, 15.0));  // else the check above could not tell the maps apart
  // The next poll hands out the newest of them, and the one finished between is skipped.
  RelitSunVisibility next;
  ASSERT_TRUE(relighter.poll(next));
  EXPECT_EQ(next.request, 3u);
  expectSameMap(copy(next, f), direct(f, 300.0, 15.0));
  EXPECT_NE(next.sunVisibility.data(), held.sunVisibility.data());
}

TEST(SunRelighterTest, BadParametersGiveTheErrorAndNoMap) {
  const Heightfield f = hills(40, 30, 4);
  SunRelighter relighter(f, baseParams());
  RelitSunVisibility m;
  for (const auto& [az, el] :
       {std::pair{std::numeric_limits<double>::quiet_NaN(), 10.0}, std::pair{0.0, 91.0},
        std::pair{std::numeric_limits<double>::infinity(), 5.0}}) {
    relighter.request(az, el);
    const Status st = relighter.waitIdle();
    ASSERT_FALSE(st.ok()) << az << " " << el;
    EXPECT_FALSE(st.error().message.empty());
    EXPECT_FALSE(relighter.status().ok());
    EXPECT_FALSE(relighter.poll(m));
  }
  // A good request afterwards works and clears the error.
  relighter.request(45.0, 20.0);
  EXPECT_TRUE(relighter.waitIdle().ok());
  EXPECT_TRUE(relighter.status().ok());
  ASSERT_TRUE(relighter.poll(m));
  expectSameMap(copy(m, f), direct(f, 45.0, 20.0));
  // A bad request after a good map leaves that map to be held; only the status changes.
  relighter.request(0.0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(relighter.waitIdle().ok());
  expectSameMap(copy(m, f), direct(f, 45.0, 20.0));
}

TEST(SunRelighterTest, DestructorWithWorkOutstandingReturns) {
  const Heightfield f = hills(513, 513, 5);
  // Destroyed right after requests: one may be running, the newest waiting. Both a hang and a crash fail.
  for (int round = 0; round < 4; ++round) {
    auto relighter = std::make_unique<SunRelighter>(f, baseParams());
    for (int k = 0; k < 5; ++k) relighter->request(40.0 * k, 10.0 + k);
    relighter.reset();
  }
  // Never asked for anything.
  { SunRelighter idle(f, baseParams()); }
  SUCCEED();
}

}  // namespace
}  // namespace krajina
