#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "krajina/core/camera.h"
#include "krajina/core/lod.h"
#include "krajina/core/views.h"

namespace krajina {
namespace {

glm::vec3 project(const glm::mat4& vp, const glm::vec3& rel) {
  const glm::vec4 c = vp * glm::vec4(rel, 1.0f);
  return glm::vec3(c) / c.w;
}

TEST(CameraTest, YawIsACompassHeading) {
  Camera c;
  c.yaw_deg = 0;
  EXPECT_NEAR(c.forward().z, -1.0, 1e-12);  // north
  c.yaw_deg = 90;
  EXPECT_NEAR(c.forward().x, 1.0, 1e-12);  // east
  EXPECT_NEAR(c.right().z, 1.0, 1e-12);    // facing east, right is south
  c.pitch_deg = 30;
  EXPECT_NEAR(c.forward().y, 0.5, 1e-12);
  EXPECT_NEAR(glm::length(c.up()), 1.0, 1e-12);
  EXPECT_GT(c.up().y, 0.0);
}

TEST(CameraTest, ReversedZMapsNearToOneAndFarTowardsZero) {
  Camera c;
  c.near_m = 0.1;
  const glm::mat4 vp = c.viewProjectionRelative(16.0f / 9.0f);
  EXPECT_NEAR(project(vp, {0, 0, -0.1f}).z, 1.0f, 1e-6f);
  EXPECT_NEAR(project(vp, {0, 0, -10000.0f}).z, 1e-5f, 1e-9f);
  // Monotonic: farther is smaller depth.
  EXPECT_GT(project(vp, {0, 0, -100.0f}).z, project(vp, {0, 0, -101.0f}).z);
}

TEST(CameraTest, DepthSeparatesSurfacesOneMetreApartAtTenKilometres) {
  // float depth at 10 km: 1e-5 with ~2^-24 relative precision -> resolvable steps far below a metre.
  Camera c;
  const glm::mat4 vp = c.viewProjectionRelative(1.0f);
  const float a = project(vp, {0, 0, -10000.0f}).z, b = project(vp, {0, 0, -10001.0f}).z;
  const float ulp = std::nextafter(a, 1.0f) - a;
  EXPECT_GT((a - b) / ulp, 100.0f);
}

TEST(CameraTest, ProjectionPutsForwardAtTheCentreAndUpAtTheTop) {
  Camera c;
  c.yaw_deg = 45;
  c.pitch_deg = -20;
  const glm::mat4 vp = c.viewProjectionRelative(2.0f);
  const glm::vec3 centre = project(vp, glm::vec3(c.forward() * 50.0));
  EXPECT_NEAR(centre.x, 0.0f, 1e-5f);
  EXPECT_NEAR(centre.y, 0.0f, 1e-5f);
  EXPECT_GT(project(vp, glm::vec3(c.forward() * 50.0 + c.up() * 5.0)).y, 0.1f);
  EXPECT_GT(project(vp, glm::vec3(c.forward() * 50.0 + c.right() * 5.0)).x, 0.05f);
}

TEST(CameraTest, TurnClampsPitchAndWrapsYaw) {
  Camera c;
  c.turn(-30, 200);
  EXPECT_DOUBLE_EQ(c.pitch_deg, 89.0);
  EXPECT_DOUBLE_EQ(c.yaw_deg, 330.0);
}

TEST(FrustumTest, BoxesInFrontBehindAndBeside) {
  Camera c;  // looks north (−z), 60° vertical fov
  const Frustum f = Frustum::fromViewProjection(c.viewProjectionRelative(1.0f));
  EXPECT_TRUE(f.intersectsBox({-1, -1, -20}, {1, 1, -10}));          // ahead
  EXPECT_FALSE(f.intersectsBox({-1, -1, 10}, {1, 1, 20}));           // behind
  EXPECT_FALSE(f.intersectsBox({50, -1, -20}, {60, 1, -10}));        // far to the right
  EXPECT_TRUE(f.intersectsBox({-100, -1, -20}, {100, 1, -10}));      // spans the view
  EXPECT_FALSE(f.intersectsBox({-1, -1, -0.05f}, {1, 1, -0.01f}));   // closer than the near plane
  EXPECT_TRUE(f.intersectsBox({-1, -1, -1e6f}, {1, 1, -1e6f + 1}));  // infinite far plane
  EXPECT_TRUE(f.containsPoint({0, 0, -5}));
  EXPECT_FALSE(f.containsPoint({0, 10, -5}));  // above the 30° half-angle
}

TEST(ViewsTest, DefaultAndFlightCamerasStayAboveTheTerrain) {
  Heightfield field(65, 65, 10.0f);
  for (int j = 0; j < 65; ++j)
    for (int i = 0; i < 65; ++i)
      field.at(i, j) = 100.0f * std::sin(float(i) * 0.2f) * std::cos(float(j) * 0.15f);
  field.updateRange();
  const Camera d = defaultCamera(field);
  EXPECT_GT(d.position_m.y, field.sampleBilinear(float(d.position_m.x), float(d.position_m.z)));
  EXPECT_LT(d.pitch_deg, 0.0);
  for (int f = 0; f < 100; ++f) {
    const Camera c = flightCamera(field, f, 100);
    EXPECT_GT(c.position_m.y, field.sampleBilinear(float(c.position_m.x), float(c.position_m.z)));
    const Camera again = flightCamera(field, f, 100);
    EXPECT_EQ(c.position_m, again.position_m);
  }
  EXPECT_NE(flightCamera(field, 0, 100).position_m, flightCamera(field, 10, 100).position_m);
}

}  // namespace
}  // namespace krajina

namespace krajina {
namespace {

TEST(HeightfieldTest, SamplingClampsAndSurvivesNaNCoordinates) {
  Heightfield f(3, 3, 2.0f, {0, 1, 2, 3, 4, 5, 6, 7, 8});
  EXPECT_FLOAT_EQ(f.sampleBilinear(1.0f, 1.0f), 2.0f);  // between 0, 1, 3, 4
  EXPECT_FLOAT_EQ(f.sampleBilinear(-50.0f, 100.0f), 6.0f);
  EXPECT_FLOAT_EQ(f.sampleBilinear(std::nanf(""), std::nanf("")), 0.0f);
  EXPECT_FLOAT_EQ(f.sampleNearest(std::nanf(""), 4.0f), 6.0f);
  EXPECT_FLOAT_EQ(f.sampleNearest(3.1f, 0.0f), 2.0f);
}

TEST(HeightfieldTest, PhysicalRangeRefusesAbsurdSpacingAndHeights) {
  Heightfield ok(2, 2, 10.0f, {0, 1, 2, 8848});
  EXPECT_TRUE(checkPhysicalRange(ok, "t").ok());
  Heightfield wide(2, 2, 3e37f, {0, 0, 0, 0});
  ASSERT_FALSE(checkPhysicalRange(wide, "wide.png").ok());
  EXPECT_NE(checkPhysicalRange(wide, "wide.png").error().message.find("wide.png: spacing"),
            std::string::npos);
  Heightfield tall(2, 2, 1.0f, {0, 0, 0, 3e38f});
  EXPECT_NE(checkPhysicalRange(tall, "t").error().message.find("sample (1, 1)"), std::string::npos);
  Heightfield nan(2, 2, 1.0f, {0, std::nanf(""), 0, 0});
  EXPECT_FALSE(checkPhysicalRange(nan, "t").ok());
}

}  // namespace
}  // namespace krajina
