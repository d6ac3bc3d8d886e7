#version 450 core
// The sun: a camera-facing quad along the light direction at infinity (depth 0), its half size tan(α) with
// α the sprite's angular half size; corners from gl_VertexID (a 4-vertex strip), no vertex buffer.
#include "frame.glsl"
#include "sky_common.glsl"

out vec2 v_local;  // −1..1 across the quad

void main() {
  vec3 d = sky.sunDirection.xyz;
  vec3 up_hint = abs(d.y) > 0.99 ? vec3(0.0, 0.0, -1.0) : vec3(0.0, 1.0, 0.0);
  vec3 right = normalize(cross(d, up_hint));
  vec3 up = cross(right, d);
  v_local = vec2(float(gl_VertexID & 1) * 2.0 - 1.0, float(gl_VertexID >> 1) * 2.0 - 1.0);
  vec3 corner = d + sky.sunQuadHalfTan * (v_local.x * right + v_local.y * up);
  gl_Position = frame.viewProjRel * vec4(corner, 0.0);
}
