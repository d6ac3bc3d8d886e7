#version 450 core
// The resolve: the frame's linear HDR colour (RGBA16F, every surface's radiance added in linear units) through
// the display transform (tonemap.glsl) into the output framebuffer. The frame's only tone mapping. A frame
// rendered at a smaller scale (FrameSettings::renderScale) is upscaled here, bilinearly; one at the output's
// size reads its texels (KRAJINA_RESOLVE_SAME_SIZE, the resolve's second program).
#include "frame.glsl"
#include "tonemap.glsl"

layout(binding = KRAJINA_TEX_HDR_COLOR) uniform sampler2D u_hdr;

layout(location = 0) uniform vec2 u_output_size;  // pixels
out vec4 out_color;

void main() {
#ifdef KRAJINA_RESOLVE_SAME_SIZE
  // The frame at the output's size: its own texel, not filtered (a software rasteriser's bilinear fetch
  // costs four; at the texel's centre it gives the same value).
  vec3 linear = texelFetch(u_hdr, ivec2(gl_FragCoord.xy), 0).rgb;
#else
  vec3 linear = textureLod(u_hdr, gl_FragCoord.xy / u_output_size, 0.0).rgb;
#endif
  out_color = vec4(toDisplay(linear, frame.exposure, gl_FragCoord.xy), 1.0);
}
