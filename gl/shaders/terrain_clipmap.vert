#version 450 core
// DrawKind::Clipmap (geometry clipmaps, Losasso & Hoppe 2004; GPU Gems 2 ch. 2): one static n × n local grid,
// drawn per level and block; heights from the level's layer of a toroidal RG32F texture array (h0 = the level's
// own height, h1 = the coarser level's surface there), blended towards h1 in the transition band. Step for
// step the formula in core/include/krajina/core/clipmap.h (CPU twin: ClipmapLod::drawnTriangles).
#include "terrain_vertex.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 position_m;  // x, z: the local lattice point (i, j)
layout(location = KRAJINA_ATTR_DRAW_A) in vec4 draw_a;   // per draw: (morph start m, morph end m, 0, 0)
layout(location = KRAJINA_ATTR_DRAW_I) in uvec4 draw_i;  // per draw: (corner x, corner z as int, level, N − 1)

layout(binding = KRAJINA_TEX_CLIPMAP) uniform sampler2DArray u_clipmap;

void main() {
  int level = int(draw_i.z), mask = int(draw_i.w);
  ivec2 g = ivec2(draw_i.xy) + ivec2(position_m.xz + 0.5);
  ivec2 p = g * (1 << level);
  ivec2 q = clamp(p, ivec2(0), ivec2(int(terrain.widthSamples), int(terrain.heightSamples)) - 1);
  vec2 t = texelFetch(u_clipmap, ivec3(g & mask, level), 0).rg;
  float y = t.r;
  if (draw_a.y > draw_a.x) {
    float d = max(abs(float(p.x) * terrain.spacing_m - frame.cameraPos.x),
                  abs(float(p.y) * terrain.spacing_m - frame.cameraPos.z));
    float alpha = clamp((d - draw_a.x) / (draw_a.y - draw_a.x), 0.0, 1.0);
    y += alpha * (t.g - t.r);
  }
  emitTerrainVertex(vec3(float(q.x) * terrain.spacing_m, y, float(q.y) * terrain.spacing_m), float(level));
}
