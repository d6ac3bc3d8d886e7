// Texture splatting (gl/terrain_materials.h), shared by the terrain's pixels (material.glsl) and the splat
// cache's fill (splat_cache_fill.frag), so the cached splat is the same function as the direct one.
//
// Per point: the two layers of largest weight in the splat map (bilinear), each read with an anti-tiling
// scheme (two copies at random offsets, switched by a smooth noise over the ground, the same for every layer:
// Quilez, "Texture repetition", technique 3; the copies blended by their heights across the switch),
// projected from above and, on slopes steeper than biplanarBelow, also on the dominant side plane (Quilez's
// biplanar mapping: the two best of the three projections), blended by their heights (Mishkinis, "Advanced
// Terrain Texture Splatting", 2013), the layer normals added to the terrain's (UDN blend); a macro variation
// darkens and lightens by tens of metres.
#include "frame.glsl"
#include "shading_variant.glsl"

layout(binding = KRAJINA_TEX_SPLAT0) uniform sampler2D u_splat0;  // layers 0–3
layout(binding = KRAJINA_TEX_SPLAT1) uniform sampler2D u_splat1;  // layers 4–7
layout(binding = KRAJINA_TEX_LAYER_ALBEDO) uniform sampler2DArray u_layer_albedo;  // rgb albedo, a height
layout(binding = KRAJINA_TEX_LAYER_NORMAL) uniform sampler2DArray u_layer_normal;  // rg tangent x, y
layout(binding = KRAJINA_TEX_DETAIL) uniform sampler2D u_detail;

float layerTileInv(int l) { return material.layerTileInv[l >> 2][l & 3]; }
// Layer l's texture coordinate of the field's sample (0, 0) in x and z (uniform_blocks.h).
vec2 layerUvOrigin(int l) {
  vec4 o = material.layerUvOrigin[l >> 1];
  return (l & 1) == 0 ? o.xy : o.zw;
}

// The hashes' shared bit mixing (the first rounds of MurmurHash3's finaliser).
uint mixBits(uint h) {
  h ^= h >> 15;
  h *= 0x85EBCA6Bu;
  return h ^ (h >> 13);
}

vec2 randomOffset(float cell, int layer) {
  uint h = mixBits(uint(int(cell) * 1103 + layer * 7919) * 0x9E3779B9u);
  return vec2(float(h & 0xFFFFu), float(h >> 16)) * (1.0 / 65536.0);
}

// The switch between the anti-tiling copies, 0..1: value noise over the ground (x, z in the field's local
// metres, anchored to the world by material.switchOrigin), a lattice cell per KRAJINA_SPLAT_SWITCH_CELL_M
// repeating every KRAJINA_SPLAT_SWITCH_PERIOD cells (uniform_blocks.h), smoothly interpolated; one per point,
// for every layer and plane (randomOffset decorrelates the layers). Computed, not read from the macro
// variation's 8-bit texture as before: llvmpipe filters that in 8 bits, so its value moved in steps of
// 1/255, which the eight switches across its range turned into pixel-stepped seams across the stones.
float latticeUnit(vec2 cell) {
  ivec2 c = ivec2(cell) & (KRAJINA_SPLAT_SWITCH_PERIOD - 1);
  uint h = mixBits(uint(c.x) * 0x8DA6B343u ^ uint(c.y) * 0xD8163841u);
  h *= 0xC2B2AE35u;
  h ^= h >> 16;
  return float(h >> 8) * (1.0 / 16777215.0);
}

float copySwitch(vec2 xz) {
  vec2 g = xz * (1.0 / KRAJINA_SPLAT_SWITCH_CELL_M) + material.switchOrigin.xy;
  vec2 i = floor(g), f = g - i;
  vec2 s = f * f * (3.0 - 2.0 * f);
  float a = latticeUnit(i), b = latticeUnit(i + vec2(1.0, 0.0));
  float c = latticeUnit(i + vec2(0.0, 1.0)), d = latticeUnit(i + vec2(1.0, 1.0));
  return mix(mix(a, b, s.x), mix(c, d, s.x), s.y);
}

// One layer on one plane (uv in the field's local metres, with its screen derivatives; uv_origin: the plane's
// texture coordinate at the field's origin; switch_k: copySwitch · 8, the copies' cell and blend):
// albedo + height, and the tangent-space normal's xy.
void sampleLayer(int l, vec2 plane_m, vec2 plane_dx, vec2 plane_dy, vec2 uv_origin, float switch_k,
                 out vec4 albedo_height, out vec2 tangent) {
  float k_tile = layerTileInv(l);
  vec2 uv = plane_m * k_tile + uv_origin;
  vec2 dx = plane_dx * k_tile, dy = plane_dy * k_tile;  // one footprint for both copies
  float cell = floor(switch_k), f = switch_k - cell;
  vec2 oa = randomOffset(cell, l), ob = randomOffset(cell + 1.0, l);
  // Both copies are read everywhere (albedo + height and normal: four reads): a software rasteriser runs both
  // sides of a per-pixel branch, so one copy outside the switch band and two inside it would cost it six
  // (and a loop over the copies gains nothing: the switch band is not coherent over a block of pixels).
  float t = smoothstep(0.25, 0.75, f);
  vec4 a = textureGrad(u_layer_albedo, vec3(uv + oa, l), dx, dy);
  vec4 b = textureGrad(u_layer_albedo, vec3(uv + ob, l), dx, dy);
  // Across the band the copies are blended by their heights, as the layers are (splatTexel): the higher
  // texel shows, so a stone of one copy lies over the other's instead of both showing through each other
  // (a ghost), and the switch follows the texture's own edges instead of the band's contour. The heights are
  // lifted by (1 + depth) times their share, so at the band's ends one copy alone shows (no seam there).
  float lift = 1.0 + material.heightBlendDepth;
  float ha = a.a + (1.0 - t) * lift, hb = b.a + t * lift;
  float top = max(ha, hb) - material.heightBlendDepth;
  float wa = max(ha - top, 0.0), wb = max(hb - top, 0.0);
  float tb = wb / max(wa + wb, 1e-4);
  albedo_height = mix(a, b, tb);
  // Both copies' normals, blended alike (the one of the larger share alone would switch the shading along
  // a pixel-stepped line across the stones).
  tangent = mix(textureGrad(u_layer_normal, vec3(uv + oa, l), dx, dy).rg,
                textureGrad(u_layer_normal, vec3(uv + ob, l), dx, dy).rg, tb) *
                2.0 -
            1.0;
}

// The world position's screen derivatives, taken once in uniform control flow.
struct Footprint {
  vec3 dx, dy;
};

// One layer, top-projected or biplanar; returns albedo + height and sets `tilt` to its normal's tilt.
// The planes are a loop, not a branch: a software rasteriser runs a loop only as long as one of its pixels
// still needs it, so a block of pixels none of which is steep reads the top plane alone.
vec4 layerSample(int l, vec3 world, Footprint fp, vec3 n, float switch_k, out vec3 tilt) {
  vec2 origin = layerUvOrigin(l);
  // The side plane faces the normal's larger horizontal component.
  bool x_side = abs(n.x) > abs(n.z);
  vec2 w = pow(vec2(abs(n.y), x_side ? abs(n.x) : abs(n.z)), vec2(4.0));
  // The side plane fades in below the threshold (at it, the fourth powers alone would give it a quarter:
  // a visible line along the threshold's contour).
  w.y *= 1.0 - smoothstep(material.biplanarBelow - 0.1, material.biplanarBelow, n.y);
  w /= w.x + w.y;
#ifdef KRAJINA_SPLAT_TOP_ONLY
  // The program for the draws whose every normal is above biplanarBelow (core/slope_bounds.h).
  int planes = 1;
#else
  int planes = n.y >= material.biplanarBelow ? 1 : 2;
#endif
  if (planes == 1) w = vec2(1.0, 0.0);
  vec4 sum = vec4(0.0);
  tilt = vec3(0.0);
  for (int p = 0; p < planes; ++p) {
    bool top = p == 0;
    vec2 plane = top ? world.xz : x_side ? world.zy : world.xy;
    vec2 pdx = top ? fp.dx.xz : x_side ? fp.dx.zy : fp.dx.xy;
    vec2 pdy = top ? fp.dy.xz : x_side ? fp.dy.zy : fp.dy.xy;
    vec4 c;
    vec2 t;
    vec2 plane_origin = top ? origin : vec2(x_side ? origin.y : origin.x, 0.0);
    sampleLayer(l, plane, pdx, pdy, plane_origin, switch_k, c, t);
    vec3 plane_tilt = top ? vec3(t.x, 0.0, t.y) : x_side ? vec3(0.0, t.y, t.x) : vec3(t.x, t.y, 0.0);
    float wp = top ? w.x : w.y;
    sum += c * wp;
    tilt += plane_tilt * wp;
  }
  return sum;
}

// The splat's result, view-independent: the albedo (linear, the macro variation in it) and the layers'
// normal tilt, added to the terrain's normal (UDN blend). The terrain's pixels compute it directly, or read it
// from the splat cache (splat_cache.glsl), whose fill pass computes it per texel (splat_cache_fill.frag).
struct SplatTexel {
  vec3 albedo;
  vec3 tilt;
};

// The splat cache's 8-bit texels (gl/splat_cache.h), written by its fill and read by the terrain's pixels:
// the albedo's square root (gamma 2), and (tilt · 127 + 127) / 255, so that no tilt is a whole byte.
vec3 encodeCacheAlbedo(vec3 albedo) { return sqrt(max(albedo, vec3(0.0))); }
vec3 decodeCacheAlbedo(vec3 stored) { return stored * stored; }
vec3 encodeCacheTilt(vec3 tilt) { return (tilt * 127.0 + 127.0) * (1.0 / 255.0); }
vec3 decodeCacheTilt(vec3 stored) { return (stored * 255.0 - 127.0) * (1.0 / 127.0); }

SplatTexel splatTexel(vec3 world, Footprint fp, vec3 n, vec2 map_uv, float variation) {
  vec4 w0 = texture(u_splat0, map_uv), w1 = texture(u_splat1, map_uv);
  float w[8] = float[8](w0.r, w0.g, w0.b, w0.a, w1.r, w1.g, w1.b, w1.a);
  // The three largest weights; the third's is taken off the first two, so where the second and third swap
  // places (equal weights) the second's share is zero and the pair changes without a seam.
  // The running maxima are kept beside their indices: the loops unroll and read w at constant indices only
  // (w[a] at a pixel's own index would be a gather on a software rasteriser).
  int a = 0, b = -1;
  float va = w[0], vb = -1.0, wc = 0.0;
  for (int l = 1; l < 8; ++l)
    if (w[l] > va) {
      va = w[l];
      a = l;
    }
  for (int l = 0; l < 8; ++l) {
    if (l == a) continue;
    if (w[l] > vb) {
      wc = max(wc, vb);
      vb = w[l];
      b = l;
    } else {
      wc = max(wc, w[l]);
    }
  }
  float wa = va - wc, wb = vb - wc;
  float sum = max(wa + wb, 1e-4);
  wa /= sum;
  wb /= sum;
  // The second layer only where it weighs: a loop again, run while a pixel of the block needs it.
  vec3 tilt_a = vec3(0.0), tilt_b = vec3(0.0);
  vec4 ca = vec4(0.0), cb = vec4(0.0);
  int layers = wb > 0.02 ? 2 : 1;
  float switch_k = copySwitch(world.xz) * 8.0;
  for (int k = 0; k < layers; ++k) {
    vec3 tilt;
    vec4 c = layerSample(k == 0 ? a : b, world, fp, n, switch_k, tilt);
    if (k == 0) {
      ca = c;
      tilt_a = tilt;
    } else {
      cb = c;
      tilt_b = tilt;
    }
  }
  if (layers == 1) cb = ca;
  // Height blending: the higher texel of the two layers shows through their blend.
  float ha = ca.a + wa, hb = cb.a + wb;
  float ma = max(ha, hb) - material.heightBlendDepth;
  float ba = max(ha - ma, 0.0), bb = max(hb - ma, 0.0);
  float s = max(ba + bb, 1e-4);
  SplatTexel out_s;
  out_s.albedo = (ca.rgb * ba + cb.rgb * bb) / s;
  out_s.albedo *= 0.8 + 0.4 * variation;  // the macro variation: mean 1 over the detail texture's mean 0.5
  out_s.tilt = (tilt_a * ba + tilt_b * bb) / s;
  return out_s;
}

// The macro variation's texture coordinate (the detail texture, tiled by macroTileInv).
vec2 macroUv(vec2 xz) { return xz * material.macroTileInv + material.detailUvOrigin.zw; }
