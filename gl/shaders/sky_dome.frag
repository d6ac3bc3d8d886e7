#version 450 core
#include "frame.glsl"
#include "sky_common.glsl"

in vec3 v_color;
out vec4 out_color;

void main() { out_color = vec4(v_color, 1.0); }  // linear: the resolve tone-maps
