#include "terrain_shading.h"

#include <fmt/format.h>

#include "uniform_blocks.h"

namespace krajina::gl {

TerrainShading TerrainShading::normalized() const {
  TerrainShading s = *this;
  if (s.lighting == TerrainLightingModel::LightMap) {
    // terrain.frag's light-map branch reads neither the shadows nor the sky visibility (they are baked in).
    s.shadowMode = KRAJINA_SHADOWS_OFF;
    s.ambientOcclusion = false;
  }
  if (s.shadowMode != KRAJINA_SHADOWS_SWEEP) s.sunTransposed = s.sunInSurface = false;
  if (s.sunInSurface) s.sunTransposed = false;
  if (s.materials != MaterialMode::Splat) s.topOnly = s.splatCache = false;
  if (s.splatCache) s.topOnly = false;  // the cache's program reads no plane
  if (s.sky != SkyModel::Physical) s.aerialPerspective = false;
  return s;
}

std::vector<std::string> TerrainShading::defines() const {
  const TerrainShading s = normalized();
  std::vector<std::string> d{
      fmt::format("KRAJINA_FIX_MATERIALS {}", int(s.materials)),
      fmt::format("KRAJINA_FIX_LIGHTING {}", int(s.lighting)),
      fmt::format("KRAJINA_FIX_SHADOWS {}", s.shadowMode),
      fmt::format("KRAJINA_FIX_SUN_TRANSPOSED {}", s.sunTransposed ? 1 : 0),
      fmt::format("KRAJINA_FIX_SUN_IN_SURFACE {}", s.sunInSurface ? 1 : 0),
      fmt::format("KRAJINA_FIX_AMBIENT_OCCLUSION {}", s.ambientOcclusion ? 1 : 0),
      fmt::format("KRAJINA_FIX_SKY {}", int(s.sky)),
      fmt::format("KRAJINA_FIX_AERIAL {}", s.aerialPerspective ? 1 : 0),
      fmt::format("KRAJINA_FIX_FOG {}", s.fog ? 1 : 0),
  };
  if (s.topOnly) d.emplace_back("KRAJINA_SPLAT_TOP_ONLY");
  if (s.splatCache) d.emplace_back("KRAJINA_SPLAT_CACHE");
  if (s.farFieldHole) d.emplace_back("KRAJINA_FAR_FIELD_HOLE");
  return d;
}

std::vector<std::string> TerrainShading::atmosphereDefines() const {
  const TerrainShading s = normalized();
  return {fmt::format("KRAJINA_FIX_SKY {}", int(s.sky)),
          fmt::format("KRAJINA_FIX_AERIAL {}", s.aerialPerspective ? 1 : 0),
          fmt::format("KRAJINA_FIX_FOG {}", s.fog ? 1 : 0)};
}

}  // namespace krajina::gl
