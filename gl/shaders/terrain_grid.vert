#version 450 core
// DrawKind::GridInstances (CDLOD, Strugar 2009): one shared N×N grid per selected node, displaced from the
// height texture; odd vertices slide onto their even neighbours as the camera distance crosses their morph
// band (per node, interpolated from its corners), so a node meets its coarser neighbour without seams. This
// is step for step the formula in core/include/krajina/core/cdlod.h ("The vertex position"), whose CPU twin
// is cdlodGridVertex.
#include "terrain_vertex.glsl"
#include "height.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 grid_pos;  // (i/N, 0, j/N)
layout(location = KRAJINA_ATTR_DRAW_A) in vec4 draw_a;      // per draw: origin x, origin z, size, level
layout(location = KRAJINA_ATTR_DRAW_B) in vec4 draw_b;      // per draw: morph range R at NW, NE, SW, SE
layout(location = KRAJINA_ATTR_DRAW_I) in uvec4 draw_i;     // per draw: N, bits of σ, unused, unused

// Steps 3–8 for grid vertex ij: k of the even vertex it slides onto.
float morphK(vec2 ij, vec2 o, float q, vec2 extent, float sigma) {
  vec2 p = o + ij * q;                                       // 3. unmorphed vertex
  vec2 f = ij - 2.0 * floor(ij / 2.0);                       // 4. 1 on odd grid lines
  vec2 beyond = step(extent, p);                             // p >= E, per component
  vec2 t = mix(o + (ij - f) * q, extent, beyond);            // 5. the even vertex it slides onto
  float d = length(vec3(t.x, heightAtWorld(t), t.y) - frame.cameraPos.xyz);  // 6.
  vec2 uv = mix((ij - f) / float(draw_i.x), (extent - o) / draw_a.z, beyond);  // 7. its morph band
  float range = mix(mix(draw_b.x, draw_b.y, uv.x), mix(draw_b.z, draw_b.w, uv.x), uv.y);
  float m0 = sigma * range, m1 = 0.99 * range;
  float k = clamp((d - m0) / (m1 - m0), 0.0, 1.0);           // 8.
  return k >= 0.995 ? 1.0 : k;
}

void main() {
  float n = float(draw_i.x);
  float sigma = uintBitsToFloat(draw_i.y);
  vec2 o = draw_a.xy;
  vec2 ij = round(grid_pos.xz * n);                          // 1. grid indices
  float q = draw_a.z / n;                                    // 2. quad size
  vec2 p = o + ij * q;
  vec2 f = ij - 2.0 * floor(ij / 2.0);
  vec2 extent = (vec2(terrain.widthSamples, terrain.heightSamples) - 1.0) * terrain.spacing_m;
  vec2 beyond = step(extent, p);
  float k = morphK(ij, o, q, extent, sigma);
  // 8b. a block's centre leads its NW corner's vertices by a share of what is left (core's kCdlodCentreLead,
  // a quarter, defined when the drawer builds this program), as far as the block's east and south edge
  // midpoints have morphed (cdlodCentreK)
  if (f.x * f.y > 0.5 && beyond.x + beyond.y < 0.5)
    k += (1.0 - k) * KRAJINA_CDLOD_CENTRE_LEAD *
         (morphK(ij + vec2(1.0, 0.0), o, q, extent, sigma) * morphK(ij + vec2(0.0, 1.0), o, q, extent, sigma));
  vec2 xz = mix(o + (ij - f * k) * q, extent, beyond);       // 9.
  vec3 world = vec3(xz.x, heightAtWorld(xz), xz.y);          // 10.
  emitTerrainVertex(world, draw_a.w);
}
