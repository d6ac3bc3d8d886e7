#include "krajina/core/views.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace krajina {
namespace {

// The highest terrain within `radius_m` of (x, z), on a coarse 5x5 pattern: keeps the camera above nearby
// hills.
float clearanceBase(const Heightfield& field, double x, double z, double radius_m) {
  float h = field.sampleBilinear(float(x), float(z));
  for (int dj = -2; dj <= 2; ++dj)
    for (int di = -2; di <= 2; ++di)
      h = std::max(h, field.sampleBilinear(float(x + di * radius_m / 2), float(z + dj * radius_m / 2)));
  return h;
}

}  // namespace

Camera defaultCamera(const Heightfield& field) {
  Camera c;
  const double ex = field.extentX(), ez = field.extentZ();
  const double x = 0.5 * ex, z = 0.94 * ez;
  const double extent = std::min(ex, ez);
  c.position_m = {x, clearanceBase(field, x, z, 0.03 * extent) + 0.04 * extent, z};
  c.yaw_deg = 0.0;  // north
  c.pitch_deg = -12.0;
  c.fovY_deg = 60.0;
  return c;
}

Camera flightCamera(const Heightfield& field, int frame, int frame_count) {
  const double ex = field.extentX(), ez = field.extentZ();
  const double extent = std::min(ex, ez);
  const double t = frame_count > 0 ? double(frame) / double(frame_count) : 0.0;
  const double angle = 2.0 * 2.0 * std::numbers::pi * t;  // two laps
  const double radius = 0.3 * extent;
  const double x = 0.5 * ex + radius * std::sin(angle);
  const double z = 0.5 * ez - radius * std::cos(angle);
  Camera c;
  // Travel direction of the counter-clockwise-from-north circle, as a compass heading, plus a swing.
  const double travel_deg = std::fmod(angle * 180.0 / std::numbers::pi + 90.0, 360.0);
  c.yaw_deg = std::fmod(travel_deg + 60.0 * std::sin(3.0 * angle) + 360.0, 360.0);
  c.pitch_deg = -10.0 + 5.0 * std::sin(2.0 * angle);
  c.position_m = {x, clearanceBase(field, x, z, 0.02 * extent) + 0.02 * extent, z};
  return c;
}

}  // namespace krajina
