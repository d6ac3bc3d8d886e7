#version 450 core
// DrawKind::GridInstances (CDLOD, Strugar 2009): one shared N×N grid per selected node, displaced from the
// height texture; odd vertices slide onto their even neighbours as the camera distance crosses the node's
// morph range, so a node meets its coarser neighbour without seams. This is step for step the formula in
// core/include/krajina/core/cdlod.h ("The vertex position"), whose CPU twin is cdlodGridVertex.
#include "terrain_vertex.glsl"
#include "height.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 grid_pos;  // (i/N, 0, j/N)
layout(location = KRAJINA_ATTR_DRAW_A) in vec4 draw_a;      // per draw: origin x, origin z, size, level
layout(location = KRAJINA_ATTR_DRAW_B) in vec4 draw_b;      // per draw: morph start, morph end, N, unused

void main() {
  float n = draw_b.z;
  vec2 o = draw_a.xy;
  vec2 ij = round(grid_pos.xz * n);                          // 1. grid indices
  float q = draw_a.z / n;                                    // 2. quad size
  vec2 p = o + ij * q;                                       // 3. unmorphed vertex
  vec2 f = ij - 2.0 * floor(ij / 2.0);                       // 4. 1 on odd grid lines
  vec2 extent = (vec2(terrain.widthSamples, terrain.heightSamples) - 1.0) * terrain.spacing_m;
  vec2 beyond = step(extent, p);                             // p >= E, per component
  vec2 t = mix(o + (ij - f) * q, extent, beyond);            // 5. the even vertex it slides onto
  float d = length(vec3(t.x, heightAtWorld(t), t.y) - frame.cameraPos.xyz);  // 6.
  float k = clamp((d - draw_b.x) / (draw_b.y - draw_b.x), 0.0, 1.0);        // 7.
  if (k >= 0.995) k = 1.0;
  vec2 xz = mix(o + (ij - f * k) * q, extent, beyond);       // 8.
  vec3 world = vec3(xz.x, heightAtWorld(xz), xz.y);          // 9.
  emitTerrainVertex(world, draw_a.w);
}
