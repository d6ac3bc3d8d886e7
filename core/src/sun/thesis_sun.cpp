// The thesis's sun (thesis §3.2 "Denní cyklus", class wSunLight) and the SunState built from angles.
//
// The thesis: the sun circles the world on one fixed circle, ignoring the seasons; the position is computed
// to whole minutes only (1440 positions a day), the direction by sin and cos of the angle on the circle;
// the colour is interpolated linearly between 12 colours chosen "by estimate", one every two hours, so that
// it does not jump every two hours. The circle's orientation and the colours are not given in the thesis:
// krajina's circle rises in the east at 06:00 and culminates in the south at noon (sun.h).
#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "krajina/core/sun.h"

namespace krajina {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSecondsPerDay = 86400.0;

double wrapDay(double time_of_day_s) {
  double t = std::fmod(time_of_day_s, kSecondsPerDay);
  if (t < 0.0) t += kSecondsPerDay;
  if (t >= kSecondsPerDay) t = 0.0;  // fmod of a tiny negative value, rounded
  return t;
}

}  // namespace

SunAngles anglesFromDirection(const glm::dvec3& d) {
  SunAngles a;
  a.elevation_deg = std::asin(std::clamp(d.y, -1.0, 1.0)) * (180.0 / kPi);
  double azimuth_deg = std::atan2(d.x, -d.z) * (180.0 / kPi);  // north −z, east +x
  if (azimuth_deg < 0.0) azimuth_deg += 360.0;
  a.azimuth_deg = azimuth_deg >= 360.0 ? 0.0 : azimuth_deg;
  return a;
}

glm::vec3 directionFromAngles(double azimuth_deg, double elevation_deg) {
  const double azimuth = azimuth_deg * (kPi / 180.0);
  const double elevation = elevation_deg * (kPi / 180.0);
  const double horizontal = std::cos(elevation);
  // North is −z and east +x, so azimuth A (from north through east) points at (sin A, ·, −cos A).
  return glm::vec3(float(horizontal * std::sin(azimuth)), float(std::sin(elevation)),
                   float(-horizontal * std::cos(azimuth)));
}

SunState sunStateFromAngles(double azimuth_deg, double elevation_deg, glm::vec3 color) {
  SunState state;
  state.direction = directionFromAngles(azimuth_deg, elevation_deg);
  state.color = color;
  state.elevation_deg = elevation_deg;
  double azimuth = std::fmod(azimuth_deg, 360.0);
  if (azimuth < 0.0) azimuth += 360.0;
  state.azimuth_deg = azimuth >= 360.0 ? 0.0 : azimuth;
  return state;
}

int thesisSunMinute(double time_of_day_s) {
  const int minute = int(std::floor(wrapDay(time_of_day_s) / 60.0));
  return minute > 1439 ? 1439 : minute;
}

glm::vec3 thesisSunColor(double time_of_day_s, const std::array<glm::vec3, 12>& colors) {
  const double slot = wrapDay(time_of_day_s) / 7200.0;  // 0..12, one slot per two hours
  int lower = int(std::floor(slot));
  if (lower > 11) lower = 11;
  const int upper = (lower + 1) % 12;  // 22:00 blends towards the 00:00 colour
  const auto f = float(slot - lower);
  return colors[std::size_t(lower)] * (1.0f - f) + colors[std::size_t(upper)] * f;
}

SunState thesisSun(double time_of_day_s, const ThesisSunParams& params) {
  assert(params.culmination_elevation_deg > 0.0 && params.culmination_elevation_deg <= 90.0);
  // Angle on the circle from noon: −90° at 06:00 (east), 0° at noon (south, highest), 180° at midnight.
  const double minute = thesisSunMinute(time_of_day_s);
  const double angle = 2.0 * kPi * (minute - 720.0) / 1440.0;
  const double culmination = params.culmination_elevation_deg * (kPi / 180.0);
  // The circle spans east (+x) and the noon direction (south +z tilted up by the culmination elevation).
  const double x = -std::sin(angle);
  const double y = std::cos(angle) * std::sin(culmination);
  const double z = std::cos(angle) * std::cos(culmination);

  SunState state;
  state.direction = glm::vec3(float(x), float(y), float(z));
  state.color = thesisSunColor(time_of_day_s, params.colors);
  const SunAngles angles = anglesFromDirection({x, y, z});
  state.elevation_deg = angles.elevation_deg;
  state.azimuth_deg = angles.azimuth_deg;
  return state;
}

}  // namespace krajina
