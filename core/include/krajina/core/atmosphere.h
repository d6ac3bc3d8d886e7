// Physically based sky and aerial perspective: the CPU reference, in double precision, of
//   S. Hillaire, "A Scalable and Production Ready Sky and Atmosphere Rendering Technique", EGSR 2020
//   (transmittance LUT, multiple-scattering LUT Ψ_ms = L₂/(1 − f_ms), sky-view LUT, aerial perspective),
// with the Earth atmosphere and the transmittance-LUT parameterisation of
//   E. Bruneton, "Precomputed Atmospheric Scattering: a New Implementation" (2017, BSD);
// REFERENCES.md "Sky, sun, atmosphere". The GPU LUT passes must implement the formulas written here; the
// functions below are the reference they are checked against.
//
// Units and conventions
//  - Radiance is per unit solar irradiance: the sun outside the atmosphere delivers irradiance 1 on a
//    surface facing it, in each channel. Multiply by the sun's illuminance (≈ 120 000 lx) for photometric
//    units, or by an exposure. Sky radiance is per steradian.
//  - Colour: three wavelengths, 680 / 550 / 440 nm, used directly as linear RGB (as Hillaire does; no
//    spectral-to-sRGB conversion), so the sun outside the atmosphere is white (1, 1, 1).
//  - Lengths in metres. r is the distance from the planet's centre; altitude = r − bottom radius.
//  - Directions in krajina's world frame (sun.h): x east, y up, z south. The viewer stands at
//    (0, bottom + altitude, 0) relative to the planet's centre, so the local zenith is +y; over a terrain a
//    few tens of km wide the rest of the curvature is ignored for the viewer, not for the rays.
//  - μ = cos(zenith angle of a ray), μ_s = cos(sun zenith angle), ν = cos(angle between view and sun).
//
// Sections: [Parameters] [Medium] [Geometry] [Transmittance] [LUT storage] [Transmittance LUT]
//           [Multiple scattering] [Atmosphere] [Scattering along a ray] [Sky-view LUT] [Sun]
#pragma once

#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace krajina {

// ---------------------------------------------------------------------------------------------------------
// [Parameters] Bruneton 2017's Earth (REFERENCES.md).
// ---------------------------------------------------------------------------------------------------------
struct AtmosphereParams {
  double bottom_radius_m = 6360e3;
  double top_radius_m = 6420e3;
  // Rayleigh: scattering = extinction, density exp(−altitude / H).
  glm::dvec3 rayleigh_scattering_per_m{5.802e-6, 13.558e-6, 33.100e-6};
  double rayleigh_scale_height_m = 8000.0;
  // Mie (aerosols), grey: density exp(−altitude / H); absorption = extinction − scattering.
  double mie_scattering_per_m = 3.996e-6;
  double mie_extinction_per_m = 4.440e-6;
  double mie_scale_height_m = 1200.0;
  double mie_g = 0.8;  // Cornette–Shanks asymmetry
  // Ozone: absorption only, density a tent 0 at ozone_bottom_m, 1 at ozone_peak_m, 0 at ozone_top_m.
  glm::dvec3 ozone_absorption_per_m{0.650e-6, 1.881e-6, 0.085e-6};
  double ozone_bottom_m = 10e3;
  double ozone_peak_m = 25e3;
  double ozone_top_m = 40e3;
  // Lambertian ground, seen by the multiple-scattering LUT only (the sky-view LUT shows no ground, the
  // terrain is drawn over it). Not in REFERENCES.md: Hillaire's demo default order of magnitude.
  glm::dvec3 ground_albedo{0.3, 0.3, 0.3};
  double sun_angular_radius_deg = 0.2678;
};

// ---------------------------------------------------------------------------------------------------------
// [Medium] Coefficients at an altitude (per metre) and the phase functions (per steradian).
// ---------------------------------------------------------------------------------------------------------
struct MediumSample {
  glm::dvec3 rayleigh_scattering{0.0};
  glm::dvec3 mie_scattering{0.0};  // grey, the same in each channel
  glm::dvec3 extinction{0.0};      // Rayleigh + Mie extinction + ozone absorption
  glm::dvec3 scattering() const { return rayleigh_scattering + mie_scattering; }
};
// rayleigh_scattering = β_R·exp(−h/H_R); mie_scattering = β_M·exp(−h/H_M);
// extinction = rayleigh_scattering + β_M,ext·exp(−h/H_M) + β_O3·tent(h), where tent(h) is
// (h − bottom)/(peak − bottom) below the peak, (top − h)/(top − peak) above it, clamped to >= 0
// (Bruneton's two linear layers: h/15 km − 2/3 and 8/3 − h/15 km). h is clamped to >= 0.
MediumSample sampleMedium(const AtmosphereParams& params, double altitude_m);

// 3 / (16π) · (1 + ν²)
double rayleighPhase(double nu);
// Cornette–Shanks: 3 / (8π) · (1 − g²)(1 + ν²) / ((2 + g²)(1 + g² − 2gν)^{3/2})  (Hillaire's and Bruneton's)
double miePhase(double nu, double g);
constexpr double kIsotropicPhase = 0.07957747154594767;  // 1 / (4π)

// ---------------------------------------------------------------------------------------------------------
// [Geometry] A ray from radius r with zenith cosine μ.
// ---------------------------------------------------------------------------------------------------------
// The ray hits the ground when μ < 0 and r²(μ² − 1) + R_bottom² >= 0 (Bruneton's RayIntersectsGround); the
// horizon is μ_horizon(r) = −sqrt(1 − R_bottom² / r²).
bool rayIntersectsGround(const AtmosphereParams& params, double r_m, double mu);
// −rμ + sqrt(r²(μ² − 1) + R_top²) (r <= top), and −rμ − sqrt(r²(μ² − 1) + R_bottom²) clamped to >= 0.
double distanceToTop(const AtmosphereParams& params, double r_m, double mu);
double distanceToGround(const AtmosphereParams& params, double r_m, double mu);

// ---------------------------------------------------------------------------------------------------------
// [Transmittance] T = exp(−∫ extinction) from r along μ to the top of the atmosphere.
// ---------------------------------------------------------------------------------------------------------
// 0 when the ray hits the ground. Midpoint rule, `steps` equal steps along the ray; 500 steps are within
// 3e-6 of the converged value at the zenith and 1e-5 (relative) along the sea-level horizon (40 steps, a
// GPU's count: 4e-4 at the zenith). ~1.7 µs per 100 steps on one core.
// Check value (Bruneton): sea level to the zenith (0.9404, 0.8677, 0.7624).
glm::dvec3 transmittanceToTop(const AtmosphereParams& params, double r_m, double mu, int steps = 500);

// ---------------------------------------------------------------------------------------------------------
// [LUT storage]
// ---------------------------------------------------------------------------------------------------------
// A 2-D table of RGB values. Texel (x, y) is texels[y·width + x]; y grows with the v coordinate, so an
// upload row by row puts row 0 at texture coordinate t = 0.
// Texel-centre rule, the same for every LUT here (Bruneton's GetTextureCoordFromUnitRange): texel i of n
// holds the value at the unit coordinate i / (n − 1), so both ends of the range lie on texel centres; a
// shader samples unit coordinate x at texture coordinate (0.5 + x·(n − 1)) / n with bilinear filtering and
// clamp-to-edge. (Hillaire's code uses a slightly different sub-UV map; this one is the exact inverse.)
struct Lut2D {
  int width = 0;
  int height = 0;
  std::vector<glm::dvec3> texels;

  const glm::dvec3& at(int x, int y) const {
    return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
  }
  // Bilinear at unit coordinates (each clamped to [0, 1]) by the texel-centre rule.
  glm::dvec3 sample(glm::dvec2 unit) const;
  // RGBA32F data for glTextureSubImage2D (alpha = 1), width·height·4 floats.
  std::vector<float> rgbaFloats() const;
};

// Texture coordinate for a unit coordinate on an axis of n texels, and back (the rule above).
double textureCoordFromUnit(double unit, int n);
double unitFromTextureCoord(double texture_coord, int n);

// ---------------------------------------------------------------------------------------------------------
// [Transmittance LUT] 256×64, Bruneton's (r, μ) parameterisation (used by Hillaire), for rays not hitting
// the ground:
//   H = sqrt(R_top² − R_bottom²), ρ = sqrt(r² − R_bottom²), d = distanceToTop(r, μ),
//   d_min = R_top − r, d_max = ρ + H,
//   u = x_μ = (d − d_min) / (d_max − d_min),   v = x_r = ρ / H.
// Inverse: ρ = H·v, r = sqrt(ρ² + R_bottom²), d = d_min + u·(d_max − d_min),
//   μ = d == 0 ? 1 : (H² − ρ² − d²) / (2·r·d), clamped to [−1, 1].
// u = 0 is the zenith, u = 1 the horizon (μ_horizon); v = 0 the ground, v = 1 the top.
// ---------------------------------------------------------------------------------------------------------
glm::dvec2 transmittanceLutUnitFromRMu(const AtmosphereParams& params, double r_m, double mu);
void transmittanceLutRMuFromUnit(const AtmosphereParams& params, glm::dvec2 unit, double& r_m, double& mu);
// Each texel: transmittanceToTop(r, μ, steps) at its (r, μ), with the ground test skipped (the u = 1 column
// is the grazing ray). ~150 ms on one core (core/bench/atmosphere_bench.cpp).
Lut2D buildTransmittanceLut(const AtmosphereParams& params, int width = 256, int height = 64,
                            int steps = 500);
// 0 when rayIntersectsGround(r, μ) (the planet's shadow); otherwise the bilinear lookup. r is clamped to
// [bottom, top].
glm::dvec3 sampleTransmittanceLut(const Lut2D& lut, const AtmosphereParams& params, double r_m, double mu);

// ---------------------------------------------------------------------------------------------------------
// [Multiple scattering] Hillaire §5.5: Ψ_ms at radius r with the sun at zenith cosine μ_s.
// The viewer at (0, r, 0), the sun s = (sqrt(1 − μ_s²), μ_s, 0). Over `sqrt_directions`² directions ω
// (Hillaire: 8×8 = 64) on an equal-area grid, cell centres a = (i + ½)/n, b = (j + ½)/n:
//   φ = 2π·a, cos θ = 1 − 2b, ω = (sin θ cos φ, cos θ, sin θ sin φ), weight 4π / n² each;
// along each ray to the ground or the top (`steps` segments as in [Scattering along a ray], isotropic phase):
//   L'(ω)  = ∫ T(x, p)·σ_s(p)·p_u·T_sun(p) dt + [ground] T(x, p_g)·T_sun(p_g)·max(0, n·s)·albedo / π
//   f'(ω)  = ∫ T(x, p)·σ_s(p) dt
//   L₂ = Σ L'·p_u·4π/n²,  f_ms = Σ f'·p_u·4π/n²    (p_u = 1/(4π), so both are plain means over ω)
//   Ψ_ms = L₂ / (1 − f_ms)                          (Hillaire eq. 10, isotropic, all orders)
// with σ_s = Rayleigh + Mie scattering and T_sun from the transmittance LUT (0 in the planet's shadow).
// In the sky, a point p then scatters σ_s(p)·Ψ_ms(r_p, μ_s,p) towards the viewer (eq. 11).
// ---------------------------------------------------------------------------------------------------------
glm::dvec3 multipleScattering(const AtmosphereParams& params, const Lut2D& transmittance_lut, double r_m,
                              double mu_s, int sqrt_directions = 8, int steps = 20);
// 32×32: u = μ_s·½ + ½, v = (r − R_bottom) / (R_top − R_bottom), by the texel-centre rule. ~85 ms on one
// core. Accuracy (atmosphere_test.cpp and measurements): lookups within 2% of multipleScattering() with the
// sun up, 7% in the planet's shadow below 45 km (Ψ falls ~2× per 0.01 in μ_s there; up to 30% above 45 km).
// The 64 directions are within ~5% of a converged sphere on Ψ and move the daylight sky by 2–3%. The 32-texel
// μ_s axis overestimates twilight: with the sun at −4° the zenith comes out ~50% too bright in blue; a width
// of 128 brings it within 2% (the cost grows with the width).
Lut2D buildMultiScatteringLut(const AtmosphereParams& params, const Lut2D& transmittance_lut, int width = 32,
                              int height = 32, int sqrt_directions = 8, int steps = 20);
glm::dvec3 sampleMultiScatteringLut(const Lut2D& lut, const AtmosphereParams& params, double r_m,
                                    double mu_s);

// ---------------------------------------------------------------------------------------------------------
// [Atmosphere] The parameters with their two view-independent LUTs (they change only with the parameters).
// ---------------------------------------------------------------------------------------------------------
struct Atmosphere {
  AtmosphereParams params;
  Lut2D transmittance;     // 256×64 (buildTransmittanceLut)
  Lut2D multi_scattering;  // 32×32 (buildMultiScatteringLut)
};
Atmosphere buildAtmosphere(const AtmosphereParams& params = {});

// ---------------------------------------------------------------------------------------------------------
// [Scattering along a ray] Hillaire's IntegrateScatteredLuminance, single + multiple scattering.
// From the viewer along unit `view_dir` to t_max = min(max_distance, the ground or the top of the
// atmosphere) (a viewer above the top first moves to where the ray enters it), in `steps` segments with
// the quadratic distribution t_k = t_max·(k/N)² (dense near the viewer), each evaluated at its midpoint
// and integrated analytically over the segment (energy conserving: Hillaire, "Physically Based and Unified
// Volumetric Rendering in Frostbite", SIGGRAPH 2015 course):
//   S(p)  = T_sun(p)·(σ_R(p)·P_R(ν) + σ_M(p)·P_M(ν)) + (σ_R(p) + σ_M(p))·Ψ_ms(r_p, μ_s,p)
//   L    += T·S·(1 − exp(−σ_t·Δt)) / σ_t,   T *= exp(−σ_t·Δt)
// with T_sun from the transmittance LUT, Ψ_ms from the multiple-scattering LUT, ν = view·sun, μ_s,p the
// sun's zenith cosine at p. No sun disc and no light reflected by the ground: the sky as seen over a
// terrain that is drawn in front of it (the sky-view LUT is the same).
// ---------------------------------------------------------------------------------------------------------
struct ScatteringSegment {
  glm::dvec3 radiance{0.0};       // in-scattered radiance towards the viewer (per unit solar irradiance)
  glm::dvec3 transmittance{1.0};  // from the viewer to the segment's end
};

// 64 segments are within 0.5% of the converged sky (atmosphere_test.cpp checks against 1024).
ScatteringSegment integrateScattering(const Atmosphere& atmosphere, double altitude_m,
                                      const glm::dvec3& view_dir, const glm::dvec3& sun_dir,
                                      double max_distance_m, int steps = 64);
// The sky in a direction: integrateScattering(..., infinity).radiance.
glm::dvec3 skyRadiance(const Atmosphere& atmosphere, double altitude_m, const glm::dvec3& view_dir,
                       const glm::dvec3& sun_dir, int steps = 64);
// Aerial perspective for terrain at `distance_m` from the viewer: seen colour = surface·transmittance +
// radiance. 32 segments are within 0.1% (green) of 1024 out to 150 km. (Hillaire's 32×32×32 camera froxel
// volume holds this per froxel; not built here.)
ScatteringSegment aerialPerspective(const Atmosphere& atmosphere, double altitude_m,
                                    const glm::dvec3& view_dir, const glm::dvec3& sun_dir, double distance_m,
                                    int steps = 32);

// ---------------------------------------------------------------------------------------------------------
// [Sky-view LUT] 192×108, the sky at one altitude for one sun zenith angle (Hillaire §5.3).
// x: the azimuth φ of the view from the sun's azimuth, 0..π (the sky is symmetric about the sun's
//    vertical plane): u = sqrt(½ − ½·cos φ) (= sin(φ/2), finer towards the sun).
// y: the view zenith angle θ, non-linear so rows crowd at the horizon. With ρ = sqrt(r² − R_bottom²),
//    β = acos(ρ / r) = asin(R_bottom / r) (the planet's angular radius seen from r: nadir to horizon) and
//    Z = π − β (the zenith angle of the ray grazing the ground):
//      above the horizon (θ < Z): v = ½·(1 − sqrt(1 − θ/Z))
//      below it:                  v = ½ + ½·sqrt((θ − Z) / β)
//    inverse: v < ½: θ = Z·(1 − (1 − 2v)²);  v >= ½: θ = Z + β·(2v − 1)².
// Both by the texel-centre rule. Each texel is integrateScattering at the LUT's altitude, for the direction
// (sin θ cos φ, cos θ, sin θ sin φ) and the sun (sin θ_s, cos θ_s, 0).
// ---------------------------------------------------------------------------------------------------------
struct SkyViewLut {
  Lut2D lut;
  double altitude_m = 0.0;
  glm::dvec3 sun_direction{0.0, 1.0, 0.0};  // world frame; the LUT depends on its zenith angle only
};

// view_zenith_cos = μ, cos_view_sun_azimuth = cos φ.
glm::dvec2 skyViewLutUnitFromView(const AtmosphereParams& params, double r_m, double view_zenith_cos,
                                  double cos_view_sun_azimuth);
void skyViewLutViewFromUnit(const AtmosphereParams& params, double r_m, glm::dvec2 unit,
                            double& view_zenith_cos, double& cos_view_sun_azimuth);
// altitude_m is clamped to [0, top − bottom − 1 m] (above the atmosphere a renderer ray-marches instead).
// ~90 ms on one core with 64 segments, ~45 ms with 30. Lookups are within 2.5% of skyRadiance() (relative to
// max(L, 1% of the sky's brightest value); 0.1% on average) outside the band |elevation| < 3° around the
// horizon, where the LUT interpolates across the sky/ground discontinuity; sun from 60° down to −4°.
SkyViewLut buildSkyViewLut(const Atmosphere& atmosphere, double altitude_m, const glm::dvec3& sun_dir,
                           int width = 192, int height = 108, int steps = 64);
// The sky radiance for a world direction (unit) from the LUT. cos φ between the horizontal parts of the view
// and the sun; where either is vertical φ is taken as 0.
glm::dvec3 sampleSkyViewLut(const SkyViewLut& sky, const AtmosphereParams& params,
                            const glm::dvec3& view_dir);

// An equirectangular panorama of the LUT (usable as a skybox): column x at azimuth (x + ½)/width·360° from
// north eastward, row y at elevation 90° − (y + ½)/height·180° (row 0 at the top). Linear RGB, radiance per
// unit solar irradiance. Precondition: out.size() == width·height.
void renderSkyPanorama(const SkyViewLut& sky, const AtmosphereParams& params, int width, int height,
                       std::span<glm::vec3> out);
// Irradiance from the sky onto a horizontal surface, ∫ L·cos θ dω over the upper hemisphere (the terrain's
// ambient light, without the sun), by the midpoint rule on n×2n cells in (cos θ, φ).
glm::dvec3 skyIrradiance(const SkyViewLut& sky, const AtmosphereParams& params, int n = 32);

// ---------------------------------------------------------------------------------------------------------
// [Sun] The sun's light at the ground.
// ---------------------------------------------------------------------------------------------------------
// Linear RGB of the sun seen from `altitude_m` at `sun_elevation_deg` above the horizontal, relative to the
// sun outside the atmosphere (1, 1, 1): transmittanceToTop(r, sin e) times the fraction of the sun's disc
// (angular radius from the parameters) above the horizon (depressed by acos(R_bottom / r) below the
// horizontal when altitude > 0); for a disc that is
// cut by the horizon the transmittance of the grazing ray is used. 0 below the horizon. Replaces the
// thesis's 12-colour table (SunState::color) when the physical sky is chosen; ~10 µs (direct integration).
glm::vec3 sunColorFromTransmittance(const AtmosphereParams& params, double sun_elevation_deg,
                                    double altitude_m = 0.0);
// Radiance of the solar disc's centre at the top of the atmosphere: irradiance 1 spread over the disc's solid
// angle 2π(1 − cos α). Multiply by the transmittance for the disc seen from below.
double solarDiscRadiance(const AtmosphereParams& params);

}  // namespace krajina
