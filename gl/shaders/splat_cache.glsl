// The terrain's pixels reading the splat cache (gl/splat_cache.h, core/splat_cache.h): the splat's result kept
// in a texture clipmap around the camera, levels of texels t·2^k, each toroidally addressed (GL_REPEAT) in
// one layer of two RGBA8 texture arrays (the albedo's square root; the layers' normal tilt, 127 for none:
// gl/splat_cache.h).
//
// The level, fractional: from the pixel's footprint on the ground, the larger of its two screen axes (the
// direct splat's isotropic mip choice: the same blur at grazing angles, and no aliasing along the view),
// and at least the level whose window reaches the point (from its Chebyshev distance to the camera, so the
// outer half of each window blends into the next coarser level and no edge shows). The two levels around it
// are blended over the middle of the fraction (below; 2 or 4 bilinear fetches; the levels are the mips).
// Where a level does not hold the point (it lags the camera: its exact window, a texel of margin, a ramp of
// blendTexels), its share passes to the next level; where it is not valid (the camera outran it, and it is
// being refilled), its entry is the next valid coarser level's (gl/splat_cache.cpp), read in its place;
// what no level holds (beyond the levels filled, or before the first fill) is the colour map: the layers'
// mean colours, which differ from the splat's where height blending picks one layer of two (before the
// stand-ins, a camera outrunning the fine levels saw an olive band under it, with an edge where the cache
// took over).
layout(binding = KRAJINA_TEX_SPLAT_CACHE_ALBEDO) uniform sampler2DArray u_splat_cache_albedo;
layout(binding = KRAJINA_TEX_SPLAT_CACHE_TILT) uniform sampler2DArray u_splat_cache_tilt;

// How much of active level k (its block entry lv) holds xz: 0 outside its valid window (or when it is not
// valid), 1 from blendTexels inside its edge. The window a bilinear read is exact in: a texel inside the n ×
// n texels from lv.xy (the texel 1 / (n · z): exact for power-of-two sizes, within an ulp otherwise, far
// inside that texel's inset).
float splatCacheCoverage(int k, vec4 lv, vec2 xz) {
  float texel = 1.0 / (splatCache.texels * lv.z);
  vec2 d = min(xz - (lv.xy + texel), (lv.xy + (splatCache.texels - 1.0) * texel) - xz);
  float ramp = splatCache.blendTexels * texel;
  return k >= splatCache.levels || lv.w < 0.0 ? 0.0 : clamp(min(d.x, d.y) / ramp, 0.0, 1.0);
}

SplatTexel splatCacheFetch(vec4 lv, vec2 xz) {
  // The toroidal coordinate in windows, less the whole windows to the window's corner (lv.xy · z = its
  // texel origin / n: exact in float for the power-of-two texels and n of the default layout, within an ulp
  // otherwise), which keeps it small; GL_REPEAT makes any whole base read the same.
  vec3 uv = vec3(xz * lv.z - floor(lv.xy * lv.z), max(lv.w, 0.0));
  SplatTexel t;
  // The levels have one mip each: an explicit level 0 (these reads may sit in non-uniform control flow).
  t.albedo = decodeCacheAlbedo(textureLod(u_splat_cache_albedo, uv, 0.0).rgb);
  t.tilt = decodeCacheTilt(textureLod(u_splat_cache_tilt, uv, 0.0).rgb);
  return t;
}

// The blend between two levels runs over the middle of the fractional level only (as GPUs' "brilinear"
// filtering does): outside it a pixel reads one level, and each level's reads sit in a loop run while a
// pixel of the block needs them (a software rasteriser runs both sides of a branch but leaves a loop once
// none of its pixels needs another pass; the body runs at least once: llvmpipe ran a loop that no pixel
// entered as dear as one they all did), so most blocks read two textures instead of four. Measured with the
// cache's schedule change or alone, three loaded rounds of `bench flight --pass-times`: the near pass's CPU
// 0.79–0.93× of the full blend's.
const float kSplatCacheBlendFrom = 0.3, kSplatCacheBlendTo = 0.7;

// The cached splat at xz (colour: the colour map's there); nothing is read where `wanted` is false (the pixel
// shows the colour map alone).
SplatTexel cachedSplat(vec2 xz, Footprint fp, vec3 colour, bool wanted) {
  float footprint = max(length(fp.dx.xz), length(fp.dy.xz));
  vec2 away = abs(xz - frame.cameraPos.xz);
  float reach = max(away.x, away.y) * splatCache.invReach0;
  float lambda = max(log2(max(footprint * splatCache.invFinestTexel, 2.0 * reach)), 0.0);
  int a = min(int(lambda), KRAJINA_SPLAT_CACHE_MAX_LEVELS - 2);
  float f = clamp(lambda - float(a), 0.0, 1.0);
  f = smoothstep(kSplatCacheBlendFrom, kSplatCacheBlendTo, f);
  vec4 lv1 = splatCache.level[a], lv2 = splatCache.level[a + 1];
  // An entry with the next one's layer stands in for a level that is not valid (the camera outran it): it
  // holds the next valid coarser level (gl/splat_cache.cpp), whose share is then the whole.
  if (lv1.w == lv2.w) f = 1.0;
  float c1 = splatCacheCoverage(a, lv1, xz), c2 = splatCacheCoverage(a + 1, lv2, xz);
  float w1 = wanted ? (1.0 - f) * c1 : 0.0;
  float w2 = wanted ? (1.0 - w1) * c2 : 0.0;
  float rest = wanted ? 1.0 - w1 - w2 : 0.0;
  SplatTexel out_s;
  // Where no level holds the point (beyond the levels filled, or before they are), the colour map, as the
  // far field shows it. Without the macro variation's read (`bench flight --pass-times`, five pairs of runs:
  // the near pass over the far field 0.81–0.89 without it, 0.92–1.06 with it); a software rasteriser runs a
  // loop's body at least once, so no loop could spare that read where a block is cached.
  out_s.albedo = colour * rest;
  out_s.tilt = vec3(0.0);
  // Levels a and a + 1 from the first with a weight to the last (bounds that vary per pixel: a loop the
  // compiler keeps).
  for (int k = w1 > 0.0 ? 0 : 1; k < (w2 > 0.0 ? 2 : 1); ++k) {
    float w = k == 0 ? w1 : w2;
    SplatTexel t = splatCacheFetch(k == 0 ? lv1 : lv2, xz);
    out_s.albedo += t.albedo * w;
    out_s.tilt += t.tilt * w;
  }
  return out_s;
}
