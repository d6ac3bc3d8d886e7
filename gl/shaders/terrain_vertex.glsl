// What every terrain drawer's vertex shader hands terrain.frag (and terrain_overlay.frag): the world
// position, the draw's LOD level, the atmosphere between the camera and the vertex and, for --materials
// vertex, the colour map read at the vertex (the thesis's vertex colours, interpolated over the triangle).
#include "frame.glsl"
#include "shading_variant.glsl"
#define KRAJINA_ATMOSPHERE_VERTEX_STAGE
#include "atmosphere_apply.glsl"

layout(binding = KRAJINA_TEX_COLOUR_MAP) uniform sampler2D u_vertex_colour_map;

// Invariant: the debug overlay draws the same triangles at the same depth with another fragment shader.
invariant gl_Position;
out vec3 v_world;
flat out float v_level;
out vec3 v_vertex_colour;
// The fog and the aerial perspective between the camera and the vertex (atmosphereBetween): terrain.frag
// applies surface · a + rgb. Per vertex, not per pixel: on a software rasteriser the fragment shader runs
// for every lane of the 2×4-pixel blocks a triangle touches, several per pixel for triangles of a few pixels,
// so this is the cheaper place by far; the fog and the aerial volume are smooth over a triangle of the LOD
// meshes (a few pixels at τ), and the interpolated map differs from the per-pixel one by its curvature alone.
out vec4 v_atmosphere;

#ifdef KRAJINA_FAR_FIELD_HOLE
// The far field (gl/far_field.h, core/far_field.h): inside the fine window's footprint (x0, z0, x1, z1 in
// this field's metres) the coarse surface is lowered below the fine one, by base + perMetre·distance at full
// depth, ramping from 0 at the footprint's edge over `ramp` metres: the fine terrain wins the depth test
// where it is drawn, and a ray past its edge meets the coarse surface.
layout(location = 0) uniform vec4 u_far_field_hole;
layout(location = 1) uniform vec3 u_far_field_drop;  // base (m), per metre of distance, ramp (m)
#endif

void emitTerrainVertex(vec3 world, float level) {
#ifdef KRAJINA_FAR_FIELD_HOLE
  vec4 hole = u_far_field_hole;
  float inside = min(min(world.x - hole.x, hole.z - world.x), min(world.z - hole.y, hole.w - world.z));
  float depth = clamp(inside / u_far_field_drop.z, 0.0, 1.0);
  world.y -= depth * (u_far_field_drop.x + u_far_field_drop.y * length(world - frame.cameraPos.xyz));
#endif
  v_world = world;
  v_level = level;
  v_vertex_colour = vec3(0.0);
  if (KRAJINA_MATERIALS_MODE == KRAJINA_MATERIALS_VERTEX) {
    vec2 uv = (world.xz / terrain.spacing_m + 0.5) / vec2(terrain.widthSamples, terrain.heightSamples);
    v_vertex_colour = textureLod(u_vertex_colour_map, uv, 0.0).rgb;
  }
  gl_Position = frame.viewProjRel * vec4(world - frame.cameraPos.xyz, 1.0);
  // The vertex's place in the frame (the aerial volume's froxel column); one behind the camera reads the
  // volume's edge, where only triangles crossing the camera's plane, metres from it, interpolate it.
  vec2 screen_uv = clamp(gl_Position.xy / max(gl_Position.w, 1e-6) * 0.5 + 0.5, 0.0, 1.0);
  v_atmosphere = atmosphereBetween(world, screen_uv);
}
