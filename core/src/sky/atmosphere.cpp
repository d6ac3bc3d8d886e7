// Physically based atmosphere, CPU reference: the medium, transmittance, the transmittance and
// multiple-scattering LUTs and the ray march shared by the multiple-scattering LUT and the sky.
// S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere Rendering Technique", EGSR 2020, §4–5;
// E. Bruneton, "Precomputed Atmospheric Scattering: a New Implementation" (2017): Earth parameters and the
// transmittance-LUT parameterisation. The formulas are written out in atmosphere.h.
//
// Sections: [Medium] [Geometry] [Transmittance] [LUT storage] [Transmittance LUT] [Ray march]
//           [Multiple scattering] [Atmosphere] [Scattering along a ray]
#include "krajina/core/atmosphere.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/exponential.hpp>
#include <glm/geometric.hpp>

namespace krajina {

// -------------------------------------------------------------------------------------------- [Medium]

MediumSample sampleMedium(const AtmosphereParams& p, double altitude_m) {
  const double h = std::max(altitude_m, 0.0);
  const double rayleigh_density = std::exp(-h / p.rayleigh_scale_height_m);
  const double mie_density = std::exp(-h / p.mie_scale_height_m);
  const double ozone_density =
      std::max(0.0, h < p.ozone_peak_m ? (h - p.ozone_bottom_m) / (p.ozone_peak_m - p.ozone_bottom_m)
                                       : (p.ozone_top_m - h) / (p.ozone_top_m - p.ozone_peak_m));
  MediumSample m;
  m.rayleigh_scattering = p.rayleigh_scattering_per_m * rayleigh_density;
  m.mie_scattering = glm::dvec3(p.mie_scattering_per_m * mie_density);
  m.extinction = m.rayleigh_scattering + glm::dvec3(p.mie_extinction_per_m * mie_density) +
                 p.ozone_absorption_per_m * ozone_density;
  return m;
}

double rayleighPhase(double nu) {
  return 3.0 / (16.0 * std::numbers::pi) * (1.0 + nu * nu);
}

double miePhase(double nu, double g) {
  const double g2 = g * g;
  const double k = 3.0 / (8.0 * std::numbers::pi) * (1.0 - g2) / (2.0 + g2);
  return k * (1.0 + nu * nu) / std::pow(1.0 + g2 - 2.0 * g * nu, 1.5);
}

// ------------------------------------------------------------------------------------------ [Geometry]

bool rayIntersectsGround(const AtmosphereParams& p, double r, double mu) {
  return mu < 0.0 && r * r * (mu * mu - 1.0) + p.bottom_radius_m * p.bottom_radius_m >= 0.0;
}

double distanceToTop(const AtmosphereParams& p, double r, double mu) {
  const double disc = r * r * (mu * mu - 1.0) + p.top_radius_m * p.top_radius_m;
  return std::max(0.0, -r * mu + std::sqrt(std::max(disc, 0.0)));
}

double distanceToGround(const AtmosphereParams& p, double r, double mu) {
  const double disc = r * r * (mu * mu - 1.0) + p.bottom_radius_m * p.bottom_radius_m;
  return std::max(0.0, -r * mu - std::sqrt(std::max(disc, 0.0)));
}

// ------------------------------------------------------------------------------------- [Transmittance]

namespace {

// exp(−∫ extinction) to the top, whether or not the ray passes through the ground (LUT texels at the
// grazing column and the sun at the horizon need the ray that just touches it).
glm::dvec3 transmittanceIgnoringGround(const AtmosphereParams& p, double r, double mu, int steps) {
  assert(steps > 0);
  const double d = distanceToTop(p, r, mu);
  const double dt = d / double(steps);
  glm::dvec3 depth(0.0);
  for (int k = 0; k < steps; ++k) {
    const double t = (double(k) + 0.5) * dt;
    const double r_t = std::sqrt(r * r + t * t + 2.0 * r * mu * t);
    depth += sampleMedium(p, r_t - p.bottom_radius_m).extinction;
  }
  return glm::exp(-depth * dt);
}

}  // namespace

glm::dvec3 transmittanceToTop(const AtmosphereParams& p, double r, double mu, int steps) {
  if (rayIntersectsGround(p, r, mu)) return glm::dvec3(0.0);
  return transmittanceIgnoringGround(p, std::min(r, p.top_radius_m), mu, steps);
}

// --------------------------------------------------------------------------------------- [LUT storage]

double textureCoordFromUnit(double unit, int n) {
  return (0.5 + unit * double(n - 1)) / double(n);
}

double unitFromTextureCoord(double texture_coord, int n) {
  return (texture_coord * double(n) - 0.5) / double(n - 1);
}

glm::dvec3 Lut2D::sample(glm::dvec2 unit) const {
  assert(width >= 2 && height >= 2 && texels.size() == std::size_t(width) * std::size_t(height));
  const double x = std::clamp(unit.x, 0.0, 1.0) * double(width - 1);
  const double y = std::clamp(unit.y, 0.0, 1.0) * double(height - 1);
  const int x0 = std::min(int(x), width - 2), y0 = std::min(int(y), height - 2);
  const double fx = x - double(x0), fy = y - double(y0);
  const glm::dvec3 bottom = at(x0, y0) * (1.0 - fx) + at(x0 + 1, y0) * fx;
  const glm::dvec3 top = at(x0, y0 + 1) * (1.0 - fx) + at(x0 + 1, y0 + 1) * fx;
  return bottom * (1.0 - fy) + top * fy;
}

std::vector<float> Lut2D::rgbaFloats() const {
  std::vector<float> out;
  out.reserve(texels.size() * 4);
  for (const glm::dvec3& t : texels) out.insert(out.end(), {float(t.x), float(t.y), float(t.z), 1.0f});
  return out;
}

// --------------------------------------------------------------------------------- [Transmittance LUT]

glm::dvec2 transmittanceLutUnitFromRMu(const AtmosphereParams& p, double r, double mu) {
  const double bottom2 = p.bottom_radius_m * p.bottom_radius_m;
  r = std::clamp(r, p.bottom_radius_m, p.top_radius_m);
  const double h = std::sqrt(p.top_radius_m * p.top_radius_m - bottom2);
  const double rho = std::sqrt(std::max(r * r - bottom2, 0.0));
  const double d = distanceToTop(p, r, mu);
  const double d_min = p.top_radius_m - r, d_max = rho + h;
  const double x_mu = d_max > d_min ? (d - d_min) / (d_max - d_min) : 0.0;
  return {x_mu, rho / h};
}

void transmittanceLutRMuFromUnit(const AtmosphereParams& p, glm::dvec2 unit, double& r, double& mu) {
  const double bottom2 = p.bottom_radius_m * p.bottom_radius_m;
  const double h = std::sqrt(p.top_radius_m * p.top_radius_m - bottom2);
  const double rho = h * unit.y;
  r = std::sqrt(rho * rho + bottom2);
  const double d_min = p.top_radius_m - r, d_max = rho + h;
  const double d = d_min + unit.x * (d_max - d_min);
  mu = d == 0.0 ? 1.0 : std::clamp((h * h - rho * rho - d * d) / (2.0 * r * d), -1.0, 1.0);
}

Lut2D buildTransmittanceLut(const AtmosphereParams& p, int width, int height, int steps) {
  assert(width >= 2 && height >= 2);
  Lut2D lut{width, height, std::vector<glm::dvec3>(std::size_t(width) * std::size_t(height))};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double r = 0.0, mu = 0.0;
      transmittanceLutRMuFromUnit(p, {double(x) / double(width - 1), double(y) / double(height - 1)}, r, mu);
      lut.texels[std::size_t(y) * std::size_t(width) + std::size_t(x)] =
          transmittanceIgnoringGround(p, r, mu, steps);
    }
  }
  return lut;
}

glm::dvec3 sampleTransmittanceLut(const Lut2D& lut, const AtmosphereParams& p, double r, double mu) {
  r = std::clamp(r, p.bottom_radius_m, p.top_radius_m);
  if (rayIntersectsGround(p, r, mu)) return glm::dvec3(0.0);
  return lut.sample(transmittanceLutUnitFromRMu(p, r, mu));
}

// ---------------------------------------------------------------------------------------- [Ray march]

namespace {

struct MarchResult {
  glm::dvec3 radiance{0.0};
  glm::dvec3 transmittance{1.0};
  glm::dvec3 scattering_as_one{0.0};  // f': ∫ T·σ_s dt, for f_ms
};

// (1 − exp(−σ_t·Δt)) / σ_t per channel, the integral of the segment's transmittance from its start.
glm::dvec3 segmentIntegral(const glm::dvec3& extinction, const glm::dvec3& segment_transmittance, double dt) {
  glm::dvec3 out;
  for (int c = 0; c < 3; ++c) {
    out[c] = extinction[c] * dt > 1e-12 ? (1.0 - segment_transmittance[c]) / extinction[c] : dt;
  }
  return out;
}

// Hillaire's IntegrateScatteredLuminance. origin is relative to the planet's centre; dir and sun are unit.
// multi_scattering_lut == nullptr: the multiple-scattering LUT pass (isotropic phase, ground bounce, f').
MarchResult march(const AtmosphereParams& p, const Lut2D& transmittance_lut,
                  const Lut2D* multi_scattering_lut, glm::dvec3 origin, const glm::dvec3& dir,
                  const glm::dvec3& sun, double max_distance, int steps) {
  assert(steps > 0);
  MarchResult out;
  double r = glm::length(origin);
  double mu = glm::dot(origin, dir) / r;
  if (r > p.top_radius_m) {  // outside: move to where the ray enters the atmosphere
    const double disc = r * r * (mu * mu - 1.0) + p.top_radius_m * p.top_radius_m;
    if (mu >= 0.0 || disc < 0.0) return out;
    const double t_entry = -r * mu - std::sqrt(disc);
    if (t_entry >= max_distance) return out;
    origin += dir * t_entry;
    max_distance -= t_entry;
    r = p.top_radius_m;
    mu = glm::dot(origin, dir) / glm::length(origin);
  }
  const bool hits_ground = rayIntersectsGround(p, r, mu);
  const double t_boundary = hits_ground ? distanceToGround(p, r, mu) : distanceToTop(p, r, mu);
  const double t_max = std::max(0.0, std::min(t_boundary, max_distance));

  const bool isotropic = multi_scattering_lut == nullptr;
  const double nu = glm::dot(dir, sun);
  const double rayleigh_phase = isotropic ? kIsotropicPhase : rayleighPhase(nu);
  const double mie_phase = isotropic ? kIsotropicPhase : miePhase(nu, p.mie_g);
  double t_prev = 0.0;
  for (int k = 0; k < steps && t_max > 0.0; ++k) {
    const double s = double(k + 1) / double(steps);
    const double t_next = t_max * s * s;
    const double dt = t_next - t_prev;
    const glm::dvec3 pos = origin + dir * (0.5 * (t_prev + t_next));
    t_prev = t_next;

    const double r_p = glm::length(pos);
    const double mu_s = glm::dot(pos, sun) / r_p;
    const MediumSample m = sampleMedium(p, r_p - p.bottom_radius_m);
    const glm::dvec3 sun_transmittance = sampleTransmittanceLut(transmittance_lut, p, r_p, mu_s);
    glm::dvec3 source =
        sun_transmittance * (m.rayleigh_scattering * rayleigh_phase + m.mie_scattering * mie_phase);
    if (!isotropic) source += m.scattering() * sampleMultiScatteringLut(*multi_scattering_lut, p, r_p, mu_s);

    const glm::dvec3 segment_transmittance = glm::exp(-m.extinction * dt);
    const glm::dvec3 integral = segmentIntegral(m.extinction, segment_transmittance, dt);
    out.radiance += out.transmittance * source * integral;
    out.scattering_as_one += out.transmittance * m.scattering() * integral;
    out.transmittance *= segment_transmittance;
  }
  if (isotropic && hits_ground && t_boundary <= max_distance) {  // light reflected by the Lambertian ground
    const glm::dvec3 ground = origin + dir * t_boundary;
    const glm::dvec3 up = ground / glm::length(ground);
    const double mu_s = glm::dot(up, sun);
    const glm::dvec3 sun_transmittance =
        sampleTransmittanceLut(transmittance_lut, p, p.bottom_radius_m, mu_s);
    out.radiance +=
        out.transmittance * sun_transmittance * std::max(mu_s, 0.0) * p.ground_albedo / std::numbers::pi;
  }
  return out;
}

}  // namespace

// ------------------------------------------------------------------------------ [Multiple scattering]

glm::dvec3 multipleScattering(const AtmosphereParams& p, const Lut2D& transmittance_lut, double r,
                              double mu_s, int sqrt_directions, int steps) {
  assert(sqrt_directions > 0);
  mu_s = std::clamp(mu_s, -1.0, 1.0);
  const glm::dvec3 origin(0.0, std::clamp(r, p.bottom_radius_m, p.top_radius_m), 0.0);
  const glm::dvec3 sun(std::sqrt(1.0 - mu_s * mu_s), mu_s, 0.0);
  const int n = sqrt_directions;
  glm::dvec3 second_order(0.0), f_ms(0.0);
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * std::numbers::pi * (double(i) + 0.5) / double(n);
    for (int j = 0; j < n; ++j) {
      const double cos_theta = 1.0 - 2.0 * (double(j) + 0.5) / double(n);
      const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
      const glm::dvec3 dir(sin_theta * std::cos(phi), cos_theta, sin_theta * std::sin(phi));
      const MarchResult m = march(p, transmittance_lut, nullptr, origin, dir, sun,
                                  std::numeric_limits<double>::infinity(), steps);
      second_order += m.radiance;
      f_ms += m.scattering_as_one;
    }
  }
  // Each direction weighs 4π/n², times the isotropic phase 1/(4π).
  const double weight = 1.0 / double(n * n);
  second_order *= weight;
  f_ms *= weight;
  return second_order / (glm::dvec3(1.0) - f_ms);
}

Lut2D buildMultiScatteringLut(const AtmosphereParams& p, const Lut2D& transmittance_lut, int width,
                              int height, int sqrt_directions, int steps) {
  assert(width >= 2 && height >= 2);
  Lut2D lut{width, height, std::vector<glm::dvec3>(std::size_t(width) * std::size_t(height))};
  for (int y = 0; y < height; ++y) {
    const double r =
        p.bottom_radius_m + double(y) / double(height - 1) * (p.top_radius_m - p.bottom_radius_m);
    for (int x = 0; x < width; ++x) {
      const double mu_s = 2.0 * double(x) / double(width - 1) - 1.0;
      lut.texels[std::size_t(y) * std::size_t(width) + std::size_t(x)] =
          multipleScattering(p, transmittance_lut, r, mu_s, sqrt_directions, steps);
    }
  }
  return lut;
}

glm::dvec3 sampleMultiScatteringLut(const Lut2D& lut, const AtmosphereParams& p, double r, double mu_s) {
  return lut.sample({mu_s * 0.5 + 0.5, (r - p.bottom_radius_m) / (p.top_radius_m - p.bottom_radius_m)});
}

// ---------------------------------------------------------------------------------------- [Atmosphere]

Atmosphere buildAtmosphere(const AtmosphereParams& params) {
  Atmosphere a;
  a.params = params;
  a.transmittance = buildTransmittanceLut(params);
  a.multi_scattering = buildMultiScatteringLut(params, a.transmittance);
  return a;
}

// ---------------------------------------------------------------------------- [Scattering along a ray]

ScatteringSegment integrateScattering(const Atmosphere& a, double altitude_m, const glm::dvec3& view_dir,
                                      const glm::dvec3& sun_dir, double max_distance_m, int steps) {
  const glm::dvec3 origin(0.0, a.params.bottom_radius_m + std::max(altitude_m, 0.0), 0.0);
  const MarchResult m = march(a.params, a.transmittance, &a.multi_scattering, origin,
                              glm::normalize(view_dir), glm::normalize(sun_dir), max_distance_m, steps);
  return {m.radiance, m.transmittance};
}

glm::dvec3 skyRadiance(const Atmosphere& a, double altitude_m, const glm::dvec3& view_dir,
                       const glm::dvec3& sun_dir, int steps) {
  return integrateScattering(a, altitude_m, view_dir, sun_dir, std::numeric_limits<double>::infinity(), steps)
      .radiance;
}

ScatteringSegment aerialPerspective(const Atmosphere& a, double altitude_m, const glm::dvec3& view_dir,
                                    const glm::dvec3& sun_dir, double distance_m, int steps) {
  return integrateScattering(a, altitude_m, view_dir, sun_dir, std::max(distance_m, 0.0), steps);
}

}  // namespace krajina
