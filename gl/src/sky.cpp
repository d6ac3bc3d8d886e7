#include "krajina/gl/sky.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "bindings.h"
#include "krajina/core/sky_gradient.h"
#include "krajina/gl/pipeline.h"
#include "krajina/gl/shaders.h"
#include "uniform_blocks.h"

namespace krajina::gl {
namespace {

static_assert(int(SkyModel::Gradient) == KRAJINA_SKY_GRADIENT &&
              int(SkyModel::Physical) == KRAJINA_SKY_PHYSICAL);

constexpr int kCubeSize = 128;
// After a LUT pass: sampled by later passes, written again by image stores, read back by glGetTextureImage.
constexpr GLbitfield kLutBarriers =
    GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT;
constexpr int kTransmittanceW = 256, kTransmittanceH = 64, kMultiN = 32, kAerialN = 32, kSpriteSize = 64;
// The drawn sun's brightness per unit sunColor: enough that the tone curve saturates the disc at any sun
// colour above dusk, while the sprite's glow (alpha 0.35·(r_d/r)³) fades into the sky.
constexpr float kSunBrightness = 50.0f;

AtmosphereBlock atmosphereBlock(const AtmosphereParams& p) {
  const auto per_km = [](double per_m) {
    return float(per_m * 1000.0);
  };
  AtmosphereBlock u{};
  u.radii =
      glm::vec4(float(p.bottom_radius_m / 1000.0), float(p.top_radius_m / 1000.0), float(p.mie_g), 0.0f);
  u.rayleigh = glm::vec4(per_km(p.rayleigh_scattering_per_m.x), per_km(p.rayleigh_scattering_per_m.y),
                         per_km(p.rayleigh_scattering_per_m.z), float(p.rayleigh_scale_height_m / 1000.0));
  u.mie = glm::vec4(per_km(p.mie_scattering_per_m), per_km(p.mie_extinction_per_m),
                    float(p.mie_scale_height_m / 1000.0), 0.0f);
  u.ozone = glm::vec4(per_km(p.ozone_absorption_per_m.x), per_km(p.ozone_absorption_per_m.y),
                      per_km(p.ozone_absorption_per_m.z), 0.0f);
  u.ozoneLayer = glm::vec4(float(p.ozone_bottom_m / 1000.0), float(p.ozone_peak_m / 1000.0),
                           float(p.ozone_top_m / 1000.0), 0.0f);
  u.groundAlbedo = glm::vec4(glm::vec3(p.ground_albedo), 0.0f);
  return u;
}

Texture lutTexture(GLenum target, GLenum format, int w, int h, int d = 1) {
  Texture t;
  if (target == GL_TEXTURE_3D) {
    t = createTexture(target);
    glTextureStorage3D(t.id(), 1, format, w, h, d);
    setLinearClamp(t.id());
  } else {
    t = createTexture2D(target, format, w, h);
  }
  // Zeros until computed, so a read-back before the first update is defined.
  const float zero[4] = {0, 0, 0, 0};
  glClearTexImage(t.id(), 0, GL_RGBA, GL_FLOAT, zero);
  return t;
}

// A vertex array of unit directions (KRAJINA_ATTR_SKY_DIRECTION) and a triangle list: the dome and the box.
VertexArray directionVao(const Buffer& vertices, const Buffer& indices) {
  VertexArray vao = createVertexArray();
  glVertexArrayVertexBuffer(vao.id(), 0, vertices.id(), 0, sizeof(glm::vec3));
  glVertexArrayElementBuffer(vao.id(), indices.id());
  glEnableVertexArrayAttrib(vao.id(), KRAJINA_ATTR_SKY_DIRECTION);
  glVertexArrayAttribFormat(vao.id(), KRAJINA_ATTR_SKY_DIRECTION, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao.id(), KRAJINA_ATTR_SKY_DIRECTION, 0);
  return vao;
}

// Runs a compute pass writing `out` (level 0) over a w×h grid of 8×8 groups (or `groups` when given).
void dispatch(const Program& program, const Texture& out, GLenum format, int w, int h, bool layered = false) {
  glUseProgram(program.id());
  glBindImageTexture(KRAJINA_IMAGE_OUT, out.id(), 0, layered ? GL_TRUE : GL_FALSE, 0, GL_WRITE_ONLY, format);
  glDispatchCompute(GLuint((w + 7) / 8), GLuint((h + 7) / 8), 1);
  glMemoryBarrier(kLutBarriers);
}

}  // namespace

Result<std::unique_ptr<Sky>> Sky::create(const AtmosphereParams& params, int dome_detail, int dome_rings,
                                         std::string gl_renderer) {
  std::unique_ptr<Sky> s(new Sky());
  s->params_ = params;
  s->gl_renderer_ = std::move(gl_renderer);
  struct Build {
    Program* program;
    std::initializer_list<std::string_view> files;
  };
  for (const Build& b : {Build{&s->dome_program_, {"sky_dome.vert", "sky_dome.frag"}},
                         Build{&s->pixel_program_, {"sky.vert", "sky.frag"}},
                         Build{&s->sun_program_, {"sun.vert", "sun.frag"}},
                         Build{&s->sun_sphere_program_, {"sun_sphere.vert", "sun_sphere.frag"}},
                         Build{&s->panorama_program_, {"sky.vert", "sky_panorama.frag"}},
                         Build{&s->box_program_, {"sky_box.vert", "sky_box.frag"}},
                         Build{&s->cube_face_program_, {"sky.vert", "sky_cubemap.frag"}},
                         Build{&s->transmittance_program_, {"atmo_transmittance.comp"}},
                         Build{&s->multi_program_, {"atmo_multiscatter.comp"}},
                         Build{&s->sky_view_program_, {"atmo_skyview.comp"}},
                         Build{&s->irradiance_program_, {"atmo_irradiance.comp"}},
                         Build{&s->aerial_program_, {"atmo_aerial.comp"}}}) {
    auto built = buildProgram(b.files);
    if (!built) return built.error();
    *b.program = std::move(*built);
  }

  const AtmosphereBlock au = atmosphereBlock(params);
  s->atmosphere_ubo_ = createBuffer(sizeof(au), &au, 0);
  s->sky_ubo_ = createBuffer(sizeof(SkyBlock), nullptr, GL_DYNAMIC_STORAGE_BIT);

  const SkyMesh dome = buildSkydome(dome_detail, dome_rings);
  s->dome_vertices_ =
      createBuffer(GLsizeiptr(dome.positions.size() * sizeof(glm::vec3)), dome.positions.data(), 0);
  s->dome_indices_ =
      createBuffer(GLsizeiptr(dome.indices.size() * sizeof(std::uint32_t)), dome.indices.data(), 0);
  s->dome_index_count_ = GLsizei(dome.indices.size());
  s->dome_vao_ = directionVao(s->dome_vertices_, s->dome_indices_);
  const SkyMesh box = buildSkybox();
  s->box_vertices_ =
      createBuffer(GLsizeiptr(box.positions.size() * sizeof(glm::vec3)), box.positions.data(), 0);
  s->box_indices_ =
      createBuffer(GLsizeiptr(box.indices.size() * sizeof(std::uint32_t)), box.indices.data(), 0);
  s->box_index_count_ = GLsizei(box.indices.size());
  s->box_vao_ = directionVao(s->box_vertices_, s->box_indices_);
  s->empty_vao_ = createVertexArray();
  s->sky_cube_ = createTexture2D(GL_TEXTURE_CUBE_MAP, GL_RGBA16F, kCubeSize, kCubeSize);
  s->cube_fbo_ = createFramebuffer();

  s->transmittance_ = lutTexture(GL_TEXTURE_2D, GL_RGBA32F, kTransmittanceW, kTransmittanceH);
  s->multi_scattering_ = lutTexture(GL_TEXTURE_2D, GL_RGBA32F, kMultiN, kMultiN);
  s->irradiance_ = lutTexture(GL_TEXTURE_2D, GL_RGBA32F, 1, 1);
  s->aerial_ = lutTexture(GL_TEXTURE_3D, GL_RGBA16F, kAerialN, kAerialN, kAerialN);

  const std::vector<std::uint8_t> sprite = makeSunSprite(kSpriteSize, kSunSpriteDiscFraction);
  s->sun_sprite_ = createTexture2D(GL_TEXTURE_2D, GL_RGBA8, kSpriteSize, kSpriteSize, 7);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(s->sun_sprite_.id(), 0, 0, 0, kSpriteSize, kSpriteSize, GL_RGBA, GL_UNSIGNED_BYTE,
                      sprite.data());
  glGenerateTextureMipmap(s->sun_sprite_.id());
  return s;
}

void Sky::buildStaticLuts() {
  glBindBufferBase(GL_UNIFORM_BUFFER, KRAJINA_UBO_ATMOSPHERE, atmosphere_ubo_.id());
  dispatch(transmittance_program_, transmittance_, GL_RGBA32F, kTransmittanceW, kTransmittanceH);
  glBindTextureUnit(KRAJINA_TEX_TRANSMITTANCE, transmittance_.id());
  dispatch(multi_program_, multi_scattering_, GL_RGBA32F, kMultiN, kMultiN);
  static_luts_ = true;
}

void Sky::buildSkyView(float altitude_km, float sun_zenith_cos) {
  // The per-pixel tiers (the cube map's texels are per pixel too) take the full-size LUT.
  const bool pixel = tier_ == SkyTier::Pixel || tier_ == SkyTier::Cubemap;
  const int w = pixel ? 192 : 96, h = pixel ? 108 : 54, steps = pixel ? 30 : 20;
  if (w != sky_view_width_ || h != sky_view_height_) {
    sky_view_ = lutTexture(GL_TEXTURE_2D, GL_RGBA32F, w, h);
    sky_view_width_ = w, sky_view_height_ = h;
  }
  sky_view_steps_ = steps;
  ++sky_view_version_;
  glBindTextureUnit(KRAJINA_TEX_TRANSMITTANCE, transmittance_.id());
  glBindTextureUnit(KRAJINA_TEX_MULTI_SCATTERING, multi_scattering_.id());
  glUseProgram(sky_view_program_.id());
  glUniform4f(0, altitude_km, sun_zenith_cos, float(steps), 0.0f);
  dispatch(sky_view_program_, sky_view_, GL_RGBA32F, w, h);
  glBindTextureUnit(KRAJINA_TEX_SKY_VIEW, sky_view_.id());
  glUseProgram(irradiance_program_.id());
  glUniform4f(0, altitude_km, 0.0f, 0.0f, 0.0f);
  glBindImageTexture(KRAJINA_IMAGE_OUT, irradiance_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  glDispatchCompute(1, 1, 1);
  glMemoryBarrier(kLutBarriers);
  sky_view_altitude_km_ = altitude_km;
  sky_view_sun_cos_ = sun_zenith_cos;
}

void Sky::buildAerial(const SkyFrame& f, float altitude_km) {
  glBindTextureUnit(KRAJINA_TEX_TRANSMITTANCE, transmittance_.id());
  glBindTextureUnit(KRAJINA_TEX_MULTI_SCATTERING, multi_scattering_.id());
  glUseProgram(aerial_program_.id());
  aerial_depth_km_ = float(std::max(f.aerialDepth_m, 1.0) / 1000.0);
  glUniform4f(0, altitude_km, aerial_depth_km_, 0.0f, 0.0f);
  glUniformMatrix4fv(1, 1, GL_FALSE, &f.invViewProjRel[0][0]);
  glUniform3f(2, f.sunDirection.x, f.sunDirection.y, f.sunDirection.z);
  dispatch(aerial_program_, aerial_, GL_RGBA16F, kAerialN, kAerialN, /*layered=*/true);
  aerial_inv_view_proj_ = f.invViewProjRel;
  aerial_sun_ = f.sunDirection;
  aerial_altitude_km_ = altitude_km;
}

void Sky::uploadUniforms(const SkySettings& st, const SkyFrame& f, float altitude_km) {
  const glm::vec3 sun = glm::normalize(f.sunDirection);
  const SkyGradient gradient = skyGradientForSun(sun);
  const double elevation_deg = std::asin(std::clamp(double(sun.y), -1.0, 1.0)) * 180.0 / std::numbers::pi;
  if (st.model == SkyModel::Physical) {
    light_.sunColor = sunColorFromTransmittance(params_, elevation_deg, double(altitude_km) * 1000.0);
    light_.ambient = glm::vec3(0.0f);
  } else {
    light_.sunColor = f.sunColor.value_or(gradient.sunColor);
    light_.ambient = gradient.ambient;
  }
  SkyBlock u{};
  const double radius_rad = 0.5 * std::clamp(st.sunSize_deg, 1e-3, 30.0) * std::numbers::pi / 180.0;
  u.sunDirection = glm::vec4(sun, float(std::cos(radius_rad)));
  u.sunColor = glm::vec4(light_.sunColor, kSunBrightness);
  u.zenith = glm::vec4(gradient.zenith, 1.0f);
  u.horizon = glm::vec4(gradient.horizon, 1.0f);
  u.ambient = glm::vec4(light_.ambient, 1.0f);
  // The thesis's LightAmbiColor: the light's ambient component, a fraction of the day cycle's sun colour.
  const glm::vec3 light_ambient = light_.sunColor * st.thesis.ambient_fraction;
  const ThesisSkyColors thesis = thesisSkyColors(light_ambient, st.thesis.att_color);
  u.thesisLight = glm::vec4(light_ambient, 0.0f);
  u.thesisSunFloor = float(st.thesis.sun_floor);
  u.thesisFar = glm::vec4(thesis.far_color, 1.0f);
  u.thesisZenith = glm::vec4(thesis.sky_color, 1.0f);
  exposure_ = st.exposure;
  if (st.model == SkyModel::Physical && st.autoExposure) exposure_ *= autoExposure(light_.sunColor, sun.y);
  u.model = int(st.model);
  u.thesisSunAdded = st.thesis.sun_term == ThesisSunTerm::Add ? 1 : 0;
  u.sunShape = st.sunShape == SunShape::Quad   ? KRAJINA_SUN_QUAD
               : st.sunShape == SunShape::Disc ? KRAJINA_SUN_DISC
               : st.sunShape == SunShape::None ? KRAJINA_SUN_NONE
                                               : KRAJINA_SUN_SPHERE;
  u.sunQuadHalfTan = float(std::tan(radius_rad / double(kSunSpriteDiscFraction)));
  // The sky view's horizon for this viewer, once per frame rather than per pixel (atmosphere.glsl).
  const double bottom_km = params_.bottom_radius_m / 1000.0, r_km = bottom_km + double(altitude_km);
  const double beta =
      std::acos(std::clamp(std::sqrt(std::max(r_km * r_km - bottom_km * bottom_km, 0.0)) / r_km, -1.0, 1.0));
  u.horizonZenithAngle = float(std::numbers::pi - beta);
  u.horizonBeta = float(beta);
  glNamedBufferSubData(sky_ubo_.id(), 0, sizeof(u), &u);
  // What the cube map depends on: these uniforms (the model, its colours, the sun) and the sky-view LUT.
  static_assert(sizeof(u) + sizeof(sky_view_version_) == kSkyKeyBytes);
  std::memcpy(sky_key_.data(), &u, sizeof(u));
  std::memcpy(sky_key_.data() + sizeof(u), &sky_view_version_, sizeof(sky_view_version_));
}

float Sky::lutAltitudeKm(double altitude_m) const {
  // The LUTs hold the sky from sea level up to 1 km below the atmosphere's top.
  return float(std::clamp(altitude_m, 0.0, params_.top_radius_m - params_.bottom_radius_m - 1000.0) / 1000.0);
}

void Sky::update(const SkySettings& st, const SkyFrame& f) {
  tier_ = resolveSkyTier(st.tier, gl_renderer_);
  sun_shape_ = st.sunShape;
  const float altitude_km = lutAltitudeKm(f.viewerAltitude_m);
  glBindBufferBase(GL_UNIFORM_BUFFER, KRAJINA_UBO_ATMOSPHERE, atmosphere_ubo_.id());
  if (st.model == SkyModel::Physical) {
    if (!static_luts_) buildStaticLuts();
    const float sun_cos = std::clamp(glm::normalize(f.sunDirection).y, -1.0f, 1.0f);
    const int want_w = tier_ == SkyTier::Pixel || tier_ == SkyTier::Cubemap ? 192 : 96;
    // 1e-4 in cos θ_s is 0.006° at the horizon; 5 m of altitude moves the horizon's haze imperceptibly.
    if (want_w != sky_view_width_ || std::abs(sun_cos - sky_view_sun_cos_) > 1e-4f ||
        std::abs(altitude_km - sky_view_altitude_km_) > 0.005f)
      buildSkyView(altitude_km, sun_cos);
    const float depth_km = float(std::max(f.aerialDepth_m, 1.0) / 1000.0);
    if (st.aerialPerspective && (f.invViewProjRel != aerial_inv_view_proj_ || f.sunDirection != aerial_sun_ ||
                                 altitude_km != aerial_altitude_km_ || depth_km != aerial_depth_km_))
      buildAerial(f, altitude_km);
  }
  uploadUniforms(st, f, altitude_km);
  aerial_perspective_ = st.model == SkyModel::Physical && st.aerialPerspective;
  // Only when the sky changed. (On llvmpipe a re-render costs ~0.2–0.3 s in a frame that also draws the
  // terrain, though 2 ms alone — see the README's sky measurements; `auto` never picks this tier there.)
  if (tier_ == SkyTier::Cubemap && (!cube_valid_ || sky_key_ != cube_key_)) {
    renderCubemap();
    cube_key_ = sky_key_;
    cube_valid_ = true;
  }
  unbindLutInputs();
}

void Sky::unbindLutInputs() {
  for (GLuint unit : {KRAJINA_TEX_TRANSMITTANCE, KRAJINA_TEX_MULTI_SCATTERING, KRAJINA_TEX_SKY_VIEW})
    glBindTextureUnit(unit, 0);
  glBindImageTexture(KRAJINA_IMAGE_OUT, 0, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  glBindBufferBase(GL_UNIFORM_BUFFER, KRAJINA_UBO_ATMOSPHERE, 0);
  glUseProgram(0);
}

void Sky::addSurfaceInputs(Pass& pass) const {
  // A placeholder sky view until the physical model runs (the other models never read it).
  pass.uniforms(KRAJINA_UBO_ATMOSPHERE, atmosphere_ubo_.id())
      .uniforms(KRAJINA_UBO_SKY, sky_ubo_.id())
      .read(KRAJINA_TEX_SKY_VIEW, sky_view_ ? sky_view_.id() : transmittance_.id())
      .read(KRAJINA_TEX_SKY_IRRADIANCE, irradiance_.id())
      .read(KRAJINA_TEX_AERIAL, aerial_.id());
}

Pass Sky::offscreenPass(std::string_view name, const PassTarget& target, const Program& program) const {
  Pass pass;
  pass.name = name;
  pass.target = target;
  pass.state = PipelineState::fullScreen();
  pass.program = program.id();
  addSurfaceInputs(pass);
  return pass;
}

void Sky::renderCubemap() {
  Pass pass = offscreenPass("sky cube map", {cube_fbo_.id(), kCubeSize, kCubeSize}, cube_face_program_);
  pass.draw = [&] {
    glUniform1f(1, float(kCubeSize));
    glBindVertexArray(empty_vao_.id());
    for (int face = 0; face < 6; ++face) {
      glNamedFramebufferTextureLayer(cube_fbo_.id(), GL_COLOR_ATTACHMENT0, sky_cube_.id(), 0, face);
      glUniform1i(0, face);
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    glBindVertexArray(0);
  };
  runOffscreenPass(pass);
}

Pass Sky::skyPass(const PassTarget& target, GLuint frame_ubo) const {
  Pass pass;
  pass.name = "sky";
  pass.target = target;
  pass.state.depthFunc =
      GL_GEQUAL;  // only where the depth is still the cleared 0 (reversed-Z: infinitely far)
  pass.state.depthWrite = false;
  pass.state.cullBackFaces = false;
  pass.uniforms(KRAJINA_UBO_FRAME, frame_ubo);
  addSurfaceInputs(pass);
  if (tier_ == SkyTier::Pixel) {
    pass.program = pixel_program_.id();
    pass.draw = [this] {
      glBindVertexArray(empty_vao_.id());
      glDrawArrays(GL_TRIANGLES, 0, 3);
      glBindVertexArray(0);
    };
  } else if (tier_ == SkyTier::Box || tier_ == SkyTier::Cubemap) {
    pass.program = box_program_.id();
    pass.read(KRAJINA_TEX_SKY_CUBE, sky_cube_.id());
    pass.draw = [this] {
      glUniform1i(0, tier_ == SkyTier::Cubemap ? 1 : 0);
      glBindVertexArray(box_vao_.id());
      glDrawElements(GL_TRIANGLES, box_index_count_, GL_UNSIGNED_INT, nullptr);
      glBindVertexArray(0);
    };
  } else {
    pass.program = dome_program_.id();
    pass.draw = [this] {
      glBindVertexArray(dome_vao_.id());
      glDrawElementsInstanced(GL_TRIANGLES, dome_index_count_, GL_UNSIGNED_INT, nullptr, 2);
      glBindVertexArray(0);
    };
  }
  return pass;
}

std::optional<Pass> Sky::sunPass(const PassTarget& target, GLuint frame_ubo) const {
  // Sun shape "none" keeps only the sky's own glow; a set sun (no light left) would add nothing.
  if (sun_shape_ == SunShape::None || rec709Luminance(light_.sunColor) <= 1e-4f) return std::nullopt;
  Pass pass;
  pass.name = "sun";
  pass.target = target;
  pass.state.depthFunc = GL_GEQUAL;  // where no terrain was drawn
  pass.state.depthWrite = false;
  pass.state.cullBackFaces = false;
  // The sun's radiance adds to the sky's along the same rays, in the linear frame: however dim it is at dusk
  // it never darkens the sky behind it.
  pass.state.blend = Blend::Add;
  pass.uniforms(KRAJINA_UBO_FRAME, frame_ubo).uniforms(KRAJINA_UBO_SKY, sky_ubo_.id());
  if (sun_shape_ == SunShape::Sphere) {
    // The skydome's mesh and its mirror make the sphere.
    pass.program = sun_sphere_program_.id();
    pass.draw = [this] {
      glBindVertexArray(dome_vao_.id());
      glDrawElementsInstanced(GL_TRIANGLES, dome_index_count_, GL_UNSIGNED_INT, nullptr, 2);
      glBindVertexArray(0);
    };
  } else {
    pass.program = sun_program_.id();
    pass.read(KRAJINA_TEX_SUN_SPRITE, sun_sprite_.id());
    pass.draw = [this] {
      glUniform1f(0, kSunSpriteDiscFraction);
      glBindVertexArray(empty_vao_.id());
      glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
      glBindVertexArray(0);
    };
  }
  return pass;
}

std::vector<float> Sky::renderPanorama(int width, int height, bool linear) {
  Texture color = createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(color.id(), 1, GL_RGBA32F, width, height);
  Framebuffer fbo = createFramebuffer();
  glNamedFramebufferTexture(fbo.id(), GL_COLOR_ATTACHMENT0, color.id(), 0);
  Pass pass = offscreenPass("sky panorama", {fbo.id(), width, height}, panorama_program_);
  pass.draw = [&] {
    glUniform1i(0, linear ? 1 : 0);
    glUniform2f(1, float(width), float(height));
    glUniform1f(2, float(exposure_));
    glBindVertexArray(empty_vao_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
  };
  runOffscreenPass(pass);
  std::vector<float> pixels(std::size_t(width) * std::size_t(height) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo.id());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, pixels.data());
  // GL's rows run bottom-up: flip to top row first.
  const std::size_t row = std::size_t(width) * 4;
  for (int y = 0; y < height / 2; ++y)
    std::swap_ranges(pixels.begin() + std::ptrdiff_t(std::size_t(y) * row),
                     pixels.begin() + std::ptrdiff_t(std::size_t(y + 1) * row),
                     pixels.begin() + std::ptrdiff_t(std::size_t(height - 1 - y) * row));
  return pixels;
}

std::vector<float> Sky::readLut(Lut which, int& w, int& h, int& d) const {
  const Texture* t = nullptr;
  d = 1;
  switch (which) {
    case Lut::Transmittance:
      t = &transmittance_, w = kTransmittanceW, h = kTransmittanceH;
      break;
    case Lut::MultiScattering:
      t = &multi_scattering_, w = h = kMultiN;
      break;
    case Lut::SkyView:
      t = &sky_view_, w = sky_view_width_, h = sky_view_height_;
      break;
    case Lut::Irradiance:
      t = &irradiance_, w = h = 1;
      break;
    case Lut::Aerial:
      t = &aerial_, w = h = d = kAerialN;
      break;
  }
  std::vector<float> out(std::size_t(w) * std::size_t(h) * std::size_t(d) * 4);
  if (!*t || out.empty()) return out;
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTextureImage(t->id(), 0, GL_RGBA, GL_FLOAT, GLsizei(out.size() * sizeof(float)), out.data());
  return out;
}

SkyLutTimings Sky::profileLuts(const SkySettings& st, const SkyFrame& f) {
  tier_ = resolveSkyTier(st.tier, gl_renderer_);
  const float altitude_km = lutAltitudeKm(f.viewerAltitude_m);
  // Wall time from glFinish to glFinish: llvmpipe's timer queries read 0 for compute dispatches, and on a GPU
  // this adds only the submission latency.
  const auto timed = [&](auto&& pass) {
    glFinish();
    const auto t0 = std::chrono::steady_clock::now();
    pass();
    glFinish();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  SkyLutTimings t;
  glBindBufferBase(GL_UNIFORM_BUFFER, KRAJINA_UBO_ATMOSPHERE, atmosphere_ubo_.id());
  t.transmittance_ms = timed([&] {
    dispatch(transmittance_program_, transmittance_, GL_RGBA32F, kTransmittanceW, kTransmittanceH);
  });
  glBindTextureUnit(KRAJINA_TEX_TRANSMITTANCE, transmittance_.id());
  t.multiScattering_ms =
      timed([&] { dispatch(multi_program_, multi_scattering_, GL_RGBA32F, kMultiN, kMultiN); });
  static_luts_ = true;
  const float sun_cos = std::clamp(glm::normalize(f.sunDirection).y, -1.0f, 1.0f);
  // The sky view and the irradiance are one call; time them together, then the irradiance alone.
  const double both = timed([&] { buildSkyView(altitude_km, sun_cos); });
  t.irradiance_ms = timed([&] {
    glUseProgram(irradiance_program_.id());
    glUniform4f(0, altitude_km, 0.0f, 0.0f, 0.0f);
    glBindImageTexture(KRAJINA_IMAGE_OUT, irradiance_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(kLutBarriers);
  });
  t.skyView_ms = std::max(0.0, both - t.irradiance_ms);
  t.aerial_ms = timed([&] { buildAerial(f, altitude_km); });
  update(st, f);
  return t;
}

std::size_t Sky::gpuBytes() const {
  const std::size_t rgba32 = 16;
  return rgba32 * (std::size_t(kTransmittanceW) * kTransmittanceH + kMultiN * kMultiN + 1 +
                   std::size_t(sky_view_width_) * std::size_t(sky_view_height_)) +
         8 * std::size_t(kAerialN) * kAerialN * kAerialN +
         std::size_t(kSpriteSize) * kSpriteSize * 4 * 4 / 3 + std::size_t(dome_index_count_) * 4 +
         6 * std::size_t(kCubeSize) * kCubeSize * 8;
}

}  // namespace krajina::gl
