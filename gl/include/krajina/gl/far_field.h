// The far field of a streamed terrain (core/far_field.h): the coarse window's terrain, drawn by the renderer
// in a pass of its own after the fine terrain ("terrain beyond the window", Renderer::setFarField). It owns
// what the pass reads — its own heights (TerrainLighting, without shadows or AO), colour map
// (TerrainMaterials, `texture` mode: the colour map alone, as the fine terrain's far draws) and CDLOD drawer
// — and draws with a cheap program variant (TerrainShading::farFieldHole): per-pixel light, no shadows, the
// colour map, and terrain_vertex.glsl's KRAJINA_FAR_FIELD_HOLE lowering the coarse surface inside the fine
// window's footprint (the drop: core/far_field.h). Window moves are staged like the fine terrain's
// (Renderer::stageTerrain): a second set of textures filled at most a budget a frame, the old window drawn
// until the last slice.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "krajina/core/far_field.h"
#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"
#include "krajina/core/result.h"
#include "krajina/gl/objects.h"
#include "krajina/gl/pass.h"
#include "krajina/gl/terrain_lighting.h"
#include "krajina/gl/terrain_materials.h"

namespace krajina::gl {

class Sky;
class TerrainStaging;
class TerrainDrawer;
struct FrameBlock;
struct TerrainShading;

class FarFieldTerrain {
 public:
  // The coarse window's field (it must outlive its use) and its CDLOD method (the drawer's grid; every
  // window's CDLOD has the same); materials: the rules and layers of the fine terrain's, worldOrigin_m the
  // coarse window's origin, no holes.
  static Result<std::unique_ptr<FarFieldTerrain>> create(const Heightfield& field, const LodMethod& method,
                                                         const TerrainMaterialsOptions& materials);
  ~FarFieldTerrain();

  // As Renderer::stageTerrain / uploadStaged / reserveStaging / stagedBytesLeft, for the coarse window.
  Status stage(const Heightfield& field, SplatMap splat, MapTexels colour, glm::dvec2 world_origin_m,
               std::vector<std::vector<std::uint32_t>> colour_levels);
  bool uploadStaged(std::size_t budget_bytes);
  void reserveStaging();
  bool staging() const;
  std::size_t stagedBytesLeft() const;

  // This frame's draws: the coarse window's CDLOD selection (already cut by cullInsideHole), in the coarse
  // field's coordinates; offset_m: the fine field's origin minus the coarse field's (the fine frame's camera
  // plus it is the camera here); hole: the fine window's footprint here; drop as far_field.h says.
  void setFrame(const DrawList& list, glm::vec2 offset_m, const FarFieldHole& hole, const FarFieldDrop& drop,
                glm::vec3 eye_fine_local);
  // No draws this frame (the far field off, or not yet filled).
  void clearFrame() { draws_ = 0; }
  std::size_t draws() const { return draws_; }
  // The farthest corner of the coarse field from a point of the fine field (metres): how deep the aerial
  // perspective's volume must reach.
  double farthestCorner_m(glm::vec3 eye_fine_local) const;
  const Heightfield& field() const;
  std::size_t gpuBytes() const;

 private:
  friend class Renderer;
  FarFieldTerrain();
  // The pass, with the renderer's frame block (its camera moved by the offset), the frame's shading (made
  // cheap here), its lighting inputs (the sun; shadows and AO off) and the sky.
  Pass pass(const PassTarget& target, const FrameBlock& frame, const TerrainShading& shading,
            const TerrainLightingFrame& light, TerrainLightingModel lighting, bool wireframe, const Sky& sky);

  std::unique_ptr<TerrainLighting> lighting_;
  std::unique_ptr<TerrainMaterials> materials_;
  std::unique_ptr<TerrainDrawer> drawer_;
  std::unique_ptr<TerrainStaging> staged_;  // stage()'s next field
  Buffer frame_ubo_;
  std::size_t draws_ = 0;
  glm::vec2 offset_m_{0.0f};
  FarFieldHole hole_;
  FarFieldDrop drop_;
};

}  // namespace krajina::gl
