// The frame, as a list of passes (gl/pass.h) over a linear HDR frame the renderer owns (gl/hdr_frame.h):
//   sun shadow map   the GPU shadow map's depth pass, when --shadows map and the sun moved (TerrainLighting)
//   terrain          the LOD method's drawer (gl/src/terrain_drawer.h) with terrain.frag: radiance + depth,
//                    coloured by TerrainMaterials and lit by TerrainLighting
//   terrain top plane  with splat, the near draws flat by the slope bounds: the same without the side plane
//   terrain far field  with splat, the draws wholly beyond splat_far_m: the same with the colour map alone
//   sea              the water surface at FrameSettings::seaLevel_m where the terrain lies below (gl/sea.h)
//   sky              the sky where no surface was drawn (Sky)
//   sun              the sun's radiance added to the sky's (Sky)
//   debug overlay    the LOD levels' hues over the terrain (FrameSettings::colorByLevel, the viewer's F3)
//   resolve          exposure, tone curve, dither, sRGB: HDR frame → the framebuffer bound at render()
// Room is left between the sun and the resolve for water, vegetation, clouds and transparent surfaces: a
// surface pass reads TerrainLighting's and the Sky's inputs and applies atmosphere_apply.glsl.
#pragma once

#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include <glm/vec3.hpp>

#include "krajina/core/camera.h"
#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"
#include "krajina/core/result.h"
#include "krajina/core/splat_cache.h"
#include "krajina/gl/hdr_frame.h"
#include "krajina/gl/objects.h"
#include "krajina/gl/sea.h"
#include "krajina/gl/sky.h"
#include "krajina/gl/terrain_lighting.h"
#include "krajina/gl/terrain_materials.h"

namespace krajina::gl {

struct FrameSettings {
  Camera camera;
  int width_px = 320;  // the output's size; the frame is rendered at renderScale of it and resolved to it
  int height_px = 180;
  // (0, 1]: the HDR frame's size relative to the output's, upscaled bilinearly by the resolve (the viewer's
  // render scale keeps a software rasteriser fluid: its cost is per pixel).
  double renderScale = 1.0;
  glm::vec3 sunDirection{0.0f, 1.0f, 0.0f};  // unit, towards the sun
  // The day cycle's sun colour (the thesis's 12 colours) for the gradient and thesis skies (SkyFrame).
  std::optional<glm::vec3> sunColor;
  SkySettings sky;                 // model, tier, sun shape and size, aerial perspective, exposure
  double fogDensity_per_m = 8e-5;  // analytic height fog at the terrain's mean height, any sky; 0 = none
  // The physical sky's aerial perspective sees every distance this many times shorter (≤ 1; 1 = physical):
  // first_view.h's rule for maps wider than 30 km, whose far side would otherwise vanish in real haze.
  double aerialDistanceScale = 1.0;
  bool wireframe = false;
  TerrainShadows terrainShadows = TerrainShadows::Exact;  // the shadows the terrain casts on itself
  // The CPU sweep runs off the render thread. true: this frame waits for the map of this frame's sun
  // (headless renders, tests); false (the viewer): it shows the newest finished map, at most two sweeps
  // behind a sun that moves every frame, and never stalls.
  bool waitForShadows = true;
  // The sky light reaches valleys less (needs RendererOptions::ambientOcclusion).
  bool ambientOcclusion = true;
  MaterialMode materials = MaterialMode::Splat;  // how the terrain is coloured (gl/terrain_materials.h)
  TerrainLightingModel lighting = TerrainLightingModel::PerPixel;  // per pixel, or the baked light map
  // The draws wholly beyond the materials' far field (splat's splat_far_m) in their own pass, with the
  // colour map alone ("terrain far field"); false draws them with the full splat shader (A/B checks).
  bool splitFarField = true;
  // With splat (and splitFarField): the near draws whose every normal is flatter than the biplanar
  // threshold by the field's slope bounds (core/slope_bounds.h) in their own pass, with a program that reads
  // the top plane alone ("terrain top plane"); false draws them with the full splat shader (A/B checks).
  bool splitFlatField = true;
  // The terrain passes draw with the generic program, which reads every shading choice from the uniform
  // blocks, instead of the variant built for this frame's choices (gl/src/terrain_shading.h); the same
  // picture, slower on a software rasteriser (tests compare the two).
  bool genericTerrainProgram = false;
  // With splat: the near terrain reads the splat cache (gl/splat_cache.h) instead of evaluating the layers
  // per pixel, filling at most splatCacheBudget_texels of it this frame (0: every level it needs, now).
  bool splatCache = false;
  std::size_t splatCacheBudget_texels = 0;
  bool colorByLevel = false;   // the debug overlay: the terrain tinted by each draw's LOD level
  bool drawSky = true;         // false: the clear colour shows where no terrain is (tests)
  glm::vec3 clearColor{0.0f};  // linear radiance where nothing is drawn; resolved like everything else
  // The sea surface's level in metres (the same vertical datum as the heights); unset: no sea. Drawn only
  // where the terrain lies below it (nothing to draw, no pass, when the whole map is above).
  std::optional<double> seaLevel_m;
  // Profiling (`krajina bench flight --pass-times`): the renderer waits for the GPU before the frame and
  // after its preparation and every pass, and records each one's wall and process CPU time
  // (Renderer::lastPassTimes). The waits cost a software rasteriser its overlap of CPU work and drawing, so
  // the frame is slower than without; the split is what it is for.
  bool timePasses = false;
};

struct GpuTimings {
  double terrain_ms = 0.0;
  double sky_ms = 0.0;  // the sky and the sun
  double resolve_ms = 0.0;
  bool valid = false;  // false until a query's result arrived
  // CPU: recomputing and uploading the sun-visibility map, or issuing the shadow map's depth pass (0 when
  // unchanged).
  double shadowUpdate_ms = 0.0;
};

// One step of a frame timed with FrameSettings::timePasses: wall and process CPU milliseconds (all threads: a
// software rasteriser's are the GPU's work) from the GPU's idle before it to its idle after it.
struct PassTime {
  // A pass's name (Renderer::lastPasses), or "prepare" and "terrain drawer" for the work before the passes.
  std::string_view name;
  double wall_ms = 0.0;
  double cpu_ms = 0.0;
};

struct RendererOptions {
  int skyDetail = 32;  // the vertex tier's skydome (settings [sky] detail, rings)
  int skyRings = 16;
  AtmosphereParams atmosphere;
  // Bake the terrain's sky visibility (core/sky_visibility.h: 16 horizon sweeps up to 2049² samples, 8
  // beyond) once at creation; the ambient light is multiplied by it. 103–123 ms at 1025² on 2 cores (`krajina
  // bench bake`).
  bool ambientOcclusion = true;
  // The materials' rules, layer set and splat distances (core/materials.h, gl/terrain_materials.h).
  TerrainMaterialsOptions materials;
  // The splat cache's layout (core/splat_cache.h), made on the first frame with FrameSettings::splatCache.
  SplatCacheParams splatCache;
  // Optional: the resource cache and the terrain's key in it, for what is derived from the terrain (the sky
  // visibility bake); without them nothing is shared.
  ResourceCache* cache = nullptr;
  ResourceKey terrain;
  // Streamed terrain with ambientOcclusion: the first window's sky visibility from its tiles' bakes
  // (core/tile_bakes.h), used as it is instead of a bake; each staged window brings its own
  // (stageTerrain's lit).
  std::shared_ptr<const std::vector<float>> skyVisibility;
};

class TerrainDrawer;
class TerrainStaging;
class FarFieldTerrain;
class SplatCache;

class Renderer {
 public:
  // Creates the terrain's lighting (height texture, sky visibility bake with options.ambientOcclusion), the
  // sky, and the drawer for the method's DrawKind. `field` must outlive the renderer, and `method` its use
  // (until setLodMethod gives another, or the renderer ends): the drawer reads the method's static mesh to
  // order its draws.
  static Result<std::unique_ptr<Renderer>> create(const Heightfield& field, const LodMethod& method,
                                                  const RendererOptions& options = {});
  ~Renderer();

  // Draws another LOD method of the same field from the next frame: only the drawer is replaced; the
  // lighting (AO, shadows) and the sky stay. On error the current drawer stays. `method` as in create().
  Status setLodMethod(const LodMethod& method);

  // Streamed terrain (core/tile_window.h): a field of the same size replaces the terrain from the next frame,
  // with its materials' splat and colour maps made off the render thread (TerrainMaterials::replaceMaps);
  // the LOD method is the caller's (a method whose drawer reads the heights from the texture: CDLOD). The
  // renderer must have been created without ambient occlusion. `field` must outlive its use. world_origin_m:
  // the world x, z of the field's sample (0, 0), which anchors the materials (TerrainMaterialsOptions).
  Status replaceTerrain(const Heightfield& field, SplatMap splat, MapTexels colour,
                        glm::dvec2 world_origin_m = {});
  // replaceTerrain spread over frames, so that no frame pays for a whole window's upload: stageTerrain
  // queues the field's heights, splat and colour maps (for a renderer created with holes, the new mask too:
  // 0 or 255 per sample; and the colour map's mip levels, colourMapLevels, made off the render thread) for
  // upload into a second set of textures, and each uploadStaged(budget) uploads at most `budget_bytes` of
  // them (whole rows, at least one row; without colour_levels the colour map's glGenerateTextureMipmap is
  // a step of its own, which a budget cannot split). The current terrain is drawn until the last slice,
  // when uploadStaged makes the staged one current and returns true. A stageTerrain while another is staged
  // replaces it (its uploads start again). `field` must outlive its use; the errors as replaceTerrain's and
  // TerrainMaterials::stageMaps's, and the staged terrain is then dropped. lit: the window's sky (required
  // for a renderer with AO) and sun visibility, uploaded with the rest (TerrainLighting::stageField).
  Status stageTerrain(const Heightfield& field, SplatMap splat, MapTexels colour, glm::dvec2 world_origin_m,
                      std::vector<std::uint8_t> holes = {},
                      std::vector<std::vector<std::uint32_t>> colour_levels = {},
                      const StagedLighting& lit = {});
  bool uploadStaged(std::size_t budget_bytes);
  // Makes the second set of textures now, so the first stageTerrain does not pay for it (streamed terrain
  // calls it once, after create).
  void reserveStaging();
  bool staging() const;
  // A streamed terrain's far field (gl/far_field.h): drawn after the sea and the terrain, in its own
  // pass ("terrain beyond the window") whenever it has draws; the sky's aerial volume reaches its farthest
  // corner. Null: none. It must outlive its use (until another is set).
  void setFarField(FarFieldTerrain* far_field) { far_field_ = far_field; }
  // The staged terrain's uploads left, in uploadStaged's bytes (0 when none is staged).
  std::size_t stagedBytesLeft() const;

  // Draws one frame and resolves it into the framebuffer bound when called (a RenderTarget headless, the
  // window in the viewer), settings.width_px × settings.height_px, which stays bound. wait_for_timings: block
  // until this frame's GPU timer queries are done (headless renders); otherwise the newest finished frame's
  // timings are returned.
  GpuTimings render(const FrameSettings& settings, const DrawList& list, bool wait_for_timings = false);

  // The last frame's linear HDR colour (display units, before exposure), RGB float, top row first, at the
  // frame's size (the output's times renderScale).
  std::vector<float> readLinearRgb() const { return hdr_.readLinearRgb(); }
  // The names of the last frame's passes, in the order they ran.
  const std::vector<std::string_view>& lastPasses() const { return last_passes_; }
  // With FrameSettings::timePasses, the last frame's steps in order: "prepare" (the lighting's, the
  // materials' and the sky's updates — the shadow map's pass, the splat cache's fill and the sky's LUTs
  // among them), "terrain drawer" (the terrain drawer's packing and upload of the frame's list), then each
  // pass; empty without it.
  const std::vector<PassTime>& lastPassTimes() const { return last_pass_times_; }
  // The terrain program variants built so far, one per shading the frames asked for (FrameSettings::
  // genericTerrainProgram), and the last failed build's error (empty: every variant built; a failed one
  // draws with the generic program).
  std::size_t terrainVariants() const;
  const std::string& terrainVariantError() const;
  // The sea's program variants built so far (SeaSurface::pass), one per sky model, aerial perspective and
  // fog.
  std::size_t seaVariants() const { return sea_ ? sea_->variants() : 0; }
  std::string seaVariantError() const { return sea_ ? sea_->variantError() : std::string(); }

  std::size_t gpuBytes() const;
  Sky& sky() { return *sky_; }
  const TerrainLighting& lighting() const { return *lighting_; }
  const TerrainMaterials& materials() const { return *materials_; }
  // Null until a frame asked for the splat cache (or when it could not be made: splatCacheError()).
  const SplatCache* splatCache() const { return splat_cache_.get(); }
  const std::string& splatCacheError() const { return splat_cache_error_; }

 private:
  Renderer() = default;
  void run(const Pass& pass);

  std::unique_ptr<TerrainLighting> lighting_;
  std::unique_ptr<TerrainMaterials> materials_;
  SplatCacheParams splat_cache_params_;
  std::unique_ptr<SplatCache> splat_cache_;
  std::string splat_cache_error_;
  bool updateSplatCache(const FrameSettings& s, int frame_height_px);
  std::unique_ptr<TerrainStaging> staged_;  // stage()'s next field
  bool holes_ = false;  // RendererOptions::materials.holes: the drawers' KRAJINA_HOLES programs
  std::unique_ptr<Sky> sky_;
  std::unique_ptr<TerrainDrawer> drawer_;
  FarFieldTerrain* far_field_ = nullptr;
  std::optional<SeaSurface> sea_;
  HdrFrame hdr_;
  Program resolve_program_;            // upscales a frame rendered at renderScale < 1
  Program resolve_same_size_program_;  // a frame at the output's size: its texels, unfiltered
  Buffer frame_ubo_;
  VertexArray empty_vao_;
  std::vector<std::string_view> last_passes_;
  std::vector<PassTime> last_pass_times_;
  bool time_passes_ = false;                          // this frame's FrameSettings::timePasses
  std::chrono::steady_clock::time_point step_wall0_;  // the last timeStep's
  double step_cpu0_ = 0.0;
  void timeStep(std::string_view name);
  // GPU timer queries, a ring of frames: terrain, sky + sun, resolve.
  static constexpr int kQueryRing = 4, kTimed = 3;
  std::array<std::array<Query, kTimed>, kQueryRing> queries_;
  std::array<bool, kQueryRing> query_pending_{};
  int frame_index_ = 0;
  GpuTimings last_timings_;
  void collectTimings(int slot, bool wait);
};

}  // namespace krajina::gl
