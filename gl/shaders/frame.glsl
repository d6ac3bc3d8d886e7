// Per-frame uniforms (std140). Mirrors gl/src/frame_uniforms.h field for field.
#include "bindings.h"

layout(std140, binding = KRAJINA_UBO_FRAME) uniform Frame {
  mat4 viewProjRel;     // (world - camera) -> clip
  mat4 invViewProjRel;  // clip -> (world - camera)
  vec4 cameraPos;       // xyz: camera position, world metres
  vec4 fogParams;       // x: density at height z (1/m), y: height falloff (1/m), z: reference height (m), w: unused
  vec4 terrainParams;   // x: spacing (m), y: width (samples), z: height (samples), w: min height (m)
  vec4 terrainParams2;  // x: max height (m), y: colour by LOD level (0/1), z: ambient occlusion (0/1), w: the sun visibility is transposed (0/1)
  vec4 viewport;        // xy: size in pixels, zw: 1 / size
  mat4 lightViewProj;   // world metres -> the sun's shadow map (gl/shadow_map.h)
  vec4 shadowParams;    // x: shadows from the map (1), the CPU sweep's visibility (0) or none (2), y: depth bias (0..1 units), z: normal offset (m), w: 1 / map size
  vec4 shadowParams2;   // xy: the shadow caster grid's step in x and z (m), zw: unused
} frame;
