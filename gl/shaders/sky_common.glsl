// The sky's colour in a direction for every model of core/sky.h, shared by the sky passes (per vertex or per
// pixel), the panorama and the terrain's fog, so distant terrain fades into exactly the sky behind it. Also
// the sun's light on the terrain and the display transform.
//
// Units ("display units"): relative linear RGB in which a white Lambertian surface lit by the sun outside the
// atmosphere at normal incidence is 1. The physical model's radiance L (per unit solar irradiance, per
// steradian) is π·L in these units; its sunlight is the transmittance (≤ 1) and its ambient light the sky's
// irradiance on a horizontal surface, both per unit solar irradiance.
#include "atmosphere.glsl"
#include "bindings.h"

layout(std140, binding = KRAJINA_UBO_SKY) uniform SkyBlock {
  vec4 sunDirection;  // xyz: unit, towards the sun; w: cos of the drawn sun disc's angular radius
  vec4 sunColor;      // rgb: direct sunlight on the terrain; w: brightness of the drawn sun per unit sunColor
  vec4 zenith;        // rgb: the gradient model's zenith
  vec4 horizon;       // rgb: the gradient model's horizon
  vec4 ambient;       // rgb: sky light on the terrain, every model but the physical one
  vec4 thesisLight;   // rgb: the thesis's LightAmbiColor; w: the sun floor of ThesisSunTerm::Multiply
  vec4 thesisFar;     // rgb: FarColor (horizon)
  vec4 thesisZenith;  // rgb: SkyColor (zenith)
  vec4 params;        // x: model (sky.h order), y: thesis sun term (0 multiply, 1 add), z: exposure, w: viewer altitude (km)
  vec4 sunSprite;     // x: tan of the sun quad's half size, y: shape (0 quad, 1 disc, 2 none, 3 sphere), z: aerial perspective (0/1), w: its depth (km)
} sky;

layout(binding = KRAJINA_TEX_SKY_VIEW) uniform sampler2D u_sky_view;
layout(binding = KRAJINA_TEX_SKY_IRRADIANCE) uniform sampler2D u_sky_irradiance;

const int kSkyGradient = 0;
const int kSkyPhysical = 4;

int skyModel() { return int(sky.params.x + 0.5); }
float skyViewerRadius() { return atmo.radii.x + sky.params.w; }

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
  if (sky.params.y < 0.5) {
    vec3 s = max(n_dot_d, sky.thesisLight.w) * sky.thesisLight.rgb;
    return variant == 2 ? haze * s + zenith : (haze + zenith) * s;
  }
  vec3 s = max(n_dot_d, 0.0) * sky.thesisLight.rgb;
  return variant == 2 ? (1.0 - height) * (sky.thesisFar.rgb + s) + zenith : haze + zenith + s;
}

// The sky in a unit direction, display units, without the sun's disc.
vec3 skyColor(vec3 dir) {
  int model = skyModel();
  if (model == kSkyPhysical) return kPi * sampleSkyView(u_sky_view, skyViewerRadius(), dir, sky.sunDirection.xyz);
  if (model == kSkyGradient) return gradientSky(dir);
  return thesisSky(dir, model);
}

// The sky's light on a horizontal surface.
vec3 skyAmbient() {
  return skyModel() == kSkyPhysical ? texelFetch(u_sky_irradiance, ivec2(0), 0).rgb : sky.ambient.rgb;
}

// Exposure, a filmic curve (Narkowicz's fit of ACES), sRGB encoding and a 1/255 dither so gradients don't band.
vec3 toDisplay(vec3 linear, vec2 frag_coord) {
  vec3 x = linear * sky.params.z;
  x = clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
  vec3 srgb = pow(x, vec3(1.0 / 2.2));
  float noise = fract(52.9829189 * fract(dot(frag_coord, vec2(0.06711056, 0.00583715))));
  return srgb + (noise - 0.5) / 255.0;
}

