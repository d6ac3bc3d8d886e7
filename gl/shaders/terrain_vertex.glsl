// What every terrain drawer's vertex shader hands terrain.frag (and terrain_overlay.frag): the world
// position, the draw's LOD level and, for --materials vertex, the colour map read at the vertex (the thesis's
// vertex colours, interpolated over the triangle).
#include "frame.glsl"
#include "shading_variant.glsl"

layout(binding = KRAJINA_TEX_COLOUR_MAP) uniform sampler2D u_vertex_colour_map;

// Invariant: the debug overlay draws the same triangles at the same depth with another fragment shader.
invariant gl_Position;
out vec3 v_world;
flat out float v_level;
out vec3 v_vertex_colour;

void emitTerrainVertex(vec3 world, float level) {
  v_world = world;
  v_level = level;
  v_vertex_colour = vec3(0.0);
  if (KRAJINA_MATERIALS_MODE == KRAJINA_MATERIALS_VERTEX) {
    vec2 uv = (world.xz / terrain.spacing_m + 0.5) / vec2(terrain.widthSamples, terrain.heightSamples);
    v_vertex_colour = textureLod(u_vertex_colour_map, uv, 0.0).rgb;
  }
  gl_Position = frame.viewProjRel * vec4(world - frame.cameraPos.xyz, 1.0);
}
