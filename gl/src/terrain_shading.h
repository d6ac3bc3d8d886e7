// Private: which program variant of terrain.frag a terrain pass draws with (shaders/shading_variant.glsl).
//
// The generic terrain program reads the mode of every shading choice from uniform blocks. A software
// rasteriser runs both sides of each of those branches (llvmpipe evaluates every branch under an execution
// mask), so the generic program pays for the texture reads of all four material modes, all three shadow
// techniques and the light map in every pixel. A TerrainShading names the choices of one pass; its defines
// fix them at compile time, and the drawer builds and keeps one program per shading it is asked for.
#pragma once

#include <compare>
#include <string>
#include <vector>

#include "krajina/core/materials.h"
#include "krajina/core/sky.h"
#include "krajina/gl/terrain_lighting.h"
#include "krajina/gl/terrain_materials.h"

namespace krajina::gl {

struct TerrainShading {
  MaterialMode materials = MaterialMode::Splat;
  TerrainLightingModel lighting = TerrainLightingModel::PerPixel;
  int shadowMode = 0;          // KRAJINA_SHADOWS_* as the Lighting block says this frame
  bool sunTransposed = false;  // the sweep's map is transposed (an east–west sun on a non-square field)
  bool sunInSurface = false;   // the sweep's map is read from the surface texture (its a channel)
  bool ambientOcclusion = true;
  SkyModel sky = SkyModel::Physical;
  bool aerialPerspective = true;  // the Frame block's: physical sky and asked for
  bool fog = true;                // the fog density is positive
  bool topOnly = false;           // splat without the side plane (the "terrain top plane" pass)
  bool splatCache = false;        // splat read from the splat cache (gl/splat_cache.h): no layer reads
  // The far field's pass (gl/far_field.h): the vertex shader lowers the surface inside the fine window's
  // footprint (KRAJINA_FAR_FIELD_HOLE).
  bool farFieldHole = false;

  auto operator<=>(const TerrainShading&) const = default;

  // The same shading with the choices the shader does not read under the others set to fixed values, so
  // they do not split one program into several (the light map ignores the shadow and AO choices; only the
  // sweep reads its transposition, and not from the surface texture; only splat has a side plane).
  TerrainShading normalized() const;
  // The KRAJINA_FIX_* defines ("NAME VALUE") of normalized().
  std::vector<std::string> defines() const;
  // The defines of the choices a pass that reads only the sky and the atmosphere sees (the sea: the sky
  // model, aerial perspective, fog), so that the terrain's other choices do not split its programs.
  std::vector<std::string> atmosphereDefines() const;
};

}  // namespace krajina::gl
