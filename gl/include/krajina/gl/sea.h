// The sea surface pass (issue 16 item 3): a flat water surface at a sea level over the map's rectangle,
// drawn after the terrain into the HDR frame with the depth test, so it shows exactly where the terrain lies
// below the sea level. sea.frag: Fresnel reflection of the sky, the sun's glint, depth-tinted water lit by
// the sun and the sky, then the atmosphere like every surface.
#pragma once

#include <map>
#include <string>

#include "krajina/core/heightfield.h"
#include "krajina/core/result.h"
#include "krajina/gl/objects.h"
#include "krajina/gl/pass.h"
#include "krajina/gl/sky.h"
#include "krajina/gl/terrain_lighting.h"

namespace krajina::gl {

struct TerrainShading;  // gl/src/terrain_shading.h

class SeaSurface {
 public:
  // holes: the map has holes (TerrainMaterialsOptions::holes): sea.frag's KRAJINA_HOLES variant, which
  // discards the water over a hole, so the sky shows through it as through the terrain.
  static Result<SeaSurface> create(bool holes = false);

  // The pass into `target` (the HDR frame, depth from the terrain), reading the frame block, the terrain's
  // heights (for the depth tint) and the sky's surface inputs. Only worth running when the field has heights
  // below sea_level_m (Renderer checks). holes_texture: the hole mask (TerrainMaterials::holesTexture) for a
  // sea made with holes. shading: the frame's terrain shading, whose sky model, aerial perspective and fog
  // the pass fixes in a program variant of its own (built on first use and kept, as the terrain's: a software
  // rasteriser runs every branch of the generic program, all three sky models' among them); null: the
  // generic program, which reads them from the uniform blocks.
  Pass pass(const PassTarget& target, GLuint frame_ubo, const TerrainLighting& lighting, const Sky& sky,
            const Heightfield& field, float sea_level_m, bool wireframe, GLuint holes_texture = 0,
            const TerrainShading* shading = nullptr) const;
  std::size_t variants() const { return variants_.size(); }
  // The last failed variant build's error (empty: every variant built; a failed one draws with the generic
  // program).
  const std::string& variantError() const { return variant_error_; }

 private:
  // The program for these defines (plus the holes'), built on first use; the generic one if it fails.
  GLuint program(const std::vector<std::string>& defines) const;

  bool holes_ = false;
  Program program_;
  mutable std::map<std::vector<std::string>, Program> variants_;  // a failed build keeps an empty Program
  mutable std::string variant_error_;
  VertexArray empty_vao_;
};

}  // namespace krajina::gl
