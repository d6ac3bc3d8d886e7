#include "krajina/core/sky_gradient.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/common.hpp>

namespace krajina {
namespace {

float smooth(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

SkyGradient skyGradientForSun(const glm::vec3& sun_direction) {
  const float elevation_deg =
      float(std::asin(std::clamp(sun_direction.y, -1.0f, 1.0f)) * 180.0 / std::numbers::pi);
  // day: sun well up; golden: the sun within ~10° of the horizon; night: below civil twilight (−6°).
  const float day = smooth(-4.0f, 12.0f, elevation_deg);
  const float golden = smooth(-6.0f, 1.0f, elevation_deg) * (1.0f - smooth(2.0f, 16.0f, elevation_deg));
  const float lit = smooth(-6.0f, 2.0f, elevation_deg);

  const glm::vec3 day_zenith(0.16f, 0.36f, 0.78f), day_horizon(0.62f, 0.74f, 0.90f);
  const glm::vec3 night_zenith(0.004f, 0.007f, 0.018f), night_horizon(0.012f, 0.018f, 0.035f);
  const glm::vec3 golden_horizon(0.95f, 0.52f, 0.26f), golden_zenith(0.20f, 0.26f, 0.50f);

  SkyGradient g;
  g.zenith = glm::mix(glm::mix(night_zenith, golden_zenith, lit), day_zenith, day);
  g.horizon = glm::mix(glm::mix(night_horizon, day_horizon, day), golden_horizon, golden * 0.85f);
  // Sunlight: white at noon, orange near the horizon (longer path through the air), gone below it.
  const glm::vec3 noon_sun(1.0f, 0.97f, 0.90f), low_sun(1.0f, 0.55f, 0.25f);
  g.sunColor =
      glm::mix(low_sun, noon_sun, smooth(0.0f, 25.0f, elevation_deg)) * smooth(-1.0f, 3.0f, elevation_deg);
  g.ambient =
      glm::mix(glm::vec3(0.015f, 0.02f, 0.035f), glm::vec3(0.16f, 0.20f, 0.27f), lit * (0.4f + 0.6f * day));
  return g;
}

}  // namespace krajina
