#include <gtest/gtest.h>

#include "krajina/core/sky_gradient.h"
#include "krajina/core/sun.h"

namespace krajina {
namespace {

float luminance(const glm::vec3& c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

TEST(SkyGradientTest, NoonZenithIsBluerThanItsHorizon) {
  const SkyGradient g = skyGradientForSun(directionFromAngles(180, 60));
  EXPECT_GT(g.zenith.z / g.zenith.x, g.horizon.z / g.horizon.x);
  EXPECT_GT(luminance(g.sunColor), 0.9f);
}

TEST(SkyGradientTest, SunsetHorizonIsRedderThanNoonAndNightIsDarkest) {
  const SkyGradient noon = skyGradientForSun(directionFromAngles(180, 60));
  const SkyGradient sunset = skyGradientForSun(directionFromAngles(270, 2));
  const SkyGradient night = skyGradientForSun(directionFromAngles(0, -30));
  EXPECT_GT(sunset.horizon.x / sunset.horizon.z, noon.horizon.x / noon.horizon.z);
  EXPECT_GT(sunset.sunColor.x / sunset.sunColor.z, noon.sunColor.x / noon.sunColor.z);
  EXPECT_LT(luminance(night.zenith), luminance(sunset.zenith));
  EXPECT_LT(luminance(night.horizon), luminance(sunset.horizon));
  EXPECT_EQ(night.sunColor, glm::vec3(0.0f));
  EXPECT_GT(luminance(night.ambient), 0.0f);  // hills stay faintly visible at night
}

}  // namespace
}  // namespace krajina
