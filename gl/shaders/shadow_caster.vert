#version 450 core
// The sun's depth pass (gl/shadow_map.h): an N×N grid over the terrain, heights from the height texture.
#include "frame.glsl"
#include "height.glsl"

layout(location = 0) uniform mat4 u_light_view_proj;  // world metres → light clip
layout(location = 1) uniform vec4 u_grid;             // x: vertices per side, y, z: metres per step in x, z

void main() {
  int n = int(u_grid.x);
  vec2 xz = vec2(gl_VertexID % n, gl_VertexID / n) * u_grid.yz;
  gl_Position = u_light_view_proj * vec4(xz.x, heightAtWorld(xz), xz.y, 1.0);
}
