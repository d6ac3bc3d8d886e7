#version 450 core
// A skybox at infinity (w = 0, depth 0 in reversed-Z): the cube of core/skydome.h buildSkybox(). The textured
// box passes its direction to the fragment shader; the vertex-coloured one (the thesis's) colours its 8
// corners here.
#include "frame.glsl"
#include "sky_common.glsl"

layout(location = KRAJINA_ATTR_SKY_DIRECTION) in vec3 direction;
out vec3 v_direction;
out vec3 v_color;

void main() {
  v_direction = direction;
  v_color = skyColor(normalize(direction));
  gl_Position = frame.viewProjRel * vec4(direction, 0.0);
}
