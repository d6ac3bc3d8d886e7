#version 450 core
// The splat cache's fill (gl/splat_cache.h): one fragment per texel of a level, drawn into its texture array
// layer through a scissor over the toroidal piece being filled. The texel's splat is splat.glsl's, at the
// texel's centre on the heightmap's surface, with the terrain's normal there and the texel's footprint as the
// derivatives (so the layers' mips match the texel size); the macro variation is baked in.
#include "frame.glsl"
#include "height.glsl"
#include "surface.glsl"
#include "splat.glsl"

// xy: the world texel of address (0, 0) for this piece (world texel = address + xy), z: the level's texel in
// metres.
layout(location = 0) uniform vec4 u_fill;

layout(location = 0) out vec4 out_albedo;  // encodeCacheAlbedo (splat.glsl)
layout(location = 1) out vec4 out_tilt;    // encodeCacheTilt (splat.glsl)

void main() {
  vec2 g = floor(gl_FragCoord.xy) + u_fill.xy;
  float t = u_fill.z;
  vec2 xz = (g + 0.5) * t;
  vec2 sample_pos = xz / terrain.spacing_m;
  // The terrain's normal, as terrain.frag's (surface.glsl: central differences of the bilinear heights).
  float s = terrain.spacing_m;
  vec2 d = terrainSurfaceAtSample(sample_pos).xy;
  float dhx = d.x, dhz = d.y;
  vec3 n = terrainNormalFromDifferences(d);
  vec3 world = vec3(xz.x, heightAtSample(sample_pos), xz.y);
  // The texel's footprint on the surface: t along x and z, with the slope's rise.
  Footprint fp = Footprint(vec3(t, t * dhx / (2.0 * s), 0.0), vec3(0.0, t * dhz / (2.0 * s), t));
  vec2 map_uv = (sample_pos + 0.5) / vec2(terrain.widthSamples, terrain.heightSamples);
  float variation = texture(u_detail, macroUv(xz)).r;
  SplatTexel st = splatTexel(world, fp, n, map_uv, variation);
  out_albedo = vec4(encodeCacheAlbedo(st.albedo), 1.0);
  out_tilt = vec4(encodeCacheTilt(st.tilt), 1.0);
}
