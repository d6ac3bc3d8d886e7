// The sky on the GPU: every model of core/sky.h drawn per dome vertex or per pixel, the sun as a sprite quad
// or a disc, the physical model's LUTs built by compute passes (the formulas and the CPU reference are in
// core/atmosphere.h; gl_tests check the GPU LUTs against it), its aerial-perspective volume and its sky
// irradiance (the terrain's ambient light), and equirectangular panoramas.
//
// Per frame the renderer calls update() before the terrain (it rebuilds what changed and fills the sky's
// uniform block; it binds nothing for later passes), gives every surface pass the sky's inputs
// (addSurfaceInputs: the sky's colour for fog, its light, the aerial-perspective volume), and runs skyPass()
// (the sky where the depth buffer is still at its cleared 0) and sunPass() after the surfaces. Every pass
// writes linear radiance into the renderer's HDR frame.
//
// LUTs (physical model only, each rebuilt only when what it depends on changed):
//   transmittance       256×64 RGBA32F, 40 steps              once
//   multiple scattering  32×32 RGBA32F, 64 directions × 20     once
//   sky view            192×108 × 30 steps (pixel, cubemap tiers), 96×54 × 20 (vertex, box tiers)
//                                                             when the sun's elevation or the viewer's
//                                                             altitude moved
//   sky irradiance        1×1, 16×32 cells of the sky view    with the sky view
//   aerial perspective   32×32×32 RGBA16F, one march per column  when the camera or the sun moved
// The cubemap tier's 6×128² RGBA16F cube map is rendered from the model (98 304 texels) when the sky changed.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "krajina/core/atmosphere.h"
#include "krajina/core/result.h"
#include "krajina/core/sky.h"
#include "krajina/core/skydome.h"
#include "krajina/gl/objects.h"
#include "krajina/gl/pass.h"

namespace krajina::gl {

struct SkySettings {
  SkyModel model = SkyModel::Physical;
  SkyTier tier = SkyTier::Auto;  // resolved against the context's GL_RENDERER (resolveSkyTier)
  SunShape sunShape = SunShape::Quad;
  double sunSize_deg = 0.533;     // the drawn disc's angular diameter (the real sun's 0.533°), (0, 30]
  bool aerialPerspective = true;  // physical model: haze over distant terrain from the atmosphere
  double exposure = 1.0;          // multiplies display units before the tone curve
  bool autoExposure = true;       // physical model: times autoExposure() of core/sky.h for the sun
  // The thesis colouring's constants; its variant comes from `model`.
  ThesisSkyParams thesis;
  bool operator==(const SkySettings&) const = default;
};

struct SkyFrame {
  glm::vec3 sunDirection{0.0f, 1.0f, 0.0f};  // unit, towards the sun
  // The day cycle's sun colour (the thesis's 12-colour table); gradient and thesis models only. Unset: the
  // gradient's sunlight (sky_gradient.h). The physical model always takes the transmittance.
  std::optional<glm::vec3> sunColor;
  double viewerAltitude_m = 0.0;   // above sea level, clamped to [0, 59 km] for the LUTs
  glm::mat4 invViewProjRel{1.0f};  // clip → world direction (camera at the origin), for the aerial volume
  double aerialDepth_m = 32000.0;  // the aerial volume's depth; terrain farther gets its last slice
};

// The light the terrain receives this frame, in display units (sky_common.glsl).
struct SkyLight {
  glm::vec3 sunColor{0.0f};
  glm::vec3 ambient{0.0f};  // the physical model's comes from the GPU (sky irradiance); this is 0 then
};

// Time of each LUT pass, wall clock from glFinish to glFinish (profileLuts()).
struct SkyLutTimings {
  double transmittance_ms = 0.0, multiScattering_ms = 0.0, skyView_ms = 0.0, irradiance_ms = 0.0,
         aerial_ms = 0.0;
};

class Sky {
 public:
  // Compiles the passes and creates the LUT textures (nothing is computed yet). dome_detail, dome_rings: the
  // skydome of the vertex tier (skydome.h; settings [sky] detail and rings). gl_renderer: GL_RENDERER, for
  // SkyTier::Auto.
  static Result<std::unique_ptr<Sky>> create(const AtmosphereParams& params, int dome_detail, int dome_rings,
                                             std::string gl_renderer);

  // Fills the sky uniforms and recomputes the LUTs the frame needs. Leaves nothing bound.
  void update(const SkySettings& settings, const SkyFrame& frame);
  // What a surface pass reads to light itself and to apply the atmosphere (atmosphere_apply.glsl): the
  // Atmosphere and Sky blocks, the sky view, the sky irradiance and the aerial-perspective volume.
  void addSurfaceInputs(Pass& pass) const;
  // The sky (this update's tier) into `target` where the depth is 0, and the sun added to it (none when its
  // shape is none or it has set). frame_ubo: the FrameBlock (the view). After update().
  Pass skyPass(const PassTarget& target, GLuint frame_ubo) const;
  std::optional<Pass> sunPass(const PassTarget& target, GLuint frame_ubo) const;
  bool aerialPerspective() const { return aerial_perspective_; }  // this update's: physical and asked for
  float aerialDepth_km() const { return aerial_depth_km_; }

  SkyTier tier() const { return tier_; }  // resolved in the last update()
  const SkyLight& light() const { return light_; }
  double exposure() const { return exposure_; }  // the exposure applied in the last update()

  // An equirectangular panorama (sky_panorama.frag's layout) of the last update()'s sky, RGBA32F, top row
  // first. linear: display units; otherwise after exposure, tone curve and sRGB (0..1).
  std::vector<float> renderPanorama(int width, int height, bool linear);

  // Tests: a LUT read back as RGBA32F, x fastest then y then z; sizes out. The LUTs hold what the last
  // update() computed (zeros before).
  enum class Lut { Transmittance, MultiScattering, SkyView, Irradiance, Aerial };
  std::vector<float> readLut(Lut which, int& width, int& height, int& depth) const;

  // Rebuilds every LUT for `frame`, timing each pass alone (it waits for the GPU before and after each).
  SkyLutTimings profileLuts(const SkySettings& settings, const SkyFrame& frame);

  std::size_t gpuBytes() const;

 private:
  Sky() = default;
  void buildStaticLuts();
  void buildSkyView(float altitude_km, float sun_zenith_cos);
  void buildAerial(const SkyFrame& frame, float altitude_km);
  float lutAltitudeKm(double altitude_m) const;
  void uploadUniforms(const SkySettings& settings, const SkyFrame& frame, float altitude_km);

  std::string gl_renderer_;
  AtmosphereParams params_;
  SkyTier tier_ = SkyTier::Vertex;
  SunShape sun_shape_ = SunShape::Quad;
  SkyLight light_;
  double exposure_ = 1.0;
  Program dome_program_, pixel_program_, sun_program_, sun_sphere_program_, panorama_program_, box_program_,
      cube_face_program_;
  Program transmittance_program_, multi_program_, sky_view_program_, irradiance_program_, aerial_program_;
  Buffer atmosphere_ubo_, sky_ubo_, dome_vertices_, dome_indices_;
  Buffer box_vertices_, box_indices_;
  VertexArray dome_vao_, box_vao_, empty_vao_;
  GLsizei dome_index_count_ = 0, box_index_count_ = 0;
  Texture sky_cube_;  // SkyTier::Cubemap: 6 × kCubeSize² RGBA16F, re-rendered when the sky changed
  // The sky uniforms (SkyBlock, 160 bytes) and sky-view version of this update (sky_key_) and of the cube map
  // (cube_key_, once cube_valid_).
  static constexpr std::size_t kSkyKeyBytes = 160 + sizeof(unsigned);
  std::array<unsigned char, kSkyKeyBytes> sky_key_{}, cube_key_{};
  bool cube_valid_ = false;
  unsigned sky_view_version_ = 0;
  Framebuffer cube_fbo_;
  void renderCubemap();
  void unbindLutInputs();
  // A full-screen pass of the sky's colour into an offscreen target (cube faces, panoramas).
  Pass offscreenPass(std::string_view name, const PassTarget& target, const Program& program) const;
  bool aerial_perspective_ = false;
  Texture transmittance_, multi_scattering_, sky_view_, irradiance_, aerial_, sun_sprite_;
  int sky_view_width_ = 0, sky_view_height_ = 0, sky_view_steps_ = 0;
  bool static_luts_ = false;
  // What the sky view and the aerial volume were last computed for (recomputed when these change).
  float sky_view_altitude_km_ = -1.0f, sky_view_sun_cos_ = 2.0f;
  glm::mat4 aerial_inv_view_proj_{0.0f};
  glm::vec3 aerial_sun_{0.0f};
  float aerial_altitude_km_ = -1.0f, aerial_depth_km_ = 0.0f;
};

}  // namespace krajina::gl
