#version 450 core
// Irradiance from the sky onto a horizontal surface (atmosphere.h skyIrradiance): ∫ L·cos θ dω over the upper
// hemisphere from the sky-view LUT, midpoint rule on 16×32 cells in (cos θ, φ); 64 invocations, a shared
// reduction, one RGBA32F texel out. The terrain reads it as its ambient light, so nothing is read back.
#include "atmosphere.glsl"

layout(local_size_x = 64) in;
layout(binding = KRAJINA_IMAGE_OUT, rgba32f) uniform writeonly image2D u_out;
layout(binding = KRAJINA_TEX_SKY_VIEW) uniform sampler2D u_sky_view;
layout(location = 0) uniform vec4 u_params;  // x: viewer altitude (km)

shared vec3 s_sum[64];

void main() {
  const int n = 16;
  uint id = gl_LocalInvocationIndex;
  float r = atmo.radii.x + u_params.x;
  vec3 sum = vec3(0.0);
  for (uint cell = id; cell < uint(2 * n * n); cell += 64u) {
    int i = int(cell) / (2 * n), j = int(cell) % (2 * n);
    float mu = (float(i) + 0.5) / float(n);
    float phi = (float(j) + 0.5) / float(2 * n) * 2.0 * kPi;
    sum += sampleSkyViewLocal(u_sky_view, r, mu, cos(phi)) * mu;
  }
  s_sum[id] = sum;
  barrier();
  for (uint stride = 32u; stride > 0u; stride >>= 1) {
    if (id < stride) s_sum[id] += s_sum[id + stride];
    barrier();
  }
  if (id == 0u) imageStore(u_out, ivec2(0), vec4(s_sum[0] * (kPi / float(n * n)), 1.0));
}
