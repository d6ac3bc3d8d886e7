// The terrain's surface texture (terrain_surface.comp, gl/terrain_lighting.h), RGBA16F, one texel per sample
// like the height texture: r, g = H(i+1, j) − H(i−1, j), H(i, j+1) − H(i, j−1); b = the sky visibility;
// a = the exact sweep's sun visibility (gl/terrain_lighting.h: composed once the sun stands still).
// Bilinear filtering commutes with a shift by whole texels, so its r, g at a point equal the difference of
// the bilinear heights one sample either side (what the normal took four height fetches for), up to the
// half float's rounding (2^-11 of the difference) and within half a sample of the border.
#include "uniform_blocks.h"

layout(binding = KRAJINA_TEX_SURFACE) uniform sampler2D u_surface;

vec4 terrainSurfaceAtSample(vec2 sample_pos) {
  return textureLod(u_surface, (sample_pos + 0.5) / vec2(terrain.widthSamples, terrain.heightSamples), 0.0);
}
// The normal of the bilinear heightmap from its central differences over two samples.
vec3 terrainNormalFromDifferences(vec2 d) { return normalize(vec3(-d.x, 2.0 * terrain.spacing_m, -d.y)); }
