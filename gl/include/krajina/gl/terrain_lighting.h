// The terrain's light, owned in one place for every terrain drawer and LOD method: the height texture (and
// the TerrainBlock describing it), the sun's visibility from the CPU's exact sweep (relit off the render
// thread, core/relight.h; an east–west sun's map arrives transposed, which stays inside this class), the
// baked sky visibility (ambient occlusion, core/sky_visibility.h) and the GPU shadow map. Switching the LOD
// method keeps all of it: nothing here depends on the method.
//
// Memory: three R32F textures of the field (height, sun visibility, sky visibility: 12 bytes per sample), a
// fourth for a transposed sun visibility on a non-square field, the surface texture (RGBA16F, 8 bytes per
// sample: the heights' central differences, the sky visibility and the sun visibility, surface.glsl,
// composed on the GPU from the height, sky and sun visibility textures: the terrain reads them in one
// fetch), the shadow map when used. A new sun's sweep is read from its own texture first; once the sun stands
// still (no sweep asked for that frame, none running) it is composed into the surface texture's a, at most
// kSunComposeTexels a frame (on a software rasteriser 16.8 M texels of a 4097² map take ~0.25 s: a moving
// sun, the viewer's day, never pays for it), and from the frame it is whole the terrain reads it there.
// (gl/shadow_map.h).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include <glm/vec3.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/relight.h"
#include "krajina/core/resource_cache.h"
#include "krajina/core/result.h"
#include "krajina/gl/objects.h"
#include "krajina/gl/pass.h"
#include "krajina/gl/shadow_map.h"

namespace krajina::gl {

class StagedUploads;

// The shadows the terrain casts on itself. The order is the CLI's and the viewer's (exact, map, off) and
// uniform_blocks.h's KRAJINA_SHADOWS_*.
enum class TerrainShadows {
  Exact,  // the CPU's exact sweep (core/shadow_height.h), soft from the sun's disc, relit off the render
          // thread
  Map,    // the GPU's depth pass from the sun (gl/shadow_map.h)
  Off,
};

struct TerrainLightingFrame {
  glm::vec3 sunDirection{0.0f, 1.0f, 0.0f};  // unit, towards the sun
  TerrainShadows shadows = TerrainShadows::Exact;
  // Exact shadows: true waits for this sun's map (headless renders, tests); false shows the newest finished
  // map and never stalls (the viewer).
  bool waitForShadows = true;
  bool ambientOcclusion = true;  // only where the sky visibility was baked (create's ambient_occlusion)
};

// What a streamed terrain's window brings for its lighting, made off the render thread
// (apps/src/infinite_terrain.cpp): its sky visibility from the tiles' bakes (core/tile_bakes.h) and, for
// exact shadows, its sun visibility swept for `sun` on the window's worker. Each is field.sampleCount()
// values, row-major like the heights, kept alive by the caller until the staged field is committed.
struct StagedLighting {
  std::shared_ptr<const std::vector<float>> skyVisibility;  // required when the lighting has AO
  std::shared_ptr<const std::vector<float>> sunVisibility;  // optional (none: the sweep is remade on use)
  glm::vec3 sun{0.0f};                                      // the unit sun direction it was swept for
};

class TerrainLighting {
 public:
  // Uploads the heights and, with ambient_occlusion, bakes the sky visibility (16 horizon sweeps up to 2049²
  // samples, 8 beyond; 103–123 ms at 1025² on 2 cores). `field` must outlive this object. With a cache, the
  // bake is the cache's resource {terrain.id, terrain.variant + " sky-visibility …"}: another renderer of the
  // same terrain while this one lives (or a held copy) reuses it.
  // given_sky_visibility (a streamed window's, StagedLighting): the sky visibility as it is, not baked
  // (ambient_occlusion must be true; its size the field's, else an Error).
  static Result<std::unique_ptr<TerrainLighting>> create(
      const Heightfield& field, bool ambient_occlusion, ResourceCache* cache = nullptr,
      const ResourceKey& terrain = {},
      std::shared_ptr<const std::vector<float>> given_sky_visibility = nullptr);

  // Brings the sun's shadows up to date for this frame (a new sweep request and the newest map's upload, or
  // the shadow map's depth pass when the sun moved) and fills the LightingBlock.
  struct Update {
    double cpu_ms = 0.0;             // spent on the shadows on this thread
    bool shadowMapRendered = false;  // the "sun shadow map" pass ran
    // What the Lighting block now says (the shading's program variant must agree): KRAJINA_SHADOWS_*, the
    // sweep's map transposed, read from the surface texture, the sky visibility read.
    int shadowMode = 0;
    bool sunTransposed = false;
    bool sunInSurface = false;
    bool ambientOcclusion = false;
  };
  Update update(const TerrainLightingFrame& frame);
  ~TerrainLighting();  // joins the thread retiring a streamed field's relighter, if any

  // What a surface lit like the terrain reads: the height, surface (with the sky visibility and, once
  // composed, the sun's) and sun visibility textures, the shadow map, the Terrain and Lighting blocks. (The
  // sky visibility texture itself is only the surface's compose input.)
  void addInputs(Pass& pass) const;
  // What reads only the heights: the height and surface textures and the Terrain block (shadow caster,
  // vertex shaders, the splat cache's fill).
  void addHeightInputs(Pass& pass) const;

  // Streamed terrain (core/tile_window.h): a field of the same size replaces this one (it must outlive this
  // object in turn); its heights are uploaded, and the sun's shadows start again from it (the sweep and the
  // shadow map are remade on next use). Errors: another size, or a lighting with ambient occlusion (its
  // sky visibility comes with each field: stageField's StagedLighting).
  Status replaceField(const Heightfield& field);
  // replaceField spread over frames (Renderer::stageTerrain): the same checks but for AO; the heights'
  // upload into a second height texture (made on first use), and the lit's sky and sun visibility into
  // second textures of theirs, are added to `uploads`, and the current field stays drawn until
  // commitStagedField() makes the staged one current (after `uploads` is done). With a sun visibility the
  // commit shows it as the exact sweep's map for lit.sun (no sweep waited for; a later sun relights as
  // usual). Errors also: AO without lit.skyVisibility, a visibility of another size. `field` and lit's
  // vectors as in replaceField.
  Status stageField(const Heightfield& field, StagedUploads& uploads, const StagedLighting& lit = {});
  void commitStagedField();
  // Makes stageField's second height (and sky visibility) texture now (else on the first stageField).
  void reserveStaging();
  // The last update()'s frame (the sun and the shadow mode a streamed window's worker sweeps for); none
  // before the first.
  const std::optional<TerrainLightingFrame>& lastFrame() const { return last_frame_; }

  const Heightfield& field() const { return *field_; }
  // The baked sky visibility per sample, row-major like the field; empty without AO.
  std::span<const float> skyVisibilitySamples() const;
  // The newest exact sun visibility shown, per sample row-major like the field (untransposed here), empty
  // before the first; and a number that changes with it (the light map rebakes from them).
  std::span<const float> sunVisibilitySamples();
  std::uint64_t sunVisibilityVersion() const { return sun_visibility_version_; }
  // 1 when this object baked the sky visibility, 0 without AO or when the cache had it; tests.
  int skyVisibilityBakes() const { return sky_visibility_bakes_; }
  std::size_t gpuBytes() const;
  // The surface texture (surface.glsl), for tests that read it back.
  GLuint surfaceTexture() const { return surface_texture_.id(); }

 private:
  TerrainLighting() = default;
  double updateSweep(const glm::vec3& sun, bool wait);
  // Writes the surface texture from the height, sky and sun visibility textures (terrain_surface.comp).
  void composeSurface();
  // The next band of rows of the surface texture's sun channel (terrain_surface_sun.comp), when the sun
  // shown is not composed yet and stands still; Update::sunInSurface once it is whole.
  void stepSunCompose();
  void bindSunVisibility();  // the shown map and its transposition, for both composes
  void finishCompose();
  // The sun channel's compose a frame at most (a band of whole rows, at least 8).
  static constexpr std::size_t kSunComposeTexels = std::size_t(1) << 19;

  const Heightfield* field_ = nullptr;
  Buffer terrain_ubo_, lighting_ubo_;
  Texture height_texture_;
  Texture surface_texture_;  // RGBA16F, one texel per sample (surface.glsl); composeSurface() writes it
  Program surface_program_, surface_sun_program_;
  std::uint64_t surface_sun_version_ = 0;  // the sun_visibility_version_ whose map the surface's a holds
  std::uint64_t sun_compose_version_ = 0;  // the version the bands composed so far belong to
  int sun_compose_row_ = 0;                // the next row of that compose
  bool sun_moved_ = false;                 // this frame asked the sweep for a new sun
  Texture staged_height_texture_;          // stageField's target, swapped with height_texture_ at the commit
  const Heightfield* staged_field_ = nullptr;
  Texture staged_sky_visibility_texture_, staged_sun_visibility_texture_;  // likewise (streamed AO, sweep)
  StagedLighting staged_lit_;
  std::optional<TerrainLightingFrame> last_frame_;
  bool sun_visibility_clear_ = true;  // the sun visibility texture holds 1 everywhere (nothing uploaded)
  Texture sun_visibility_texture_;    // R32F, one texel per sample: fraction of the sun's disc visible
  Texture sky_visibility_texture_;  // R32F, one texel per sample: fraction of the sky visible (1 without AO)
  // An east–west sun's map comes transposed (relight.h): uploaded as it is and sampled with swapped
  // coordinates; into this texture (height × width) when the field is not square, else into
  // sun_visibility_texture_.
  Texture sun_visibility_t_texture_;
  bool ambient_occlusion_baked_ = false;
  int sky_visibility_bakes_ = 0;
  std::shared_ptr<const std::vector<float>> sky_visibility_;  // held: the cache keeps only a weak reference
  // The exact sweep runs on the relighter's worker thread, made on the first frame with exact shadows.
  std::unique_ptr<SunRelighter> relighter_;
  // A replaced field's idle relighter is destroyed here, off the frame (its maps are tens of MB: freeing
  // them and joining its worker took 12 ms of a 2049² window's commit); joined at the next commit.
  std::thread retiring_;
  bool shadows_transposed_ = false;
  glm::vec3 shadow_sun_{0.0f};  // the sun direction last requested
  bool shadows_requested_ = false, shadows_shown_ = false;
  // The map last uploaded, copied (the relighter's span lasts only until its next poll), in the field's
  // order.
  std::vector<float> shown_sun_visibility_;
  std::vector<float> shown_raw_;  // as it came, when transposed (reordered on demand)
  bool shown_transposed_ = false;
  std::shared_ptr<const std::vector<float>> given_sun_visibility_;  // shown: a staged window's (stageField)
  std::uint64_t sun_visibility_version_ = 0, untransposed_version_ = 0;
  std::unique_ptr<SunShadowMap> shadow_map_;  // made on first use
};

}  // namespace krajina::gl
