#version 450 core
#include "frame.glsl"
#include "sky_common.glsl"

in vec3 v_color;
out vec4 out_color;

void main() { out_color = vec4(toDisplay(v_color, gl_FragCoord.xy), 1.0); }
