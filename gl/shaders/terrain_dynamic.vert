#version 450 core
// DrawKind::DynamicMesh (ROAM). Two inputs (drawer_dynamic.cpp):
//  - the queues' stream (draw_i.x = 1): each vertex's geomorph attributes (StreamVertex, core/lod.h), morphed
//    here with the frame's uniforms (StreamMorph, in the draw record): roam.h's t from the distance to the
//    diamond's cylinder, y = mid + t·(height − mid). The CPU twin is roamStreamHeight (roam_lod.cpp): the same
//    operations in the same order, `precise` so that none is fused or reordered;
//  - the frame's own mesh (draw_i.x = 0: the rebuild, the queues after a jump), morphed on the CPU.
#include "terrain_vertex.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec4 vertex_a;  // x, height, z, mid (the list: x, y, z, 1)
layout(location = KRAJINA_ATTR_MORPH_DELTA) in vec4 vertex_b;  // bound, radius, low, high (the stream only)
layout(location = KRAJINA_ATTR_DRAW_A) in vec4 draw_a;  // eye (float), K (pixels per metre)
layout(location = KRAJINA_ATTR_DRAW_B) in vec4 draw_b;  // τ, μτ, the distances' margin, unused
layout(location = KRAJINA_ATTR_DRAW_I) in uvec4 draw_i;  // x: 1 for the stream

void main() {
  if (draw_i.x == 0u) {
    emitTerrainVertex(vertex_a.xyz, 0.0);
    return;
  }
  vec3 eye = draw_a.xyz;
  float tau = draw_b.x, split_at = draw_b.y;
  precise float dx = vertex_a.x - eye.x, dz = vertex_a.z - eye.z;
  precise float dxz = max(0.0, sqrt(dx * dx + dz * dz) - (vertex_b.y + draw_b.z));
  precise float dy = max(max(0.0, vertex_b.z - eye.y), eye.y - vertex_b.w);
  precise float d = sqrt(dxz * dxz + dy * dy);
  precise float e = draw_a.w * vertex_b.x;
  precise float p = d > 0.0 ? e / d : (e > 0.0 ? uintBitsToFloat(0x7F800000u) : 0.0);  // +inf
  precise float t = tau > split_at ? clamp((p - split_at) / (tau - split_at), 0.0, 1.0) : 1.0;
  precise float y = t >= 1.0 ? vertex_a.y : vertex_a.w + t * (vertex_a.y - vertex_a.w);
  emitTerrainVertex(vec3(vertex_a.x, y, vertex_a.z), 0.0);
}
