#version 450 core
// The sea surface (gl/sea.h): one quad over the map's rectangle at sea level, camera-relative; no vertex
// buffer (gl_VertexID 0..3 as a triangle strip).
#include "frame.glsl"

layout(location = 0) uniform vec4 u_sea;  // x: sea level in m, y: extent x in m, z: extent z in m

out vec3 v_world;

void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1)) * u_sea.yz;
  v_world = vec3(corner.x, u_sea.x, corner.y);
  gl_Position = frame.viewProjRel * vec4(v_world - frame.cameraPos.xyz, 1.0);
}
