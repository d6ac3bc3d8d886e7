#version 450 core
// The resolve: the frame's linear HDR colour (RGBA16F, every surface's radiance added in linear units) through
// the display transform (tonemap.glsl) into the output framebuffer. The frame's only tone mapping.
#include "frame.glsl"
#include "tonemap.glsl"

layout(binding = KRAJINA_TEX_HDR_COLOR) uniform sampler2D u_hdr;

out vec4 out_color;

void main() {
  vec3 linear = texelFetch(u_hdr, ivec2(gl_FragCoord.xy), 0).rgb;
  out_color = vec4(toDisplay(linear, frame.exposure, gl_FragCoord.xy), 1.0);
}
