// The uniform blocks, declared once for C++ (gl/src, as structs in krajina::gl) and GLSL (as std140 uniform
// blocks): the same text compiles in both. Modes are integers with named values (the #defines below), never
// floats compared against thresholds. Layout rule, so the C++ struct equals std140 without padding members:
// mat4 and vec4 first, then scalars in groups of four. UniformBlockGLTest checks every member's offset and
// every block's size against the compiled programs' introspection.
//
// Blocks and who fills them:
//   FrameBlock       per frame, the renderer: camera, viewport, exposure, height fog, aerial perspective
//   TerrainBlock     once per heightfield, TerrainLighting: the height texture's size, spacing and range
//   LightingBlock    per frame, TerrainLighting: how the terrain is shadowed and shaded
//   MaterialBlock    per frame, TerrainMaterials: how the terrain is coloured (core/materials.h)
//   SplatCacheBlock  per frame, SplatCache: the splat cache's active levels (gl/splat_cache.h)
//   SkyBlock         per frame, Sky: the sun, the sky model and its colours
//   AtmosphereBlock  once, Sky: the physical atmosphere (core/atmosphere.h) in kilometres
#ifndef KRAJINA_UNIFORM_BLOCKS_H
#define KRAJINA_UNIFORM_BLOCKS_H

#include "bindings.h"

// Shadow modes (LightingBlock::shadowMode; gl::TerrainShadows has the same order).
#define KRAJINA_SHADOWS_SWEEP 0  // the CPU sweep's sun visibility map
#define KRAJINA_SHADOWS_MAP 1    // the GPU shadow map
#define KRAJINA_SHADOWS_OFF 2
// Material modes (MaterialBlock::mode; core/materials.h MaterialMode has the same order).
#define KRAJINA_MATERIALS_VERTEX 0
#define KRAJINA_MATERIALS_TEXTURE 1
#define KRAJINA_MATERIALS_DETAIL 2
#define KRAJINA_MATERIALS_SPLAT 3
// Terrain lighting (MaterialBlock::lighting; gl::TerrainLightingModel has the same order).
#define KRAJINA_LIGHTING_PER_PIXEL 0
#define KRAJINA_LIGHTING_LIGHTMAP 1
// The splat cache's active levels at most (SplatCacheBlock; core/splat_cache.h's slots).
#define KRAJINA_SPLAT_CACHE_MAX_LEVELS 16
// splat.glsl's copySwitch (the anti-tiling copies' switch): a lattice cell per this many metres, repeating
// every KRAJINA_SPLAT_SWITCH_PERIOD cells (a power of two). 7.7 m: the period (492.8 m) is no whole number of
// any built-in layer's repeat (3–12 m), so the layers' textures and their copies' choice do not repeat
// together.
#define KRAJINA_SPLAT_SWITCH_CELL_M 7.7
#define KRAJINA_SPLAT_SWITCH_PERIOD 64
// Sky models (SkyBlock::model; core/sky.h SkyModel has the same order).
#define KRAJINA_SKY_GRADIENT 0
#define KRAJINA_SKY_PHYSICAL 4
// Sun shapes (SkyBlock::sunShape).
#define KRAJINA_SUN_QUAD 0
#define KRAJINA_SUN_DISC 1
#define KRAJINA_SUN_NONE 2
#define KRAJINA_SUN_SPHERE 3

#ifdef __cplusplus
#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
namespace krajina::gl {
using vec4 = glm::vec4;
using mat4 = glm::mat4;
#define KRAJINA_BLOCK(Type, binding_point) struct Type
#define KRAJINA_BLOCK_END(instance) ;
#else
#define KRAJINA_BLOCK(Type, binding_point) layout(std140, binding = binding_point) uniform Type
#define KRAJINA_BLOCK_END(instance) instance;
#endif

KRAJINA_BLOCK(FrameBlock, KRAJINA_UBO_FRAME) {
  mat4 viewProjRel;       // (world - camera) -> clip, reversed-Z
  mat4 invViewProjRel;    // clip -> (world - camera)
  vec4 cameraPos;         // xyz: camera position, world metres
  vec4 viewport;          // xy: size in pixels, zw: 1 / size
  float exposure;         // the resolve's multiplier before the tone curve
  float fogDensity;       // height fog: extinction per metre at fogHeight_m; 0 = none
  float fogFalloff;       // per metre: the density is fogDensity·exp(-fogFalloff·(y - fogHeight_m))
  float fogHeight_m;      // the fog's reference height
  int aerialPerspective;  // 1: the physical sky's aerial-perspective volume applies to surfaces
  float aerialDepth_km;   // the volume's depth: slice k ends at (k + 1)/N of it
  float pad0, pad1;
}
KRAJINA_BLOCK_END(frame)

KRAJINA_BLOCK(TerrainBlock, KRAJINA_UBO_TERRAIN) {
  float spacing_m;     // metres between samples
  float widthSamples;  // height texture size
  float heightSamples;
  float minHeight_m;
  float maxHeight_m;
  float pad0, pad1, pad2;
}
KRAJINA_BLOCK_END(terrain)

KRAJINA_BLOCK(LightingBlock, KRAJINA_UBO_LIGHTING) {
  mat4 lightViewProj;           // world metres -> the sun's shadow map (gl/shadow_map.h)
  int shadowMode;               // KRAJINA_SHADOWS_*
  int sunVisibilityTransposed;  // 1: the sweep's map is stored transposed (an east-west sun, core/relight.h)
  int ambientOcclusion;         // 1: the sky light is multiplied by the baked sky visibility
  int sunInSurface;       // 1: the surface texture's a holds the sweep's map shown (gl/terrain_lighting.h)
  float shadowDepthBias;  // shadow map: in its 0..1 depth units
  float shadowNormalOffset_m;  // shadow map: the receiver moved off the surface along its normal
  float shadowTexel;           // shadow map: 1 / its size
  float pad1;
  float casterStepX_m;  // shadow map: the caster grid's step in x and z
  float casterStepZ_m;
  float pad2, pad3;
}
KRAJINA_BLOCK_END(lighting)

KRAJINA_BLOCK(MaterialBlock, KRAJINA_UBO_MATERIAL) {
  vec4 layerTileInv[2];  // per layer (0–3, 4–7): texture repeats per metre
  // World-anchored texture coordinates (a streamed window's field has its own origin, tile_window.h): the
  // texture coordinate of the field's sample (0, 0), fract(origin_m · repeats per metre), for x and z; the
  // shader adds it to local metres · repeats per metre, so a window move does not shift the pattern.
  vec4 layerUvOrigin[4];  // layer 2k: xy, layer 2k + 1: zw
  vec4 detailUvOrigin;    // xy: the detail texture's, zw: the macro variation's
  // splat: the anti-tiling switch's lattice (splat.glsl's copySwitch: a cell per KRAJINA_SPLAT_SWITCH_CELL_M,
  // repeating every KRAJINA_SPLAT_SWITCH_PERIOD cells) at the field's sample (0, 0), in cells, 0..period; zw
  // unused.
  vec4 switchOrigin;
  int mode;                // KRAJINA_MATERIALS_*
  int lighting;            // KRAJINA_LIGHTING_*
  float splatNear_m;       // splat: the layers alone up to here, then blended into the colour map ...
  float splatFar_m;        // ... which alone remains from here
  float detailTileInv;     // detail: the detail texture's repeats per metre
  float macroTileInv;      // splat: the macro variation's repeats per metre
  float heightBlendDepth;  // splat: height blending's depth (Mishkinis), in layer-height units 0..1
  float biplanarBelow;     // splat: the normal's y under which layers are also projected on a side plane
}
KRAJINA_BLOCK_END(material)

KRAJINA_BLOCK(SplatCacheBlock, KRAJINA_UBO_SPLAT_CACHE) {
  // Active level k (texels t·2^k, t = 1 / invFinestTexel), one vec4 so that a pixel reads one per level
  // (an index that varies per pixel: a gather on a software rasteriser): xy: its window's lower corner in
  // local metres (the window holds n × n texels from there; a bilinear read is exact a texel inside), z: 1 /
  // (n · texel) (repeats per metre), w: its layer in the arrays. A level that is not valid holds the next
  // valid coarser level's entry (its stand-in: splat_cache.glsl), −1 where none is.
  vec4 level[KRAJINA_SPLAT_CACHE_MAX_LEVELS];
  float invFinestTexel;  // 1 / the texel of active level 0, per metre
  int levels;            // active levels
  float blendTexels;     // a level fades into the next over this many texels inside its window's edge
  float texels;          // n, texels per level side
  float invReach0;       // 1 / the half window of active level 0 that surely holds a point, per metre
  float pad0, pad1, pad2;
}
KRAJINA_BLOCK_END(splatCache)

KRAJINA_BLOCK(SkyBlock, KRAJINA_UBO_SKY) {
  vec4 sunDirection;  // xyz: unit, towards the sun; w: cos of the drawn sun disc's angular radius
  vec4 sunColor;      // rgb: direct sunlight on the terrain; w: brightness of the drawn sun per unit sunColor
  vec4 zenith;        // rgb: the gradient model's zenith
  vec4 horizon;       // rgb: the gradient model's horizon
  vec4 ambient;       // rgb: sky light on the terrain, every model but the physical one
  vec4 thesisLight;   // rgb: the thesis's LightAmbiColor
  vec4 thesisFar;     // rgb: FarColor (horizon)
  vec4 thesisZenith;  // rgb: SkyColor (zenith)
  int model;          // core/sky.h SkyModel order (KRAJINA_SKY_*)
  int thesisSunAdded;    // the thesis's eq. 15 sun term: 1 added, 0 multiplied
  float thesisSunFloor;  // the floor of the multiplied sun term
  int sunShape;          // KRAJINA_SUN_*
  float sunQuadHalfTan;  // tan of the sun quad's angular half size
  // The viewer's horizon (the sky view LUT's seam): its zenith angle π − β, radians, and
  // β = acos(√(r² − R²)/r) at the viewer's radius r (the ground's span from the horizon to the nadir).
  float horizonZenithAngle;
  float horizonBeta;
  float pad0;
}
KRAJINA_BLOCK_END(sky)

KRAJINA_BLOCK(AtmosphereBlock, KRAJINA_UBO_ATMOSPHERE) {
  vec4 radii;         // x: bottom radius (km), y: top radius (km), z: Mie g, w: unused
  vec4 rayleigh;      // rgb: scattering (1/km), w: scale height (km)
  vec4 mie;           // x: scattering (1/km), y: extinction (1/km), z: scale height (km), w: unused
  vec4 ozone;         // rgb: absorption (1/km)
  vec4 ozoneLayer;    // x: bottom, y: peak, z: top (km)
  vec4 groundAlbedo;  // rgb
}
KRAJINA_BLOCK_END(atmo)

#undef KRAJINA_BLOCK
#undef KRAJINA_BLOCK_END
#ifdef __cplusplus
static_assert(sizeof(FrameBlock) == 2 * 64 + 2 * 16 + 8 * 4);
static_assert(sizeof(TerrainBlock) == 8 * 4);
static_assert(sizeof(LightingBlock) == 64 + 12 * 4);
static_assert(sizeof(MaterialBlock) == 8 * 16 + 8 * 4);
static_assert(sizeof(SplatCacheBlock) == KRAJINA_SPLAT_CACHE_MAX_LEVELS * 16 + 8 * 4);
static_assert(sizeof(SkyBlock) == 8 * 16 + 8 * 4);
static_assert(sizeof(AtmosphereBlock) == 6 * 16);
}  // namespace krajina::gl
#endif

#endif
