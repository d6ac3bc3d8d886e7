#version 450 core
// Emissive, limb-darkened by the angle between the normal and the viewer (Eddington's law, u = 0.6, as the
// sprite); the far side is discarded. Added to the sky, as the quad and disc are.
#include "frame.glsl"
#include "sky_common.glsl"

in vec3 v_normal;
in vec3 v_to_viewer;
flat in int v_mirrored;
out vec4 out_color;

void main() {
  // The far side: by the triangle's winding, so that at the silhouette, where the interpolated normal of a far
  // triangle can still face the viewer, no pixel gets the sun twice (it is added to the sky).
  if (gl_FrontFacing == (v_mirrored == 0)) discard;
  float mu = dot(normalize(v_normal), normalize(v_to_viewer));
  if (mu <= 0.0) discard;
  vec3 light = sky.sunColor.rgb * sky.sunColor.w;
  float limb = 1.0 - 0.6 * (1.0 - mu);
  out_color = vec4(light * limb, 1.0);  // radiance, added to the sky's in the HDR frame
}
