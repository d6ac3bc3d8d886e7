#version 450 core
#include "frame.glsl"

layout(location = KRAJINA_ATTR_POSITION) in vec3 position_m;  // world metres

out vec3 v_world;

void main() {
  v_world = position_m;
  gl_Position = frame.viewProjRel * vec4(position_m - frame.cameraPos.xyz, 1.0);
}
