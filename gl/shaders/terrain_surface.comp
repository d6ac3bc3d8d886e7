#version 450 core
// The terrain's surface texture (gl/terrain_lighting.h, surface.glsl): per sample, the central differences
// of the heights along x and z (clamped at the border, as the height texture's sampler clamps), the sky
// visibility and the sun visibility (the exact sweep's): what terrain.frag reads for its normal, its ambient
// light and its sun's shadow, one fetch instead of six. Written whole when the terrain is made and when a
// streamed field replaces the heights; a new sun's map goes into a alone, in bands (terrain_surface_sun.comp).
#include "height.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = KRAJINA_TEX_SKY_VISIBILITY) uniform sampler2D u_sky_visibility;
// The sweep's sun visibility; an east–west sun's arrives transposed (width rows of height values).
layout(binding = KRAJINA_TEX_SUN_VISIBILITY) uniform sampler2D u_sun_visibility;
layout(location = 0) uniform int u_sun_transposed;
layout(binding = KRAJINA_IMAGE_OUT, rgba16f) uniform writeonly image2D u_out;

void main() {
  ivec2 size = imageSize(u_out);
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, size))) return;
  ivec2 last = size - 1;
  float east = texelFetch(u_height, min(p + ivec2(1, 0), last), 0).r;
  float west = texelFetch(u_height, max(p - ivec2(1, 0), ivec2(0)), 0).r;
  float south = texelFetch(u_height, min(p + ivec2(0, 1), last), 0).r;
  float north = texelFetch(u_height, max(p - ivec2(0, 1), ivec2(0)), 0).r;
  float sun = texelFetch(u_sun_visibility, u_sun_transposed != 0 ? p.yx : p, 0).r;
  imageStore(u_out, p, vec4(east - west, south - north, texelFetch(u_sky_visibility, p, 0).r, sun));
}
