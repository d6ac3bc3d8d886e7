// The terrain's materials on the GPU (core/materials.h, core/material_layers.h): what colours the surface in
// each --materials mode, and the thesis's light map for --lighting lightmap. Owned by the renderer beside
// TerrainLighting; like it, nothing here depends on the LOD method.
//
//   splat map    two RGBA8 textures, one texel per sample (the rules' eight weights, or a user's splat map
//                over them: core/splat_files.h)
//   colour map   SRGB8_ALPHA8, one texel per sample, mipmapped: `texture`, `vertex` (read per vertex), the
//                base of `detail` and the far field of `splat`
//   layer set    two texture arrays, mipmapped and anisotropically filtered where the driver offers it:
//                SRGB8_ALPHA8 albedo + height (alpha), RG8 tangent-space normals; made on first use of
//                `splat`
//   detail       R8, tiled, mipmapped; made on first use of `detail`
//   light map    RGBA8, one texel per sample: R = max(N·L, 0)·sun visibility (eq. 12), G = max(N·up, 0)·sky
//                visibility (eq. 11), from core's computeLightMap with I_L and I_a as unit channels, so the
//                shader applies the frame's sun and sky colours (HDR) to the baked terms; rebaked on the CPU
//                when the sun or its visibility map changes; made on first use of `lightmap`
//
// Texture fetches per terrain pixel beyond the lighting's (state in the README): vertex 0, texture 1,
// detail 2, splat 2 (splat map) + 1 (colour map) + 1 (macro) + 4 per layer and plane within splatFar_m: one
// layer, or two where the second weighs over 2 %, each on the top plane, and on the side plane too where the
// slope is steeper than biplanarBelow; 1 beyond splatFar_m (the far-field pass); splat through the splat
// cache (splat_cache.glsl) 1 (colour map) + 2 per cache level read, one level or two. A software rasteriser
// (llvmpipe) runs the reads of every branch, taken or not, but a loop only while one pixel of its block still
// needs it (its body at least once, even where no pixel enters it): each pass draws with a program built for
// its mode, lighting, shadows and sky (gl/src/terrain_shading.h), so it reads only its own; the second layer
// and the side plane are loops, and the draws that a slope bound keeps off the side plane use a program
// without it.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/material_layers.h"
#include "krajina/core/materials.h"
#include "krajina/core/normal_map.h"
#include "krajina/core/result.h"
#include "krajina/core/slope_bounds.h"
#include "krajina/core/splat_files.h"
#include "krajina/gl/objects.h"
#include "krajina/gl/pass.h"

namespace krajina::gl {

class StagedUploads;

// How the terrain is lit (the CLI's --lighting, uniform_blocks.h's KRAJINA_LIGHTING_*).
enum class TerrainLightingModel { PerPixel, LightMap };
inline constexpr std::array<std::string_view, 2> kLightingModelNames{"per-pixel", "lightmap"};

struct TerrainMaterialsOptions {
  // Unset: rulesForRelief of the field (a terrain without a site); the apps set the latitude's for a DEM.
  std::optional<MaterialRules> rules;
  int layerSize = 512;  // texels per side of each procedural layer
  std::uint32_t seed = 1;
  // A layer set made by the caller (a user's layers loaded by loadLayerFiles); unset: the procedural set of
  // layerSize and seed, shared by the process's renderers.
  std::shared_ptr<const MaterialLayerSet> layers;
  // A user's splat map (core/splat_files.h) over the rules' weights; unset: the rules alone.
  std::shared_ptr<const UserSplatMap> userSplat;
  float splatNear_m = 250.0f;  // the layers alone up to here, then blended into the colour map ...
  float splatFar_m = 1000.0f;  // ... which alone remains from here
  float detailTile_m = 8.0f;   // detail: one repeat of the detail texture
  // The world x, z (metres) of the field's sample (0, 0): a streamed window's origin (core/tile_window.h).
  // The rules' noise and the layer, detail and macro textures are anchored to the world through it, so a
  // window move does not shift the materials.
  glm::dvec2 worldOrigin_m{0.0};
  // Holes (--nodata hole): nonzero where the terrain is not drawn (a raster's NoData), one byte per sample
  // row-major like the field; the field's heights there are filled, for the geometry. Uploaded as an R8
  // texture (bilinear: a hole's edge runs half-way between a void sample and its valid neighbour) that the
  // drawer's KRAJINA_HOLES program reads. Unset: no holes, and the programs without the discard.
  std::shared_ptr<const std::vector<std::uint8_t>> holes;
};

struct TerrainMaterialsFrame {
  MaterialMode mode = MaterialMode::Splat;
  TerrainLightingModel lighting = TerrainLightingModel::PerPixel;
  glm::vec3 sunDirection{0.0f, 1.0f, 0.0f};
  // The lightmap's sun visibility, one value per sample row-major like the field (empty: unshadowed), and a
  // number that changes whenever its contents do.
  std::span<const float> sunVisibility;
  std::uint64_t sunVisibilityVersion = 0;
};

class TerrainMaterials {
 public:
  // Computes the splat and colour maps (sky_visibility: per sample, or empty). `field` must outlive this
  // object.
  static Result<std::unique_ptr<TerrainMaterials>> create(const Heightfield& field,
                                                          std::span<const float> sky_visibility,
                                                          const TerrainMaterialsOptions& options);
  // Makes what the mode needs on first use (layer set, detail texture, light map) and fills the
  // MaterialBlock. Returns the CPU milliseconds spent (a light-map rebake, a first use).
  double update(const TerrainMaterialsFrame& frame);
  // What the terrain's shaders read (every texture that exists, the Material block).
  void addInputs(Pass& pass) const;
  // The distance from the eye beyond which the frame's mode shows the colour map alone: splat's splatFar_m
  // (infinite in the other modes). The renderer draws what lies wholly beyond it with addFarFieldInputs,
  // so a software rasteriser, which runs both sides of a per-pixel branch, does not pay for the layers'
  // reads there.
  float farFieldFrom_m() const;
  // addInputs with a Material block in `texture` mode: what `splat` shows beyond farFieldFrom_m().
  void addFarFieldInputs(Pass& pass) const;
  // With splat: the bounds on the field's slopes (made on first use) and the normal y at and above which
  // the shader reads the top plane alone; a draw whose bound is at least flatNormalY() may be drawn by the
  // program without the side plane (KRAJINA_SPLAT_TOP_ONLY). Null in the other modes and for a streamed
  // terrain (after replaceMaps).
  const SlopeBounds* slopeBounds();
  float flatNormalY() const { return kBiplanarBelow; }

  // Streamed terrain (core/tile_window.h): the same-sized `field` replaces the one the maps were made for,
  // with its splat and colour maps computed off the render thread (computeSplatMap with the rules given at
  // create and world_origin_m, computeColourMap with layers()'s mean albedo); uploads them; world_origin_m
  // is the new field's TerrainMaterialsOptions::worldOrigin_m. The light map rebakes on next use.
  // Errors: a field or maps of another size; a terrain with holes (replaceMaps has no mask: stageMaps).
  Status replaceMaps(const Heightfield& field, SplatMap splat, MapTexels colour,
                     glm::dvec2 world_origin_m = {});
  // replaceMaps spread over frames (Renderer::stageTerrain): the maps' uploads into a second set of textures
  // (made on first use) are added to `uploads`, the current maps stay drawn until commitStagedMaps() (after
  // `uploads` is done) makes the staged ones current. holes: the new field's mask, 0 or 255 per sample
  // (255: a hole), for a terrain created with holes; empty for one without. Errors: as replaceMaps, and a
  // mask of another size, or a mask given to a terrain without holes or missing for one with them.
  // colour_levels: the colour map's mip levels 1… (colourMapLevels), uploaded as rows; empty: generated by
  // glGenerateTextureMipmap after the colour map's rows (one step, not split by a budget). Levels of other
  // sizes are an error.
  Status stageMaps(const Heightfield& field, SplatMap splat, MapTexels colour, glm::dvec2 world_origin_m,
                   std::vector<std::uint8_t> holes, StagedUploads& uploads,
                   std::vector<std::vector<std::uint32_t>> colour_levels = {});
  void commitStagedMaps();
  // Makes stageMaps' second set of textures now (else on the first stageMaps).
  void reserveStaging();
  const std::shared_ptr<const MaterialLayerSet>& layers() const { return layers_; }
  // The hole mask's texture (TerrainMaterialsOptions::holes); 0 without holes.
  GLuint holesTexture() const { return holes_.id(); }

  const SplatMap& splatMap() const { return splat_; }
  const MapTexels& colourMap() const { return colour_; }
  std::size_t gpuBytes() const;
  // Light-map bakes so far (tests).
  int lightMapBakes() const { return light_map_bakes_; }

 private:
  TerrainMaterials() = default;
  void ensureLayers();
  void addTextures(Pass& pass, bool layers) const;
  void bakeLightMap(const TerrainMaterialsFrame& frame, std::span<const float> sky_visibility);

  static constexpr float kBiplanarBelow = 0.8f;  // about 37° of slope

  const Heightfield* field_ = nullptr;
  std::optional<SlopeBounds> slopes_;  // splat's, made on first use
  bool streamed_ = false;              // replaceMaps was called: no slope bounds
  TerrainMaterialsOptions options_;
  // Its means make the colour map; its textures upload on first use of splat.
  std::shared_ptr<const MaterialLayerSet> layers_;
  SplatMap splat_;
  MapTexels colour_;
  std::vector<float> sky_visibility_;  // a copy for the light map (empty: 1)
  std::vector<PackedNormal> normals_;  // made on first use of the light map
  std::vector<std::uint32_t> light_;
  Buffer ubo_, far_ubo_;
  MaterialMode mode_ = MaterialMode::Splat;  // the last update's
  Texture holes_;                            // R8, 255 in a hole; with TerrainMaterialsOptions::holes
  Texture splat0_, splat1_, colour_texture_, layer_albedo_, layer_normal_, detail_, light_map_;
  // stageMaps' targets and what they upload from, swapped with the current ones at the commit.
  struct Staged {
    const Heightfield* field = nullptr;
    glm::dvec2 origin{0.0};
    SplatMap splat;
    MapTexels colour;
    std::vector<std::vector<std::uint32_t>> colour_levels;
    std::vector<std::uint8_t> holes;
    Texture splat0, splat1, colour_texture, holes_texture;
  };
  Staged staged_;
  bool have_light_ = false;
  glm::vec3 light_sun_{0.0f};
  std::uint64_t light_version_ = 0;
  int light_map_bakes_ = 0;
  std::size_t gpu_bytes_ = 0;
};

}  // namespace krajina::gl
