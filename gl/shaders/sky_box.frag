#version 450 core
#include "frame.glsl"
#include "sky_common.glsl"

layout(binding = KRAJINA_TEX_SKY_CUBE) uniform samplerCube u_sky_cube;
layout(location = 0) uniform int u_textured;  // 1: the cube map, 0: the interpolated corner colours

in vec3 v_direction;
in vec3 v_color;
out vec4 out_color;

void main() {
  vec3 c = u_textured != 0 ? texture(u_sky_cube, v_direction).rgb : v_color;
  out_color = vec4(c, 1.0);  // linear: the resolve tone-maps
}
