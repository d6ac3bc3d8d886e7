#version 450 core
// DrawKind::GeoMipBlocks (de Boer 2000, thesis eq. 5–6): the static full-resolution vertex buffer, one draw per
// block with a base vertex; the vertices the next coarser level drops move by morph · δv. Block edges stitched
// to a coarser neighbour, or shared with one of the same level, carry their own morph (packed in the draw's
// code). Step for step the formula in core/include/krajina/core/geomipmap.h (CPU twin: geoMipVertexMorph).
#include "terrain_vertex.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 position_m;
layout(location = KRAJINA_ATTR_MORPH_DELTA) in float morph_delta_m;
layout(location = KRAJINA_ATTR_DRAW_A) in vec4 draw_a;   // per draw: x = the block's morph factor t
layout(location = KRAJINA_ATTR_DRAW_I) in uvec4 draw_i;  // per draw: x = base vertex, y = code, z = side S

void main() {
  uint width = uint(terrain.widthSamples);
  uint local = uint(gl_VertexID) - draw_i.x;  // gl_VertexID includes the base vertex
  int i = int(local % width), j = int(local / width);
  uint code = draw_i.y;
  uint level = code & 15u, coarser = (code >> 4) & 15u;
  int side = int(draw_i.z);
  int k = j == 0 ? 0 : i == side ? 1 : j == side ? 2 : i == 0 ? 3 : -1;  // edge N, E, S, W or inside
  float m = k < 0 ? draw_a.x : float((code >> (8u + 6u * uint(k))) & 63u) / 63.0;
  uint level_here = k < 0 ? level : level + ((coarser >> uint(k)) & 1u);
  if (findLSB(uint(i | j)) != int(level_here)) m = 0.0;  // only what the next level drops morphs
  vec3 world = vec3(position_m.x, position_m.y - m * morph_delta_m, position_m.z);
  emitTerrainVertex(world, float(level));
}
