#version 450 core
// The surface texture's sun channel alone (gl/terrain_lighting.h, surface.glsl), rows u_row0 on: once the sun
// stands still, its a = the sun visibility is rewritten in place, a band of rows a frame, and the heights'
// differences and the sky visibility are left as terrain_surface.comp wrote them — one load and one fetch a
// texel instead of six.
#include "uniform_blocks.h"

layout(local_size_x = 8, local_size_y = 8) in;
// The sweep's sun visibility; an east–west sun's arrives transposed (width rows of height values).
layout(binding = KRAJINA_TEX_SUN_VISIBILITY) uniform sampler2D u_sun_visibility;
layout(location = 0) uniform int u_sun_transposed;
layout(location = 1) uniform int u_row0;
layout(binding = KRAJINA_IMAGE_OUT, rgba16f) uniform image2D u_surface;

void main() {
  ivec2 size = imageSize(u_surface);
  ivec2 p = ivec2(gl_GlobalInvocationID.xy) + ivec2(0, u_row0);
  if (any(greaterThanEqual(p, size))) return;
  vec4 s = imageLoad(u_surface, p);
  s.a = texelFetch(u_sun_visibility, u_sun_transposed != 0 ? p.yx : p, 0).r;
  imageStore(u_surface, p, s);
}
