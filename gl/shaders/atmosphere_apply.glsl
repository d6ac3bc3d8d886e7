// What lies between the camera and a surface point: the height fog (any sky) and the physical sky's aerial
// perspective. Every surface pass applies it the same way (terrain today; water, vegetation and clouds later),
// so all of them fade into exactly the sky behind them. Needs the Frame, Sky and Atmosphere blocks, the sky
// view and irradiance (sky_common.glsl) and the aerial-perspective volume.
#include "sky_common.glsl"

// The physical sky's aerial perspective (atmo_aerial.comp): camera froxels, rgb in-scattered radiance, a the
// mean transmittance, slice k at (k + 1)/N of frame.aerialDepth_km.
layout(binding = KRAJINA_TEX_AERIAL) uniform sampler3D u_aerial;

// (1 − e^(−x)) / x, continuous through x = 0. The closed form cancels catastrophically as x → 0 (llvmpipe's exp
// is a polynomial approximation, so the error was a visible step); below |x| = 0.02 its Taylor series, whose
// truncation error there is x⁵/720 < 5·10⁻¹².
float oneMinusExpOverX(float x) {
  if (abs(x) < 0.02) return 1.0 - x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x * (1.0 / 120.0))));
  return (1.0 - exp(-x)) / x;
}

// Optical depth of the exponential height fog, density a·exp(−b·(y − y0)), along the straight segment from the
// camera to `world`, dist long:
//   ∫₀^dist a·exp(−b·(y_c + t·Δy/dist − y0)) dt = a·dist·exp(−b·(y_c − y0))·(1 − e^(−bΔy)) / (bΔy).
// Exponents are clamped so a point far below y0 cannot overflow to inf·0.
float heightFogOpticalDepth(vec3 world, float dist) {
  float a = frame.fogDensity, b = frame.fogFalloff;
  float at_camera = -b * (frame.cameraPos.y - frame.fogHeight_m);
  float x = b * (world.y - frame.cameraPos.y);
  if (x < -40.0)  // far below the camera: 1 − e^(−x) ≈ −e^(−x), and e^(−x) alone would overflow
    return a * dist * exp(min(at_camera - x, 80.0)) / -x;
  return a * dist * exp(min(at_camera, 80.0)) * oneMinusExpOverX(x);
}

// The radiance that reaches the camera from a surface point of radiance `surface` (display units) at `world`.
vec3 applyAtmosphere(vec3 surface, vec3 world) {
  vec3 ray = world - frame.cameraPos.xyz;
  float dist = length(ray);
  vec3 dir = ray / max(dist, 1e-4);
  vec3 seen = surface;
  if (KRAJINA_AERIAL_ON) {
    // seen = surface·T + π·L_in; the first slice fades in from the viewer.
    float slices = float(textureSize(u_aerial, 0).z);
    float w = dist * 0.001 / frame.aerialDepth_km;
    vec4 ap = textureLod(u_aerial, vec3(gl_FragCoord.xy * frame.viewport.zw, w - 0.5 / slices), 0.0);
    seen = mix(seen, seen * ap.a + kPi * ap.rgb, clamp(w * slices, 0.0, 1.0));
  }
  if (!KRAJINA_FOG_ON) return seen;
  float fog = 1.0 - exp(-max(heightFogOpticalDepth(world, dist), 0.0));
  // The fog takes the colour of the sky towards the point, held at the horizon's for rays below it: the
  // physical sky view below the horizon is another quantity (the light scattered above the ground, Hillaire's
  // LUT), so where the terrain crossed the camera's altitude the fog's colour jumped and drew a hard line.
  vec3 towards = vec3(dir.x, max(dir.y, 0.0), dir.z);
  towards = dot(towards, towards) > 1e-8 ? normalize(towards) : vec3(1.0, 0.0, 0.0);  // straight down
  return mix(seen, skyColor(towards), fog);
}
