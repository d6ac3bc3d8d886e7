// The frame: terrain (any LOD method's DrawList over its static mesh) with per-pixel sun lighting, colour by
// height and slope and exponential height fog, then the sky gradient behind it. Draws into whatever
// framebuffer is bound (a RenderTarget headless, the window in the viewer).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec4.hpp>

#include <glm/vec3.hpp>

#include "krajina/core/camera.h"
#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"
#include "krajina/core/relight.h"
#include "krajina/core/result.h"
#include "krajina/gl/objects.h"
#include "krajina/gl/shadow_map.h"
#include "krajina/gl/sky.h"

namespace krajina::gl {

// The shadows the terrain casts on itself. The order is the CLI's and the viewer's (exact, map, off).
enum class TerrainShadows {
  Exact,  // the CPU's exact sweep (core/shadow_height.h), soft from the sun's disc, relit off the render
          // thread
  Map,    // the GPU's depth pass from the sun (gl/shadow_map.h)
  Off,
};

struct FrameSettings {
  Camera camera;
  int width_px = 320;
  int height_px = 180;
  glm::vec3 sunDirection{0.0f, 1.0f, 0.0f};  // unit, towards the sun
  // The day cycle's sun colour (the thesis's 12 colours) for the gradient and thesis skies (SkyFrame).
  std::optional<glm::vec3> sunColor;
  SkySettings sky;                 // model, tier, sun shape and size, aerial perspective, exposure
  double fogDensity_per_m = 8e-5;  // analytic height fog at the terrain's mean height, any sky; 0 = none
  bool wireframe = false;
  TerrainShadows terrainShadows = TerrainShadows::Exact;  // the shadows the terrain casts on itself
  // The CPU sweep runs off the render thread. true: this frame waits for the map of this frame's sun
  // (headless renders, tests); false (the viewer): it shows the newest finished map, at most two sweeps
  // behind a sun that moves every frame, and never stalls.
  bool waitForShadows = true;
  // The sky light reaches valleys less (needs RendererOptions::ambientOcclusion).
  bool ambientOcclusion = true;
  bool colorByLevel = false;   // tint the terrain by each draw's LOD level
  bool drawSky = true;         // false: the clear colour shows where no terrain is (tests)
  glm::vec3 clearColor{0.0f};  // linear, written as is
};

struct GpuTimings {
  double terrain_ms = 0.0;
  double sky_ms = 0.0;
  bool valid = false;  // false until a query's result arrived
  // CPU: recomputing and uploading the sun-visibility map, or issuing the shadow map's depth pass (0 when
  // unchanged).
  double shadowUpdate_ms = 0.0;
};

struct RendererOptions {
  int skyDetail = 32;  // the vertex tier's skydome (settings [sky] detail, rings)
  int skyRings = 16;
  AtmosphereParams atmosphere;
  // Bake the terrain's sky visibility (core/sky_visibility.h: 16 horizon sweeps up to 2049² samples, 8
  // beyond) once at creation; the ambient light is multiplied by it. 103–123 ms at 1025² on 2 cores (`krajina
  // bench bake`).
  bool ambientOcclusion = true;
};

class Renderer {
 public:
  // Uploads the heightfield as an R32F texture and the method's static mesh, and creates the sky. `field`
  // must outlive the renderer.
  static Result<std::unique_ptr<Renderer>> create(const Heightfield& field, const LodMethod& method,
                                                  const RendererOptions& options = {});

  // Clears and draws one frame into the bound framebuffer. wait_for_timings: block until this frame's GPU
  // timer queries are done (headless renders); otherwise the newest finished frame's timings are returned.
  GpuTimings render(const FrameSettings& settings, const DrawList& list, bool wait_for_timings = false);

  std::size_t gpuBytes() const {
    return gpu_bytes_ + sky_->gpuBytes() + (shadow_map_ ? shadow_map_->gpuBytes() : 0);
  }
  Sky& sky() { return *sky_; }

 private:
  Renderer() = default;
  // Turns the DrawList into indirect draw commands and per-draw attributes; returns the command count.
  GLsizei buildDraws(const DrawList& list);

  const Heightfield* field_ = nullptr;
  DrawKind kind_ = DrawKind::StaticRanges;
  std::uint32_t mesh_index_count_ = 0;
  std::uint32_t draw_parameter_ = 0;
  std::unique_ptr<Sky> sky_;
  Program terrain_program_;
  Buffer vertices_, indices_, morph_deltas_, frame_ubo_;
  Buffer commands_, draw_data_, ring_levels_;  // grown as needed
  std::size_t commands_capacity_ = 0, draw_data_capacity_ = 0, ring_levels_capacity_ = 0;
  std::vector<glm::vec4> ring_level_list_;
  VertexArray terrain_vao_;
  Texture height_texture_;
  Texture sun_visibility_texture_;  // R32F, one texel per sample: fraction of the sun's disc visible
  Texture sky_visibility_texture_;  // R32F, one texel per sample: fraction of the sky visible (1 without AO)
  // The exact sweep runs on the relighter's worker thread (core/relight.h); the texture shows its newest map.
  std::unique_ptr<SunRelighter> relighter_;
  // An east–west sun's map comes transposed (relight.h): uploaded as it is, sampled with swapped coordinates;
  // into this texture (height × width) when the field is not square, else into sun_visibility_texture_.
  Texture sun_visibility_t_texture_;
  bool shadows_transposed_ = false;
  glm::vec3 shadow_sun_{0.0f};  // the sun direction last requested
  bool shadows_requested_ = false, shadows_shown_ = false;
  std::unique_ptr<SunShadowMap> shadow_map_;  // created on first use
  // Requests the sun-visibility map (core/shadow_height.h, exact running-maximum sweep) for a sun that moved
  // and uploads the newest finished one; wait: until the map for this sun is shown. Returns its CPU ms.
  double updateShadows(const glm::vec3& sun_direction, bool wait);
  std::size_t gpu_bytes_ = 0;
  static constexpr int kQueryRing = 4;
  std::array<std::array<Query, 2>, kQueryRing> queries_;
  std::array<bool, kQueryRing> query_pending_{};
  int frame_index_ = 0;
  GpuTimings last_timings_;
  struct DrawCommand {  // GL's DrawElementsIndirectCommand
    GLuint count, instanceCount, firstIndex;
    GLint baseVertex;
    GLuint baseInstance;
  };
  struct DrawData {  // per draw, read as instanced attributes (divisor 1, indexed by baseInstance)
    glm::vec4 a, b;
    glm::uvec4 i;
  };
  std::vector<DrawCommand> command_list_;
  std::vector<DrawData> draw_list_;
};

}  // namespace krajina::gl
