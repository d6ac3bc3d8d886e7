// The sky's colour in a direction for every model of core/sky.h, shared by the sky passes (per vertex or per
// pixel), the panorama and the surfaces' fog, so distant terrain fades into exactly the sky behind it. Also
// the sun's light on the terrain.
//
// Units ("display units"): relative linear RGB in which a white Lambertian surface lit by the sun outside the
// atmosphere at normal incidence is 1. The physical model's radiance L (per unit solar irradiance, per
// steradian) is π·L in these units; its sunlight is the transmittance (≤ 1) and its ambient light the sky's
// irradiance on a horizontal surface, both per unit solar irradiance.
#include "atmosphere.glsl"
#include "shading_variant.glsl"


layout(binding = KRAJINA_TEX_SKY_VIEW) uniform sampler2D u_sky_view;
layout(binding = KRAJINA_TEX_SKY_IRRADIANCE) uniform sampler2D u_sky_irradiance;


// The foundation's gradient (sky_gradient.h) with a forward-scattering glow around the sun.
vec3 gradientSky(vec3 dir) {
  float up = dir.y;
  float t = pow(clamp(up, 0.0, 1.0), 0.45);
  vec3 c = mix(sky.horizon.rgb, sky.zenith.rgb, t);
  if (up < 0.0) c = sky.horizon.rgb * mix(1.0, 0.75, clamp(-up * 4.0, 0.0, 1.0));
  float cos_sun = dot(dir, sky.sunDirection.xyz);
  float g = 0.76;
  float hg = (1.0 - g * g) / pow(1.0 + g * g - 2.0 * g * cos_sun, 1.5);
  return c + sky.sunColor.rgb * 0.025 * hg * (1.0 - 0.5 * clamp(up, 0.0, 1.0));
}

// The thesis's eq. (15) and its variants, exactly as core/skydome.h defines them (thesisSkyColor).
vec3 thesisSky(vec3 n, int variant) {
  float height = clamp(n.y, 0.0, 1.0);
  float n_dot_d = dot(n, sky.sunDirection.xyz);
  vec3 haze = (1.0 - height) * sky.thesisFar.rgb;
  vec3 zenith = height * sky.thesisZenith.rgb;
  if (variant == 1) return haze + zenith;
  if (sky.thesisSunAdded == 0) {
    vec3 s = max(n_dot_d, sky.thesisSunFloor) * sky.thesisLight.rgb;
    return variant == 2 ? haze * s + zenith : (haze + zenith) * s;
  }
  vec3 s = max(n_dot_d, 0.0) * sky.thesisLight.rgb;
  return variant == 2 ? (1.0 - height) * (sky.thesisFar.rgb + s) + zenith : haze + zenith + s;
}

// The sky in a unit direction, display units, without the sun's disc.
vec3 skyColor(vec3 dir) {
  int model = KRAJINA_SKY_MODEL;
  if (model == KRAJINA_SKY_PHYSICAL) return kPi * sampleSkyView(u_sky_view, sky.horizonZenithAngle, sky.horizonBeta, dir, sky.sunDirection.xyz);
  if (model == KRAJINA_SKY_GRADIENT) return gradientSky(dir);
  return thesisSky(dir, model);
}

// The sky's light on a horizontal surface.
vec3 skyAmbient() {
  return KRAJINA_SKY_MODEL == KRAJINA_SKY_PHYSICAL ? texelFetch(u_sky_irradiance, ivec2(0), 0).rgb : sky.ambient.rgb;
}
