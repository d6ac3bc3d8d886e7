#version 450 core
// The sky per pixel (SkyTier::Pixel), behind the terrain.
#include "frame.glsl"
#include "sky_common.glsl"

in vec2 v_ndc;
out vec4 out_color;

void main() {
  // The view ray through this pixel: unproject a point on the near plane (depth 1 in reversed-Z).
  vec4 p = frame.invViewProjRel * vec4(v_ndc, 1.0, 1.0);
  vec3 dir = normalize(p.xyz / p.w);
  out_color = vec4(skyColor(dir), 1.0);  // linear: the resolve tone-maps
}
