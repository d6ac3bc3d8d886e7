// Program variants of the terrain's shading (gl/src/terrain_shading.h). Each KRAJINA_FIX_* define fixes at
// compile time what a uniform says at run time, so the compiler folds the branches on it away. That matters
// on a software rasteriser: llvmpipe runs both sides of every branch, uniform or not (under an execution
// mask), so a program that branches on uniforms pays for the texture reads of every mode, shadow technique
// and sky it could draw. Without the define (the sky passes, the sea, the generic program kept as the
// reference), the uniform decides, with the same result.
#ifdef KRAJINA_FIX_MATERIALS
#define KRAJINA_MATERIALS_MODE KRAJINA_FIX_MATERIALS
#else
#define KRAJINA_MATERIALS_MODE material.mode
#endif
#ifdef KRAJINA_FIX_LIGHTING
#define KRAJINA_LIGHTING_MODEL KRAJINA_FIX_LIGHTING
#else
#define KRAJINA_LIGHTING_MODEL material.lighting
#endif
#ifdef KRAJINA_FIX_SHADOWS
#define KRAJINA_SHADOW_MODE KRAJINA_FIX_SHADOWS
#else
#define KRAJINA_SHADOW_MODE lighting.shadowMode
#endif
#ifdef KRAJINA_FIX_SUN_TRANSPOSED
#define KRAJINA_SUN_TRANSPOSED KRAJINA_FIX_SUN_TRANSPOSED
#else
#define KRAJINA_SUN_TRANSPOSED lighting.sunVisibilityTransposed
#endif
#ifdef KRAJINA_FIX_SUN_IN_SURFACE
#define KRAJINA_SUN_IN_SURFACE KRAJINA_FIX_SUN_IN_SURFACE
#else
#define KRAJINA_SUN_IN_SURFACE lighting.sunInSurface
#endif
#ifdef KRAJINA_FIX_AMBIENT_OCCLUSION
#define KRAJINA_AMBIENT_OCCLUSION KRAJINA_FIX_AMBIENT_OCCLUSION
#else
#define KRAJINA_AMBIENT_OCCLUSION lighting.ambientOcclusion
#endif
#ifdef KRAJINA_FIX_SKY
#define KRAJINA_SKY_MODEL KRAJINA_FIX_SKY
#else
#define KRAJINA_SKY_MODEL sky.model
#endif
// 1: the aerial perspective is applied (physical sky and asked for), 0: not.
#ifdef KRAJINA_FIX_AERIAL
#define KRAJINA_AERIAL_ON (KRAJINA_FIX_AERIAL != 0)
#else
#define KRAJINA_AERIAL_ON (sky.model == KRAJINA_SKY_PHYSICAL && frame.aerialPerspective != 0)
#endif
// 1: the height fog is applied (its density is positive), 0: not.
#ifdef KRAJINA_FIX_FOG
#define KRAJINA_FOG_ON (KRAJINA_FIX_FOG != 0)
#else
#define KRAJINA_FOG_ON (frame.fogDensity > 0.0)
#endif
