#version 450 core
// DrawKind::Clusters (RUSTiC, Pomeranz 2000): the library's cluster shape, a lattice of (u, v) in 0..S, mapped
// onto one bintree triangle per draw; every vertex lands on a heightmap sample, whose height it fetches. The
// CPU twin is expandClusters (core/include/krajina/core/rustic.h): the same integer sample, so clusters that
// share an edge share its vertices bit for bit.
#include "terrain_vertex.glsl"
#include "height.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 lattice;  // (u, 0, v)
layout(location = KRAJINA_ATTR_DRAW_A) in vec4 draw_a;     // per draw: apex (x, z), hypotenuse end 0 (x, z), samples
layout(location = KRAJINA_ATTR_DRAW_B) in vec4 draw_b;     // per draw: hypotenuse end 1 (x, z), unused, unused
layout(location = KRAJINA_ATTR_DRAW_I) in uvec4 draw_i;    // per draw: S, the triangle's depth, unused, unused

void main() {
  ivec2 apex = ivec2(draw_a.xy), du = ivec2(draw_a.zw) - apex, dv = ivec2(draw_b.xy) - apex;
  ivec2 uv = ivec2(round(lattice.xz));
  ivec2 s = apex + (uv.x * du + uv.y * dv) / int(draw_i.x);
  vec3 world = vec3(float(s.x) * terrain.spacing_m, texelFetch(u_height, s, 0).r, float(s.y) * terrain.spacing_m);
  emitTerrainVertex(world, float(draw_i.y));
}
