#version 450 core
// Aerial perspective volume (Hillaire §5.4): one invocation per froxel column of the camera frustum marches
// its view ray through N equal depth slices up to u_params.y km; slice k stores the light scattered towards
// the viewer (rgb, per unit solar irradiance per steradian) and the mean transmittance (a) from the viewer to
// the slice's far end, (k + 1)·D/N (or to sea level, where the ray meets it first). One midpoint sample per
// slice, integrated analytically as in the sky.
#include "atmosphere.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = KRAJINA_IMAGE_OUT, rgba16f) uniform writeonly image3D u_out;
layout(binding = KRAJINA_TEX_TRANSMITTANCE) uniform sampler2D u_transmittance;
layout(binding = KRAJINA_TEX_MULTI_SCATTERING) uniform sampler2D u_multi;

layout(location = 0) uniform vec4 u_params;  // x: viewer altitude (km), y: depth D (km)
layout(location = 1) uniform mat4 u_inv_view_proj;  // clip → world directions (camera at the origin)
layout(location = 2) uniform vec3 u_sun;            // unit, towards the sun, world frame

void main() {
  ivec3 size = imageSize(u_out);
  ivec2 column = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(column, size.xy))) return;
  vec2 ndc = (vec2(column) + 0.5) / vec2(size.xy) * 2.0 - 1.0;
  vec4 p = u_inv_view_proj * vec4(ndc, 1.0, 1.0);
  vec3 dir = normalize(p.xyz / p.w);
  vec3 origin = vec3(0.0, atmo.radii.x + u_params.x, 0.0);
  float nu = dot(dir, u_sun);
  float rp = rayleighPhase(nu), mp = miePhase(nu);
  float slice = u_params.y / float(size.z);
  // Like the sky, the ray ends at the planet's surface (sea level): slices beyond keep the value there.
  float r0 = origin.y, mu0 = dir.y;
  float t_end = rayIntersectsGround(r0, mu0) ? distanceToGround(r0, mu0) : 1e30;
  vec3 radiance = vec3(0.0), transmittance = vec3(1.0);
  for (int k = 0; k < size.z; ++k) {
    float t0 = float(k) * slice;
    float dt = clamp(t_end - t0, 0.0, slice);
    vec3 pos = origin + dir * (t0 + 0.5 * dt);
    float r_p = length(pos);
    float mu_s = dot(pos, u_sun) / r_p;
    Medium m = sampleMedium(r_p - atmo.radii.x);
    vec3 source = sampleTransmittance(u_transmittance, r_p, mu_s) *
                      (m.rayleigh_scattering * rp + m.mie_scattering * mp) +
                  (m.rayleigh_scattering + m.mie_scattering) * sampleMultiScattering(u_multi, r_p, mu_s);
    vec3 seg_t = exp(-m.extinction * dt);
    radiance += transmittance * source * segmentIntegral(m.extinction, seg_t, dt);
    transmittance *= seg_t;
    imageStore(u_out, ivec3(column, k), vec4(radiance, dot(transmittance, vec3(1.0 / 3.0))));
  }
}
