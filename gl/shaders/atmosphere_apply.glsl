// What lies between the camera and a surface point: the height fog (any sky) and the physical sky's aerial
// perspective. Every surface pass applies it the same way (terrain today; water, vegetation and clouds later),
// so all of them fade into exactly the sky behind them: per pixel (applyAtmosphere; the sea), or per vertex
// (atmosphereBetween in the vertex shader, interpolated; the terrain, whose triangles are a few pixels).
// A vertex shader that includes it defines KRAJINA_ATMOSPHERE_VERTEX_STAGE first. Needs the Frame, Sky and Atmosphere blocks, the sky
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

// The direction whose sky colour the fog takes for a ray `dir`: the ray itself above the horizon; below
// it, the direction on the horizon at the ray's own angle to the sun, on the ray's side of the sun. The
// physical sky view below the horizon is another quantity (the light scattered above the ground,
// Hillaire's LUT), so where the terrain crossed the camera's altitude the fog's colour jumped and drew a
// hard line; and the horizon straight under the ray lies much nearer the sun than the ray does, so looking
// down towards a low sun the fog took the sun's forward-scattering glow and drew a bright column.
vec3 fogSkyDirection(vec3 dir) {
  if (dir.y >= 0.0) return dot(dir, dir) > 1e-8 ? dir : vec3(1.0, 0.0, 0.0);  // at the camera: any direction
  vec3 sun = sky.sunDirection.xyz;
  float sun_across = length(sun.xz);  // the sun's horizontal part: the largest cosine a horizon direction has
  vec2 flat_dir = dir.xz;
  if (sun_across < 1e-3) {  // the sun at the zenith or the nadir: every horizon direction is alike
    vec2 d = dot(flat_dir, flat_dir) > 1e-8 ? normalize(flat_dir) : vec2(1.0, 0.0);  // straight down
    return vec3(d.x, 0.0, d.y);
  }
  vec2 s = sun.xz / sun_across, across = vec2(-s.y, s.x);
  float c = clamp(dot(dir, sun) / sun_across, -1.0, 1.0);  // the horizon direction's cosine to s
  float side = dot(flat_dir, across) < 0.0 ? -1.0 : 1.0;
  vec2 h = c * s + side * sqrt(max(1.0 - c * c, 0.0)) * across;
  return vec3(h.x, 0.0, h.y);
}

// What lies between the camera and a surface point at `world`, seen at `screen_uv` (its position in the
// frame, 0..1; the aerial volume's froxel column), as the affine map it applies to the point's radiance:
// seen = surface · a + rgb. Both the aerial perspective (surface·T + π·L_in, faded in over the first slice)
// and the fog (a mix towards the sky's colour) are affine in the surface's radiance, so their composition is
// one scalar transmittance and one in-scattered radiance.
vec4 atmosphereBetween(vec3 world, vec2 screen_uv) {
  vec3 ray = world - frame.cameraPos.xyz;
  float dist = length(ray);
  vec3 dir = ray / max(dist, 1e-4);
  float transmittance = 1.0;
  vec3 inscattered = vec3(0.0);
  if (KRAJINA_AERIAL_ON) {
    float slices = float(textureSize(u_aerial, 0).z);
    float w = dist * 0.001 / frame.aerialDepth_km;
    vec4 ap = textureLod(u_aerial, vec3(screen_uv, w - 0.5 / slices), 0.0);
    float fade = clamp(w * slices, 0.0, 1.0);  // the first slice fades in from the viewer
    transmittance = mix(1.0, ap.a, fade);
    inscattered = fade * kPi * ap.rgb;
  }
  if (!KRAJINA_FOG_ON) return vec4(inscattered, transmittance);
  float fog = 1.0 - exp(-max(heightFogOpticalDepth(world, dist), 0.0));
  return vec4(mix(inscattered, skyColor(fogSkyDirection(dir)), fog), transmittance * (1.0 - fog));
}

#ifndef KRAJINA_ATMOSPHERE_VERTEX_STAGE
// The radiance that reaches the camera from a surface point of radiance `surface` (display units) at `world`,
// drawn at this fragment.
vec3 applyAtmosphere(vec3 surface, vec3 world) {
  vec4 between = atmosphereBetween(world, gl_FragCoord.xy * frame.viewport.zw);
  return surface * between.a + between.rgb;
}
#endif
