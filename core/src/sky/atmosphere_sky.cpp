// Physically based atmosphere, CPU reference: the sky-view LUT (Hillaire 2020 §5.3, its non-linear
// latitude mapping), panoramas and sky irradiance from it, and the sun's colour from the transmittance.
// Formulas in atmosphere.h.
//
// Sections: [Sky-view LUT] [Sun]
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

#include "krajina/core/atmosphere.h"

namespace krajina {

// ------------------------------------------------------------------------------------- [Sky-view LUT]

namespace {

// β (the planet's angular radius seen from r) and Z = π − β (the zenith angle of the grazing ray).
void horizonAngles(const AtmosphereParams& p, double r, double& beta, double& zenith_horizon) {
  const double rho = std::sqrt(std::max(r * r - p.bottom_radius_m * p.bottom_radius_m, 0.0));
  beta = std::acos(std::clamp(rho / r, -1.0, 1.0));
  zenith_horizon = std::numbers::pi - beta;
}

double skyViewRadius(const AtmosphereParams& p, double altitude_m) {
  return p.bottom_radius_m + std::clamp(altitude_m, 0.0, p.top_radius_m - p.bottom_radius_m - 1.0);
}

}  // namespace

glm::dvec2 skyViewLutUnitFromView(const AtmosphereParams& p, double r, double view_zenith_cos,
                                  double cos_view_sun_azimuth) {
  double beta = 0.0, zenith_horizon = 0.0;
  horizonAngles(p, r, beta, zenith_horizon);
  const double theta = std::acos(std::clamp(view_zenith_cos, -1.0, 1.0));
  const double v = theta < zenith_horizon
                       ? 0.5 * (1.0 - std::sqrt(std::max(0.0, 1.0 - theta / zenith_horizon)))
                       : 0.5 + 0.5 * std::sqrt(std::clamp((theta - zenith_horizon) / beta, 0.0, 1.0));
  const double u = std::sqrt(std::clamp(0.5 - 0.5 * cos_view_sun_azimuth, 0.0, 1.0));
  return {u, v};
}

void skyViewLutViewFromUnit(const AtmosphereParams& p, double r, glm::dvec2 unit, double& view_zenith_cos,
                            double& cos_view_sun_azimuth) {
  double beta = 0.0, zenith_horizon = 0.0;
  horizonAngles(p, r, beta, zenith_horizon);
  double theta = 0.0;
  if (unit.y < 0.5) {
    const double c = 1.0 - 2.0 * unit.y;
    theta = zenith_horizon * (1.0 - c * c);
  } else {
    const double c = 2.0 * unit.y - 1.0;
    theta = zenith_horizon + beta * c * c;
  }
  view_zenith_cos = std::cos(theta);
  cos_view_sun_azimuth = 1.0 - 2.0 * unit.x * unit.x;
}

SkyViewLut buildSkyViewLut(const Atmosphere& a, double altitude_m, const glm::dvec3& sun_dir, int width,
                           int height, int steps) {
  assert(width >= 2 && height >= 2);
  const AtmosphereParams& p = a.params;
  SkyViewLut sky;
  const double r = skyViewRadius(p, altitude_m);
  sky.altitude_m = r - p.bottom_radius_m;
  sky.sun_direction = glm::normalize(sun_dir);
  const double mu_s = std::clamp(sky.sun_direction.y, -1.0, 1.0);
  const glm::dvec3 sun_local(std::sqrt(1.0 - mu_s * mu_s), mu_s, 0.0);
  sky.lut = Lut2D{width, height, std::vector<glm::dvec3>(std::size_t(width) * std::size_t(height))};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double mu = 0.0, cos_phi = 0.0;
      skyViewLutViewFromUnit(p, r, {double(x) / double(width - 1), double(y) / double(height - 1)}, mu,
                             cos_phi);
      const double sin_theta = std::sqrt(std::max(0.0, 1.0 - mu * mu));
      const double sin_phi = std::sqrt(std::max(0.0, 1.0 - cos_phi * cos_phi));
      const glm::dvec3 dir(sin_theta * cos_phi, mu, sin_theta * sin_phi);
      sky.lut.texels[std::size_t(y) * std::size_t(width) + std::size_t(x)] =
          integrateScattering(a, sky.altitude_m, dir, sun_local, std::numeric_limits<double>::infinity(),
                              steps)
              .radiance;
    }
  }
  return sky;
}

namespace {

glm::dvec3 sampleLocal(const SkyViewLut& sky, const AtmosphereParams& p, double mu, double cos_phi) {
  return sky.lut.sample(skyViewLutUnitFromView(p, p.bottom_radius_m + sky.altitude_m, mu, cos_phi));
}

}  // namespace

glm::dvec3 sampleSkyViewLut(const SkyViewLut& sky, const AtmosphereParams& p, const glm::dvec3& view_dir) {
  const glm::dvec3 v = glm::normalize(view_dir);
  const double view_h = std::hypot(v.x, v.z);
  const double sun_h = std::hypot(sky.sun_direction.x, sky.sun_direction.z);
  double cos_phi = 1.0;
  if (view_h > 1e-9 && sun_h > 1e-9) {
    cos_phi = (v.x * sky.sun_direction.x + v.z * sky.sun_direction.z) / (view_h * sun_h);
  }
  return sampleLocal(sky, p, v.y, cos_phi);
}

void renderSkyPanorama(const SkyViewLut& sky, const AtmosphereParams& p, int width, int height,
                       std::span<glm::vec3> out) {
  assert(out.size() == std::size_t(width) * std::size_t(height));
  const double deg = std::numbers::pi / 180.0;
  for (int y = 0; y < height; ++y) {
    const double elevation = (90.0 - (double(y) + 0.5) / double(height) * 180.0) * deg;
    for (int x = 0; x < width; ++x) {
      const double azimuth = (double(x) + 0.5) / double(width) * 360.0 * deg;
      // From north (−z) eastward (+x), as directionFromAngles in sun.h.
      const glm::dvec3 dir(std::cos(elevation) * std::sin(azimuth), std::sin(elevation),
                           -std::cos(elevation) * std::cos(azimuth));
      out[std::size_t(y) * std::size_t(width) + std::size_t(x)] = glm::vec3(sampleSkyViewLut(sky, p, dir));
    }
  }
}

glm::dvec3 skyIrradiance(const SkyViewLut& sky, const AtmosphereParams& p, int n) {
  assert(n > 0);
  glm::dvec3 sum(0.0);
  for (int i = 0; i < n; ++i) {
    const double mu = (double(i) + 0.5) / double(n);
    for (int j = 0; j < 2 * n; ++j) {
      const double phi = (double(j) + 0.5) / double(2 * n) * 2.0 * std::numbers::pi;
      sum += sampleLocal(sky, p, mu, std::cos(phi)) * mu;
    }
  }
  // Cell area in (cos θ, φ): (1/n)·(2π/2n).
  return sum * (std::numbers::pi / double(n * n));
}

// ---------------------------------------------------------------------------------------------- [Sun]

glm::vec3 sunColorFromTransmittance(const AtmosphereParams& p, double sun_elevation_deg, double altitude_m) {
  const double deg = std::numbers::pi / 180.0;
  const double r = p.bottom_radius_m + std::clamp(altitude_m, 0.0, p.top_radius_m - p.bottom_radius_m);
  const double depression = std::acos(std::min(1.0, p.bottom_radius_m / r));
  const double elevation = sun_elevation_deg * deg;
  // Fraction of the disc above the horizon: the area above a chord at signed distance x (in disc radii)
  // below the centre is (acos(c) − c·sqrt(1 − c²)) / π with c = −x.
  const double x = (elevation + depression) / (p.sun_angular_radius_deg * deg);
  if (x <= -1.0) return glm::vec3(0.0f);
  const double c = -std::min(x, 1.0);
  const double visible = (std::acos(c) - c * std::sqrt(std::max(0.0, 1.0 - c * c))) / std::numbers::pi;
  // Where the disc is cut, the ray just above the grazing one (1e-9 rad, clear of the ground test's
  // rounding) stands for the visible part.
  const double mu = std::max(std::sin(elevation), -std::sin(depression) + 1e-9);
  return glm::vec3(transmittanceToTop(p, r, mu) * visible);
}

double solarDiscRadiance(const AtmosphereParams& p) {
  const double alpha = p.sun_angular_radius_deg * std::numbers::pi / 180.0;
  return 1.0 / (2.0 * std::numbers::pi * (1.0 - std::cos(alpha)));
}

}  // namespace krajina
