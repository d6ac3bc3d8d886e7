#version 450 core
// Sky-view LUT (atmosphere.h [Sky-view LUT], Hillaire §5.3) for the viewer's altitude and the sun's zenith
// angle: each texel integrates single + multiple scattering to the ground or the top of the atmosphere.
#include "atmosphere.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = KRAJINA_IMAGE_OUT, rgba32f) uniform writeonly image2D u_out;
layout(binding = KRAJINA_TEX_TRANSMITTANCE) uniform sampler2D u_transmittance;
layout(binding = KRAJINA_TEX_MULTI_SCATTERING) uniform sampler2D u_multi;

layout(location = 0) uniform vec4 u_params;  // x: viewer altitude (km), y: sun zenith cosine, z: steps

void main() {
  ivec2 size = imageSize(u_out);
  ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(texel, size))) return;
  float r = atmo.radii.x + u_params.x;
  float mu, cos_phi;
  skyViewViewFromUnit(r, vec2(texel) / vec2(size - 1), mu, cos_phi);
  float sin_theta = sqrt(max(0.0, 1.0 - mu * mu));
  float sin_phi = sqrt(max(0.0, 1.0 - cos_phi * cos_phi));
  vec3 dir = vec3(sin_theta * cos_phi, mu, sin_theta * sin_phi);
  float mu_s = u_params.y;
  vec3 sun = vec3(sqrt(max(0.0, 1.0 - mu_s * mu_s)), mu_s, 0.0);
  Scattering s = integrateScattering(u_transmittance, u_multi, false, vec3(0.0, r, 0.0), dir, sun, 1e30,
                                     int(u_params.z));
  imageStore(u_out, texel, vec4(s.radiance, 1.0));
}
