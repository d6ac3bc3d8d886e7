// Hillaire 2020 on the GPU: the formulas of core/atmosphere.h (the CPU reference, double precision), here in
// single precision with lengths in kilometres (as Hillaire's shaders) so radii near 6 360 km keep ~0.5 m of
// resolution. Shared by the LUT compute passes, the sky and the terrain's aerial perspective.
#include "uniform_blocks.h"


const float kPi = 3.14159265358979;

struct Medium {
  vec3 rayleigh_scattering;
  vec3 mie_scattering;
  vec3 extinction;
};

Medium sampleMedium(float altitude_km) {
  float h = max(altitude_km, 0.0);
  float rd = exp(-h / atmo.rayleigh.w);
  float md = exp(-h / atmo.mie.z);
  float od = max(0.0, h < atmo.ozoneLayer.y ? (h - atmo.ozoneLayer.x) / (atmo.ozoneLayer.y - atmo.ozoneLayer.x)
                                            : (atmo.ozoneLayer.z - h) / (atmo.ozoneLayer.z - atmo.ozoneLayer.y));
  Medium m;
  m.rayleigh_scattering = atmo.rayleigh.rgb * rd;
  m.mie_scattering = vec3(atmo.mie.x * md);
  m.extinction = m.rayleigh_scattering + vec3(atmo.mie.y * md) + atmo.ozone.rgb * od;
  return m;
}

float rayleighPhase(float nu) { return 3.0 / (16.0 * kPi) * (1.0 + nu * nu); }
float miePhase(float nu) {
  float g = atmo.radii.z, g2 = g * g;
  float k = 3.0 / (8.0 * kPi) * (1.0 - g2) / (2.0 + g2);
  return k * (1.0 + nu * nu) / pow(1.0 + g2 - 2.0 * g * nu, 1.5);
}

bool rayIntersectsGround(float r, float mu) {
  return mu < 0.0 && r * r * (mu * mu - 1.0) + atmo.radii.x * atmo.radii.x >= 0.0;
}
float distanceToTop(float r, float mu) {
  float disc = r * r * (mu * mu - 1.0) + atmo.radii.y * atmo.radii.y;
  return max(0.0, -r * mu + sqrt(max(disc, 0.0)));
}
float distanceToGround(float r, float mu) {
  float disc = r * r * (mu * mu - 1.0) + atmo.radii.x * atmo.radii.x;
  return max(0.0, -r * mu - sqrt(max(disc, 0.0)));
}

// The texel-centre rule of atmosphere.h [LUT storage].
float textureCoordFromUnit(float u, float n) { return (0.5 + u * (n - 1.0)) / n; }
float unitFromTextureCoord(float t, float n) { return (t * n - 0.5) / (n - 1.0); }

// Bruneton's (r, μ) parameterisation of the transmittance LUT, as unit coordinates.
vec2 transmittanceUnitFromRMu(float r, float mu) {
  float bottom2 = atmo.radii.x * atmo.radii.x;
  r = clamp(r, atmo.radii.x, atmo.radii.y);
  float H = sqrt(atmo.radii.y * atmo.radii.y - bottom2);
  float rho = sqrt(max(r * r - bottom2, 0.0));
  float d = distanceToTop(r, mu);
  float d_min = atmo.radii.y - r, d_max = rho + H;
  return vec2(d_max > d_min ? (d - d_min) / (d_max - d_min) : 0.0, rho / H);
}
void transmittanceRMuFromUnit(vec2 unit, out float r, out float mu) {
  float bottom2 = atmo.radii.x * atmo.radii.x;
  float H = sqrt(atmo.radii.y * atmo.radii.y - bottom2);
  float rho = H * unit.y;
  r = sqrt(rho * rho + bottom2);
  float d_min = atmo.radii.y - r, d_max = rho + H;
  float d = d_min + unit.x * (d_max - d_min);
  mu = d == 0.0 ? 1.0 : clamp((H * H - rho * rho - d * d) / (2.0 * r * d), -1.0, 1.0);
}

vec3 sampleTransmittance(sampler2D lut, float r, float mu) {
  r = clamp(r, atmo.radii.x, atmo.radii.y);
  if (rayIntersectsGround(r, mu)) return vec3(0.0);
  vec2 unit = transmittanceUnitFromRMu(r, mu);
  vec2 n = vec2(textureSize(lut, 0));
  return textureLod(lut, vec2(textureCoordFromUnit(unit.x, n.x), textureCoordFromUnit(unit.y, n.y)), 0.0).rgb;
}

vec3 sampleMultiScattering(sampler2D lut, float r, float mu_s) {
  vec2 unit = clamp(vec2(mu_s * 0.5 + 0.5, (r - atmo.radii.x) / (atmo.radii.y - atmo.radii.x)), 0.0, 1.0);
  vec2 n = vec2(textureSize(lut, 0));
  return textureLod(lut, vec2(textureCoordFromUnit(unit.x, n.x), textureCoordFromUnit(unit.y, n.y)), 0.0).rgb;
}

// (1 − T_segment) / σ_t per channel, the integral of the segment's transmittance.
vec3 segmentIntegral(vec3 extinction, vec3 segment_transmittance, float dt) {
  return mix(vec3(dt), (vec3(1.0) - segment_transmittance) / max(extinction, vec3(1e-30)),
             greaterThan(extinction * dt, vec3(1e-9)));
}

// The sky-view LUT's mapping (atmosphere.h [Sky-view LUT]): view zenith cosine and cos of the azimuth from
// the sun ↔ unit coordinates, at radius r.
// beta = acos(√(r² − R²)/r) at radius r (the ground's angular span from the horizon to the nadir); zh = π − beta,
// the horizon's zenith angle.
vec2 skyViewUnitFromHorizon(float zh, float beta, float mu, float cos_phi) {
  float theta = acos(clamp(mu, -1.0, 1.0));
  float v = theta < zh ? 0.5 * (1.0 - sqrt(max(0.0, 1.0 - theta / zh)))
                       : 0.5 + 0.5 * sqrt(clamp((theta - zh) / beta, 0.0, 1.0));
  return vec2(sqrt(clamp(0.5 - 0.5 * cos_phi, 0.0, 1.0)), v);
}
vec2 skyViewUnitFromView(float r, float mu, float cos_phi) {
  float rho = sqrt(max(r * r - atmo.radii.x * atmo.radii.x, 0.0));
  float beta = acos(clamp(rho / r, -1.0, 1.0));
  return skyViewUnitFromHorizon(kPi - beta, beta, mu, cos_phi);
}
void skyViewViewFromUnit(float r, vec2 unit, out float mu, out float cos_phi) {
  float rho = sqrt(max(r * r - atmo.radii.x * atmo.radii.x, 0.0));
  float beta = acos(clamp(rho / r, -1.0, 1.0));
  float zh = kPi - beta;
  float theta;
  if (unit.y < 0.5) {
    float c = 1.0 - 2.0 * unit.y;
    theta = zh * (1.0 - c * c);
  } else {
    float c = 2.0 * unit.y - 1.0;
    theta = zh + beta * c * c;
  }
  mu = cos(theta);
  cos_phi = 1.0 - 2.0 * unit.x * unit.x;
}

struct Scattering {
  vec3 radiance;       // per unit solar irradiance, per steradian
  vec3 transmittance;  // viewer to the end
  vec3 f_ms;           // ∫ T·σ_s dt (the multiple-scattering pass only)
};

// Hillaire's IntegrateScatteredLuminance (core/atmosphere.cpp march()): from `origin` (km, from the planet's
// centre) along unit `dir` to min(max_km, ground or top), `steps` segments t_k = t_max·(k/N)², each at its
// midpoint, integrated analytically. isotropic: the multiple-scattering pass (isotropic phase, light from the
// ground, f'); otherwise Rayleigh + Mie phases plus Ψ_ms from the multiple-scattering LUT.
Scattering integrateScattering(sampler2D transmittance_lut, sampler2D multi_lut, bool isotropic, vec3 origin,
                               vec3 dir, vec3 sun, float max_km, int steps) {
  Scattering out_s;
  out_s.radiance = vec3(0.0);
  out_s.transmittance = vec3(1.0);
  out_s.f_ms = vec3(0.0);
  float r = length(origin);
  float mu = dot(origin, dir) / r;
  if (r > atmo.radii.y) {
    float disc = r * r * (mu * mu - 1.0) + atmo.radii.y * atmo.radii.y;
    if (mu >= 0.0 || disc < 0.0) return out_s;
    float t_entry = -r * mu - sqrt(disc);
    if (t_entry >= max_km) return out_s;
    origin += dir * t_entry;
    max_km -= t_entry;
    r = atmo.radii.y;
    mu = dot(origin, dir) / length(origin);
  }
  bool hits_ground = rayIntersectsGround(r, mu);
  float t_boundary = hits_ground ? distanceToGround(r, mu) : distanceToTop(r, mu);
  float t_max = max(0.0, min(t_boundary, max_km));
  float nu = dot(dir, sun);
  float rp = isotropic ? 1.0 / (4.0 * kPi) : rayleighPhase(nu);
  float mp = isotropic ? 1.0 / (4.0 * kPi) : miePhase(nu);
  float t_prev = 0.0;
  for (int k = 0; k < steps && t_max > 0.0; ++k) {
    float s = float(k + 1) / float(steps);
    float t_next = t_max * s * s;
    float dt = t_next - t_prev;
    vec3 pos = origin + dir * (0.5 * (t_prev + t_next));
    t_prev = t_next;
    float r_p = length(pos);
    float mu_s = dot(pos, sun) / r_p;
    Medium m = sampleMedium(r_p - atmo.radii.x);
    vec3 scattering = m.rayleigh_scattering + m.mie_scattering;
    vec3 source = sampleTransmittance(transmittance_lut, r_p, mu_s) *
                  (m.rayleigh_scattering * rp + m.mie_scattering * mp);
    if (!isotropic) source += scattering * sampleMultiScattering(multi_lut, r_p, mu_s);
    vec3 seg_t = exp(-m.extinction * dt);
    vec3 integral = segmentIntegral(m.extinction, seg_t, dt);
    out_s.radiance += out_s.transmittance * source * integral;
    out_s.f_ms += out_s.transmittance * scattering * integral;
    out_s.transmittance *= seg_t;
  }
  if (isotropic && hits_ground && t_boundary <= max_km) {
    vec3 ground = origin + dir * t_boundary;
    float mu_s = dot(normalize(ground), sun);
    out_s.radiance += out_s.transmittance * sampleTransmittance(transmittance_lut, atmo.radii.x, mu_s) *
                      max(mu_s, 0.0) * atmo.groundAlbedo.rgb / kPi;
  }
  return out_s;
}

// The sky-view LUT at unit coordinates by the texel-centre rule, bilinear.
vec3 sampleSkyViewUnit(sampler2D lut, vec2 unit) {
  vec2 n = vec2(textureSize(lut, 0));
  return textureLod(lut, vec2(textureCoordFromUnit(unit.x, n.x), textureCoordFromUnit(unit.y, n.y)), 0.0).rgb;
}
// At (μ, cos φ) seen from radius r.
vec3 sampleSkyViewLocal(sampler2D lut, float r, float mu, float cos_phi) {
  return sampleSkyViewUnit(lut, skyViewUnitFromView(r, mu, cos_phi));
}
// For a world direction from the viewer whose horizon is (zh, beta) (per frame: SkyBlock): φ between the
// horizontal parts of the view and the sun, 0 where either is vertical.
vec3 sampleSkyView(sampler2D lut, float zh, float beta, vec3 dir, vec3 sun) {
  float view_h = length(dir.xz), sun_h = length(sun.xz);
  float cos_phi = view_h > 1e-6 && sun_h > 1e-6 ? dot(dir.xz, sun.xz) / (view_h * sun_h) : 1.0;
  return sampleSkyViewUnit(lut, skyViewUnitFromHorizon(zh, beta, dir.y, cos_phi));
}
