#version 450 core
// The sea surface: a flat mirror of the sky weighted by Fresnel's reflectance (Schlick's approximation with
// water's F0 = 0.02, n = 1.33), the sun's glint (a normalised Blinn-Phong lobe, exponent 1000), and, for the
// light that enters, the water body's colour tinted by the depth of the sea floor below (heightmap), lit by
// the sun and the sky like the terrain, then seen through the same atmosphere (atmosphere_apply.glsl).
// Based on: Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering" (eq. 24).
// Terrain shadows are not cast on the water (the CPU sweep's visibility is for the sea floor's height).
#include "frame.glsl"
#include "atmosphere_apply.glsl"
#include "height.glsl"

layout(location = 0) uniform vec4 u_sea;  // x: sea level in m

in vec3 v_world;
out vec4 out_color;

#ifdef KRAJINA_HOLES
// The map's hole mask (terrain.frag): no water over a hole either.
layout(binding = KRAJINA_TEX_HOLES) uniform sampler2D u_holes;
#endif

void main() {
#ifdef KRAJINA_HOLES
  vec2 map_uv = (v_world.xz / terrain.spacing_m + 0.5) / vec2(terrain.widthSamples, terrain.heightSamples);
  if (textureLod(u_holes, map_uv, 0.0).r > 0.5) discard;
#endif
  vec3 v = normalize(v_world - frame.cameraPos.xyz);
  const vec3 n = vec3(0.0, 1.0, 0.0);
  float cos_v = abs(v.y);  // seen from above (or from below: the same mirror)
  float fresnel = 0.02 + 0.98 * pow(1.0 - cos_v, 5.0);
  vec3 r = reflect(v, n);
  r.y = abs(r.y);
  vec3 reflected = skyColor(normalize(r));
  vec3 l = sky.sunDirection.xyz;
  vec3 h = normalize(l - v);
  float glint = l.y > 0.0 ? (1000.0 + 8.0) / (8.0 * kPi) * pow(max(dot(n, h), 0.0), 1000.0) : 0.0;
  // The water body: turquoise over a shallow floor, dark blue over deep water (1/e at 12 m of depth).
  float depth_m = max(u_sea.x - heightAtWorld(v_world.xz), 0.0);
  vec3 shallow = vec3(0.05, 0.16, 0.15), deep = vec3(0.01, 0.035, 0.07);
  vec3 body = mix(shallow, deep, 1.0 - exp(-depth_m / 12.0));
  vec3 lit_body = body * (sky.sunColor.rgb * max(l.y, 0.0) + skyAmbient());
  vec3 surface = mix(lit_body, reflected, fresnel) + fresnel * glint * sky.sunColor.rgb * max(l.y, 0.0);
  out_color = vec4(applyAtmosphere(surface, v_world), 1.0);
}
