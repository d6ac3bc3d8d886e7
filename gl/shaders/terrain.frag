#version 450 core
// The terrain's surface: its colour and normal from the materials (material.glsl), lit per pixel by the sun
// (its visibility from the CPU sweep or the GPU shadow map) and the sky (times the baked sky visibility), or
// by the baked light map (--lighting lightmap, the thesis's method), then seen through the atmosphere
// (atmosphere_apply.glsl, evaluated per vertex). Writes linear radiance into the HDR frame. Every terrain
// drawer's vertex shader feeds it through terrain_vertex.glsl.
#include "frame.glsl"
#include "atmosphere_apply.glsl"
#include "height.glsl"
#include "material.glsl"
#include "surface.glsl"

// The sun's depth map (gl/shadow_map.h), compared in hardware; read when lighting.shadowMode is the map.
layout(binding = KRAJINA_TEX_SHADOW_MAP) uniform sampler2DShadow u_shadow_map;
// The sweep's sun visibility (core/shadow_height.h: the fraction of the sun's disc visible), one texel per
// sample, read here while the surface texture's a does not hold it yet (a new sun, gl/terrain_lighting.h);
// an east–west sun's transposed (core/relight.h; for a square field TerrainLighting binds
// u_sun_visibility's texture to both units).
layout(binding = KRAJINA_TEX_SUN_VISIBILITY) uniform sampler2D u_sun_visibility;
layout(binding = KRAJINA_TEX_SUN_VISIBILITY_T) uniform sampler2D u_sun_visibility_t;

in vec3 v_world;
in vec4 v_atmosphere;  // terrain_vertex.glsl: the atmosphere between the camera and here, surface · a + rgb
out vec4 out_color;

#ifdef KRAJINA_HOLES
// The program variant for a terrain with holes (--nodata hole, gl/terrain_materials.h): 1 over a hole, one
// texel per sample, bilinear. Only this variant discards: a discard costs a software rasteriser its early
// depth test.
layout(binding = KRAJINA_TEX_HOLES) uniform sampler2D u_holes;
#endif

// The shadow caster's surface at xz: its grid triangulated along the (i+1, j)–(i, j+1) diagonal.
float casterHeight(vec2 xz) {
  vec2 step = vec2(lighting.casterStepX_m, lighting.casterStepZ_m);
  vec2 g = xz / step;
  vec2 i0 = floor(g), f = g - i0;
  float h00 = heightAtWorld(i0 * step), h10 = heightAtWorld((i0 + vec2(1, 0)) * step);
  float h01 = heightAtWorld((i0 + vec2(0, 1)) * step), h11 = heightAtWorld((i0 + vec2(1, 1)) * step);
  return f.x + f.y <= 1.0 ? h00 + f.x * (h10 - h00) + f.y * (h01 - h00)
                          : h11 + (1.0 - f.x) * (h01 - h11) + (1.0 - f.y) * (h10 - h11);
}

// The baked light map (gl/terrain_materials.h): r = the sun's term, g = the sky's.
layout(binding = KRAJINA_TEX_LIGHT_MAP) uniform sampler2D u_light_map;

// Fraction of a 3×3 texel neighbourhood of the shadow map that sees the sun (PCF). The receiver is put on the
// caster's own surface (a coarser LOD mesh or a coarser caster would otherwise shadow or lift itself) and
// moved off it along its normal, so the surface does not shadow itself.
float shadowMapVisibility(vec3 world, vec3 n) {
  world.y = casterHeight(world.xz);
  vec4 ls = lighting.lightViewProj * vec4(world + n * lighting.shadowNormalOffset_m, 1.0);
  vec3 q = ls.xyz / ls.w;
  vec2 uv = q.xy * 0.5 + 0.5;
  float sum = 0.0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      sum +=
          texture(u_shadow_map, vec3(uv + vec2(dx, dy) * lighting.shadowTexel, q.z - lighting.shadowDepthBias));
  return sum / 9.0;
}

void main() {
  vec2 sample_pos = v_world.xz / terrain.spacing_m;
  vec2 map_uv = (sample_pos + 0.5) / vec2(terrain.widthSamples, terrain.heightSamples);
#ifdef KRAJINA_HOLES
  if (textureLod(u_holes, map_uv, 0.0).r > 0.5) discard;
#endif
  // The heightmap's normal (central differences of the bilinear heights), the baked sky visibility (1
  // without AO) and, once composed for the sun shown, the exact sweep's sun visibility: one fetch
  // (surface.glsl).
  vec4 surface_sample = terrainSurfaceAtSample(sample_pos);
  vec3 lit;
  if (KRAJINA_LIGHTING_MODEL == KRAJINA_LIGHTING_LIGHTMAP) {
    // The thesis's way: the colour times the baked Phong terms; the normal is only needed for splatting.
    vec3 n = KRAJINA_MATERIALS_MODE == KRAJINA_MATERIALS_SPLAT ? terrainNormalFromDifferences(surface_sample.xy)
                                                               : vec3(0.0, 1.0, 0.0);
    Surface surface = terrainSurface(v_world, n, map_uv);
    vec2 baked = textureLod(u_light_map, map_uv, 0.0).rg;
    lit = surface.albedo * (sky.sunColor.rgb * baked.r + skyAmbient() * baked.g);
  } else {
    vec3 n_terrain = terrainNormalFromDifferences(surface_sample.xy);
    Surface surface = terrainSurface(v_world, n_terrain, map_uv);
    vec3 n = surface.normal;
    // Sun as a directional light; the sky as a hemisphere light from above (the thesis's "second diffuse
    // light from straight above" keeps hills shaded at night). Shadows follow the terrain's own normal.
    vec3 l = sky.sunDirection.xyz;
    float sun_visible;
    if (KRAJINA_SHADOW_MODE == KRAJINA_SHADOWS_OFF)
      sun_visible = 1.0;
    else if (KRAJINA_SHADOW_MODE == KRAJINA_SHADOWS_MAP)
      sun_visible = shadowMapVisibility(v_world, n_terrain);
    else if (KRAJINA_SUN_IN_SURFACE != 0)
      sun_visible = surface_sample.w;
    else if (KRAJINA_SUN_TRANSPOSED == 0)
      sun_visible = textureLod(u_sun_visibility, map_uv, 0.0).r;
    else
      sun_visible = textureLod(u_sun_visibility_t, map_uv.yx, 0.0).r;
    float n_dot_l = max(dot(n, l), 0.0) * sun_visible;
    float sky_visible = KRAJINA_AMBIENT_OCCLUSION != 0 ? surface_sample.z : 1.0;
    vec3 sky_light = skyAmbient() * (0.55 + 0.45 * n.y) * sky_visible;
    lit = surface.albedo * (sky.sunColor.rgb * n_dot_l + sky_light);
  }
  out_color = vec4(lit * v_atmosphere.a + v_atmosphere.rgb, 1.0);
}
