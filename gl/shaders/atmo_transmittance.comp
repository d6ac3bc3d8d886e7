#version 450 core
// Transmittance LUT (atmosphere.h [Transmittance LUT]): texel (x, y) holds exp(−∫ extinction) from its (r, μ)
// to the top of the atmosphere, ground ignored, by the midpoint rule in 40 steps.
#include "atmosphere.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = KRAJINA_IMAGE_OUT, rgba32f) uniform writeonly image2D u_out;

void main() {
  ivec2 size = imageSize(u_out);
  ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(texel, size))) return;
  float r, mu;
  transmittanceRMuFromUnit(vec2(texel) / vec2(size - 1), r, mu);
  const int steps = 40;
  float dt = distanceToTop(r, mu) / float(steps);
  vec3 depth = vec3(0.0);
  for (int k = 0; k < steps; ++k) {
    float t = (float(k) + 0.5) * dt;
    float r_t = sqrt(r * r + t * t + 2.0 * r * mu * t);
    depth += sampleMedium(r_t - atmo.radii.x).extinction;
  }
  imageStore(u_out, texel, vec4(exp(-depth * dt), 1.0));
}
