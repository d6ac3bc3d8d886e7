// Private: a terrain's next field staged behind the one drawn (Renderer::stageTerrain,
// FarFieldTerrain::stage): its lighting's and materials' second textures filled through one StagedUploads, a
// budget a frame, and both committed in the frame of the last slice.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/materials.h"
#include "krajina/core/result.h"
#include "krajina/gl/terrain_lighting.h"
#include "krajina/gl/terrain_materials.h"
#include "staged_uploads.h"

namespace krajina::gl {

class TerrainStaging {
 public:
  // Drops a staging in progress and stages this field; on an error nothing stays staged.
  Status stage(TerrainLighting& lighting, TerrainMaterials& materials, const Heightfield& field,
               SplatMap splat, MapTexels colour, glm::dvec2 world_origin_m, std::vector<std::uint8_t> holes,
               std::vector<std::vector<std::uint32_t>> colour_levels, const StagedLighting& lit) {
    uploads_.clear();
    staging_ = false;
    Status s = lighting.stageField(field, uploads_, lit);
    if (s)
      s = materials.stageMaps(field, std::move(splat), std::move(colour), world_origin_m, std::move(holes),
                              uploads_, std::move(colour_levels));
    if (!s) {
      uploads_.clear();
      return s;
    }
    staging_ = true;
    return Ok{};
  }
  // Uploads at most budget_bytes (whole rows); true in the frame the last slice commits the staged field.
  bool upload(TerrainLighting& lighting, TerrainMaterials& materials, std::size_t budget_bytes) {
    if (!staging_) return false;
    uploads_.step(budget_bytes);
    if (!uploads_.done()) return false;
    lighting.commitStagedField();
    materials.commitStagedMaps();
    staging_ = false;
    return true;
  }
  static void reserve(TerrainLighting& lighting, TerrainMaterials& materials) {
    lighting.reserveStaging();
    materials.reserveStaging();
  }
  bool staging() const { return staging_; }
  std::size_t bytesLeft() const { return staging_ ? uploads_.remainingBytes() : 0; }

 private:
  StagedUploads uploads_;
  bool staging_ = false;
};

}  // namespace krajina::gl
