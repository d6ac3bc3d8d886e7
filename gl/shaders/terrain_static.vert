#version 450 core
// DrawKind::StaticRanges: the method's static mesh in world metres, drawn with a base vertex per range; a
// geomorphing range moves each vertex down by morph · δv (thesis eq. 6), δv from the mesh (0 without one).
#include "frame.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 position_m;
layout(location = KRAJINA_ATTR_MORPH_DELTA) in float morph_delta_m;
layout(location = KRAJINA_ATTR_DRAW_A) in vec4 draw_a;  // per draw: x = morph factor t, y = level

// Invariant: the debug overlay draws the same triangles at the same depth with another fragment shader.
invariant gl_Position;
out vec3 v_world;
flat out float v_level;

void main() {
  vec3 p = position_m;
  p.y -= draw_a.x * morph_delta_m;
  v_world = p;
  v_level = draw_a.y;
  gl_Position = frame.viewProjRel * vec4(p - frame.cameraPos.xyz, 1.0);
}
