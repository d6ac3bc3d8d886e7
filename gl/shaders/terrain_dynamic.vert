#version 450 core
// DrawKind::DynamicMesh (ROAM): this frame's own mesh in world metres, streamed by the CPU; the geomorph is
// already in the positions (roam.h), so the vertex shader only transforms.
#include "frame.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 position_m;

// Invariant: the debug overlay draws the same triangles at the same depth with another fragment shader.
invariant gl_Position;
out vec3 v_world;
flat out float v_level;

void main() {
  v_world = position_m;
  v_level = 0.0;
  gl_Position = frame.viewProjRel * vec4(position_m - frame.cameraPos.xyz, 1.0);
}
