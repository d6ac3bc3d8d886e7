// The terrain's surface colour and normal for each --materials mode (gl/terrain_materials.h).
//
// splat, per pixel within splatFar_m: texture splatting (splat.glsl), computed here or, with the splat cache
// (KRAJINA_SPLAT_CACHE, gl/splat_cache.h), read back from its texture clipmap (splat_cache.glsl); between
// splatNear_m and splatFar_m it blends into the colour map, which alone is the far field.
#include "frame.glsl"
#include "shading_variant.glsl"
#include "splat.glsl"
#ifdef KRAJINA_SPLAT_CACHE
#include "splat_cache.glsl"
#endif

layout(binding = KRAJINA_TEX_COLOUR_MAP) uniform sampler2D u_colour_map;

in vec3 v_vertex_colour;

struct Surface {
  vec3 albedo;  // linear
  vec3 normal;  // world, unit
};

Surface terrainSurface(vec3 world, vec3 n, vec2 map_uv) {
  Footprint fp = Footprint(dFdx(world), dFdy(world));
  Surface s;
  s.normal = n;
  if (KRAJINA_MATERIALS_MODE == KRAJINA_MATERIALS_VERTEX) {
    s.albedo = v_vertex_colour;
    return s;
  }
  // One read of the colour map and one of the detail texture serve every mode: a software rasteriser runs
  // the reads of every branch, taken or not.
  vec3 colour = texture(u_colour_map, map_uv).rgb;
  if (KRAJINA_MATERIALS_MODE == KRAJINA_MATERIALS_TEXTURE) {
    s.albedo = colour;
    return s;
  }
#ifdef KRAJINA_SPLAT_CACHE
  // The splat read back from the cache (the program variant of splat with the cache: no layer reads).
  if (KRAJINA_MATERIALS_MODE == KRAJINA_MATERIALS_SPLAT) {
    float far_c = smoothstep(material.splatNear_m, material.splatFar_m, length(world - frame.cameraPos.xyz));
    SplatTexel cached = cachedSplat(world.xz, fp, colour, far_c < 1.0);
    s.albedo = mix(cached.albedo, colour, far_c);
    s.normal = normalize(mix(normalize(n + cached.tilt), n, far_c));
    return s;
  }
#endif
  bool detail_mode = KRAJINA_MATERIALS_MODE == KRAJINA_MATERIALS_DETAIL;
  float detail = texture(u_detail, detail_mode ? world.xz * material.detailTileInv + material.detailUvOrigin.xy
                                               : macroUv(world.xz))
                     .r;
  if (detail_mode) {
    s.albedo = colour * (2.0 * detail);
    return s;
  }
  // Splat; `detail` is the macro variation.
  float dist = length(world - frame.cameraPos.xyz);
  float far_t = smoothstep(material.splatNear_m, material.splatFar_m, dist);
  if (far_t >= 1.0) {
    s.albedo = colour;
    return s;
  }
  SplatTexel near_s = splatTexel(world, fp, n, map_uv, detail);
  s.albedo = mix(near_s.albedo, colour, far_t);
  s.normal = normalize(mix(normalize(n + near_s.tilt), n, far_t));
  return s;
}
