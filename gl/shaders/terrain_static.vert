#version 450 core
// DrawKind::StaticRanges: the method's static mesh in world metres, drawn with a base vertex per range; a
// geomorphing range moves each vertex down by morph · δv (thesis eq. 6), δv from the mesh (0 without one).
#include "terrain_vertex.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 position_m;
layout(location = KRAJINA_ATTR_MORPH_DELTA) in float morph_delta_m;
layout(location = KRAJINA_ATTR_DRAW_A) in vec4 draw_a;  // per draw: x = morph factor t, y = level

void main() {
  vec3 p = position_m;
  p.y -= draw_a.x * morph_delta_m;
  emitTerrainVertex(p, draw_a.y);
}
