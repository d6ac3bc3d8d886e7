// first_view.h: the coverage estimate, the area of most relief, the camera's clearance, the fog and aerial
// rules.
#include "krajina/core/first_view.h"

#include <gtest/gtest.h>

#include <cmath>

#include "krajina/core/views.h"

namespace krajina {
namespace {

// A flat map with one cone-shaped mountain centred at (cx, cz) (fractions of the extent).
Heightfield mountainAt(int n, float spacing_m, double cx, double cz, float peak_m) {
  Heightfield f(n, n, spacing_m);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double d = std::hypot(double(i) / (n - 1) - cx, double(j) / (n - 1) - cz);
      f.at(i, j) = 100.0f + peak_m * float(std::max(0.0, 1.0 - d / 0.12));
    }
  f.updateRange();
  return f;
}

TEST(FirstViewTest, CoverageCountsRaysThatHitTheMap) {
  const Heightfield f = mountainAt(129, 100.0f, 0.5, 0.5, 500.0f);
  Camera down;
  down.position_m = {6400.0, 2000.0, 6400.0};
  down.pitch_deg = -89.0;
  EXPECT_DOUBLE_EQ(terrainCoverage(f, down, 16.0 / 9.0), 1.0);
  Camera up = down;
  up.pitch_deg = 60.0;
  EXPECT_DOUBLE_EQ(terrainCoverage(f, up, 16.0 / 9.0), 0.0);
  Camera level = down;  // level, above the highest point: the lower half of the frame sees the map
  level.pitch_deg = 0.0;
  level.position_m.y = 700.0;
  const double half = terrainCoverage(f, level, 16.0 / 9.0, 24, 14);
  EXPECT_GT(half, 0.3);
  EXPECT_LE(half, 0.5);
  Camera outside = down;  // looking down, but off the map
  outside.position_m.x = -50000.0;
  EXPECT_DOUBLE_EQ(terrainCoverage(f, outside, 16.0 / 9.0), 0.0);
  EXPECT_DOUBLE_EQ(terrainCoverage(Heightfield(), down, 1.0), 0.0);
}

TEST(FirstViewTest, LooksAtTheAreaOfMostReliefFromAHeightScaledToIt) {
  for (const float spacing_m : {10.0f, 100.0f, 1000.0f}) {  // 1.3 km, 13 km and 128 km maps
    const Heightfield f = mountainAt(129, spacing_m, 0.8, 0.25, 50.0f * spacing_m);
    const FirstView v = firstView(f);
    // The target lies on the mountain's quarter of the map, not at the centre.
    EXPECT_NEAR(v.target_m.x / f.extentX(), 0.8, 0.15) << spacing_m;
    EXPECT_NEAR(v.target_m.z / f.extentZ(), 0.25, 0.15) << spacing_m;
    EXPECT_GT(v.relief_m, 0.5 * 50.0 * spacing_m);
    // Oblique, above the terrain, and at a distance that scales with the map (not with its altitude).
    EXPECT_LT(v.camera.pitch_deg, -20.0);
    EXPECT_GT(v.camera.pitch_deg, -50.0);
    EXPECT_GT(v.camera.position_m.y,
              f.sampleBilinear(float(v.camera.position_m.x), float(v.camera.position_m.z)));
    const double distance = glm::length(v.camera.position_m - v.target_m);
    EXPECT_GT(distance, 0.1 * f.extentX()) << spacing_m;
    EXPECT_LT(distance, 1.0 * f.extentX()) << spacing_m;
    EXPECT_GE(v.coverage, 0.6) << spacing_m;
    // Deterministic.
    const FirstView again = firstView(f);
    EXPECT_EQ(again.camera.position_m, v.camera.position_m);
    EXPECT_EQ(again.camera.yaw_deg, v.camera.yaw_deg);
  }
}

TEST(FirstViewTest, CoversMoreOfTheFrameThanTheFormerDefaultOnALargeMap) {
  const Heightfield f = mountainAt(257, 1000.0f, 0.3, 0.6, 3000.0f);  // 256 km
  const double aspect = 16.0 / 9.0;
  const double chosen = terrainCoverage(f, firstView(f, aspect).camera, aspect);
  EXPECT_GE(chosen, 0.9);
  EXPECT_GT(chosen, terrainCoverage(f, defaultCamera(f), aspect));
}

// --yaw / --pitch without --camera: the first view turned about its target. Turned in place instead, a
// camera on the mountain's east side looking west over a map edge behind it sees the ground beyond the map.
TEST(FirstViewTest, ATurnedFirstViewStillLooksAtItsTarget) {
  const Heightfield f = mountainAt(129, 100.0f, 0.85, 0.5, 3000.0f);  // near the east edge
  const double aspect = 16.0 / 9.0;
  const FirstView v = firstView(f, aspect);
  ASSERT_GT(v.distance_m, 0.0);
  for (const double yaw : {0.0, 90.0, 180.0, 270.0}) {
    for (const double pitch : {-20.0, -40.0}) {
      const Camera c = firstViewFacing(f, v, yaw, pitch);
      EXPECT_EQ(c.yaw_deg, yaw);
      EXPECT_EQ(c.pitch_deg, pitch);
      EXPECT_EQ(c.fovY_deg, v.camera.fovY_deg);
      // On the line through the target, at the first view's distance, unless lifted above the ground
      // (then straight above that point).
      const glm::dvec3 orbit = v.target_m - v.distance_m * c.forward();
      EXPECT_NEAR(c.position_m.x, orbit.x, 1e-6);
      EXPECT_NEAR(c.position_m.z, orbit.z, 1e-6);
      EXPECT_GE(c.position_m.y, orbit.y);
      if (c.position_m.x >= 0.0 && c.position_m.x <= f.extentX() && c.position_m.z >= 0.0 &&
          c.position_m.z <= f.extentZ()) {
        EXPECT_GT(c.position_m.y, f.sampleBilinear(float(c.position_m.x), float(c.position_m.z)));
      }
      // The mountain is in the frame from every side.
      EXPECT_GE(terrainCoverage(f, c, aspect), 0.5) << yaw << " " << pitch;
    }
  }
  Camera in_place = v.camera;  // what --yaw 90 did before: the first view's camera, turned where it stands
  in_place.yaw_deg = std::fmod(v.camera.yaw_deg + 180.0, 360.0);
  EXPECT_LT(terrainCoverage(f, in_place, aspect),
            terrainCoverage(f, firstViewFacing(f, v, in_place.yaw_deg, v.camera.pitch_deg), aspect));
}

TEST(FirstViewTest, FogAndAerialRulesFollowTheExtent) {
  const Heightfield builtin(1025, 1025, 10.0f);  // the built-in map's 10.24 km
  EXPECT_NEAR(fogDensityForExtent(builtin), 7.8125e-5, 1e-9);
  EXPECT_DOUBLE_EQ(aerialDistanceScaleForExtent(builtin), 1.0);
  const Heightfield wide(1201, 601, 250.0f);  // 300 km by 150 km
  EXPECT_NEAR(fogDensityForExtent(wide), 0.8 / 300000.0, 1e-12);
  EXPECT_NEAR(aerialDistanceScaleForExtent(wide), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(fogDensityForExtent(Heightfield()), 0.0);
  EXPECT_DOUBLE_EQ(aerialDistanceScaleForExtent(Heightfield()), 1.0);
}

}  // namespace
}  // namespace krajina
