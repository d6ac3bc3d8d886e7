#version 450 core
// Multiple-scattering LUT (atmosphere.h [Multiple scattering], Hillaire §5.5): Ψ_ms = L₂ / (1 − f_ms) from 8×8
// directions on an equal-area grid, 20 segments each, for the texel's radius and sun zenith cosine.
#include "atmosphere.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = KRAJINA_IMAGE_OUT, rgba32f) uniform writeonly image2D u_out;
layout(binding = KRAJINA_TEX_TRANSMITTANCE) uniform sampler2D u_transmittance;

void main() {
  ivec2 size = imageSize(u_out);
  ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(texel, size))) return;
  vec2 unit = vec2(texel) / vec2(size - 1);
  float mu_s = clamp(2.0 * unit.x - 1.0, -1.0, 1.0);
  float r = atmo.radii.x + unit.y * (atmo.radii.y - atmo.radii.x);
  vec3 origin = vec3(0.0, r, 0.0);
  vec3 sun = vec3(sqrt(max(0.0, 1.0 - mu_s * mu_s)), mu_s, 0.0);
  const int n = 8;
  vec3 second_order = vec3(0.0), f_ms = vec3(0.0);
  for (int i = 0; i < n; ++i) {
    float phi = 2.0 * kPi * (float(i) + 0.5) / float(n);
    for (int j = 0; j < n; ++j) {
      float cos_theta = 1.0 - 2.0 * (float(j) + 0.5) / float(n);
      float sin_theta = sqrt(max(0.0, 1.0 - cos_theta * cos_theta));
      vec3 dir = vec3(sin_theta * cos(phi), cos_theta, sin_theta * sin(phi));
      Scattering s = integrateScattering(u_transmittance, u_transmittance, true, origin, dir, sun, 1e30, 20);
      second_order += s.radiance;
      f_ms += s.f_ms;
    }
  }
  float weight = 1.0 / float(n * n);
  imageStore(u_out, texel, vec4(second_order * weight / (vec3(1.0) - f_ms * weight), 1.0));
}
