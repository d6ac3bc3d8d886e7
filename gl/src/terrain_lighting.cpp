#include "krajina/gl/terrain_lighting.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "bindings.h"
#include "krajina/core/sky_visibility.h"
#include "krajina/core/sun.h"
#include "krajina/gl/shaders.h"
#include "staged_uploads.h"
#include "timing.h"
#include "uniform_blocks.h"

namespace krajina::gl {
namespace {

static_assert(int(TerrainShadows::Exact) == KRAJINA_SHADOWS_SWEEP &&
              int(TerrainShadows::Map) == KRAJINA_SHADOWS_MAP &&
              int(TerrainShadows::Off) == KRAJINA_SHADOWS_OFF);

// One texel per sample, R32F.
void uploadSamples(const Texture& t, int w, int h, const float* values) {
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(t.id(), 0, 0, 0, w, h, GL_RED, GL_FLOAT, values);
}

}  // namespace

Result<std::unique_ptr<TerrainLighting>> TerrainLighting::create(
    const Heightfield& field, bool ambient_occlusion, ResourceCache* cache, const ResourceKey& terrain,
    std::shared_ptr<const std::vector<float>> given_sky_visibility) {
  if (given_sky_visibility && !ambient_occlusion)
    return Error{"terrain lighting: a sky visibility is given without ambient occlusion"};
  std::unique_ptr<TerrainLighting> l(new TerrainLighting());
  l->field_ = &field;
  const int w = field.width(), h = field.height();
  l->height_texture_ = createTexture2D(GL_TEXTURE_2D, GL_R32F, w, h);
  uploadSamples(l->height_texture_, w, h, field.heights().data());
  const float one = 1.0f;
  l->sun_visibility_texture_ = createTexture2D(GL_TEXTURE_2D, GL_R32F, w, h);
  glClearTexImage(l->sun_visibility_texture_.id(), 0, GL_RED, GL_FLOAT, &one);  // all lit until a map comes
  l->sky_visibility_texture_ = createTexture2D(GL_TEXTURE_2D, GL_R32F, w, h);
  if (ambient_occlusion) {
    const int directions = std::max(w, h) <= 2049 ? 16 : 8;
    const auto bake = [&]() -> Result<std::vector<float>> {
      std::vector<float> sky_visibility(field.sampleCount());
      computeSkyVisibility(field, {directions, 0}, sky_visibility);
      ++l->sky_visibility_bakes_;
      return sky_visibility;
    };
    if (given_sky_visibility) {
      l->sky_visibility_ = std::move(given_sky_visibility);
    } else if (cache && !terrain.id.empty()) {
      auto held = cache->acquire<std::vector<float>>(
          {terrain.id, fmt::format("{} sky-visibility directions={}", terrain.variant, directions)}, bake);
      if (!held) return held.error();
      l->sky_visibility_ = std::move(*held);
    } else {
      auto made = bake();
      if (!made) return made.error();
      l->sky_visibility_ = std::make_shared<const std::vector<float>>(std::move(*made));
    }
    if (l->sky_visibility_->size() != field.sampleCount())
      return Error{"terrain lighting: the cached sky visibility is not of this terrain's size"};
    uploadSamples(l->sky_visibility_texture_, w, h, l->sky_visibility_->data());
    l->ambient_occlusion_baked_ = true;
  } else {
    glClearTexImage(l->sky_visibility_texture_.id(), 0, GL_RED, GL_FLOAT, &one);
  }
  TerrainBlock t{};
  t.spacing_m = field.spacing();
  t.widthSamples = float(w);
  t.heightSamples = float(h);
  t.minHeight_m = field.minHeight();
  t.maxHeight_m = field.maxHeight();
  l->terrain_ubo_ = createBuffer(sizeof(t), &t, GL_DYNAMIC_STORAGE_BIT);
  l->lighting_ubo_ = createBuffer(sizeof(LightingBlock), nullptr, GL_DYNAMIC_STORAGE_BIT);
  auto program = buildProgram({"terrain_surface.comp"});
  if (!program) return program.error();
  l->surface_program_ = std::move(*program);
  auto sun_program = buildProgram({"terrain_surface_sun.comp"});
  if (!sun_program) return sun_program.error();
  l->surface_sun_program_ = std::move(*sun_program);
  l->surface_texture_ = createTexture2D(GL_TEXTURE_2D, GL_RGBA16F, w, h);
  l->composeSurface();
  return l;
}

void TerrainLighting::composeSurface() {
  glUseProgram(surface_program_.id());
  bindSunVisibility();
  glBindTextureUnit(KRAJINA_TEX_HEIGHT, height_texture_.id());
  glBindTextureUnit(KRAJINA_TEX_SKY_VISIBILITY, sky_visibility_texture_.id());
  glBindImageTexture(KRAJINA_IMAGE_OUT, surface_texture_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
  glDispatchCompute(GLuint((field_->width() + 7) / 8), GLuint((field_->height() + 7) / 8), 1);
  finishCompose();
  surface_sun_version_ = sun_compose_version_ = sun_visibility_version_;
  sun_compose_row_ = 0;
}

void TerrainLighting::stepSunCompose() {
  if (surface_sun_version_ == sun_visibility_version_) return;
  // Not while the sun moves: each new map would restart it, and the frame reads the map's own texture.
  if (sun_moved_ || (relighter_ && relighter_->busy())) {
    sun_compose_row_ = 0;
    return;
  }
  // A map that arrived since the bands before (polled while the sun stood still: the relighter finished a map
  // asked for earlier) starts the compose again, so no band of an older map is claimed for it.
  if (sun_compose_version_ != sun_visibility_version_) {
    sun_compose_version_ = sun_visibility_version_;
    sun_compose_row_ = 0;
  }
  const int w = field_->width(), h = field_->height();
  const int rows =
      std::min(h - sun_compose_row_, std::max(8, int(kSunComposeTexels / std::size_t(w)) / 8 * 8));
  glUseProgram(surface_sun_program_.id());
  bindSunVisibility();
  glUniform1i(1, sun_compose_row_);
  glBindImageTexture(KRAJINA_IMAGE_OUT, surface_texture_.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA16F);
  glDispatchCompute(GLuint((w + 7) / 8), GLuint((rows + 7) / 8), 1);
  finishCompose();
  sun_compose_row_ += rows;
  if (sun_compose_row_ >= h) {
    surface_sun_version_ = sun_compose_version_;
    sun_compose_row_ = 0;
  }
}

void TerrainLighting::bindSunVisibility() {
  // The sun visibility shown: an east–west sun's map is stored transposed, in its own texture on a
  // non-square field (updateSweep).
  const bool transposed = shadows_transposed_ && !sun_visibility_clear_;
  const bool own_texture = transposed && field_->width() != field_->height();
  glUniform1i(0, transposed ? 1 : 0);
  glBindTextureUnit(KRAJINA_TEX_SUN_VISIBILITY,
                    own_texture ? sun_visibility_t_texture_.id() : sun_visibility_texture_.id());
}

void TerrainLighting::finishCompose() {
  // Sampled by the terrain's passes, read back by tests (glGetTextureImage), and loaded and stored again by
  // the next band of the sun channel (imageLoad after imageStore).
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT |
                  GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
  // Leave nothing bound (the frame's passes bind what they read; RendererGLTest checks nothing is left).
  glBindTextureUnit(KRAJINA_TEX_HEIGHT, 0);
  glBindTextureUnit(KRAJINA_TEX_SKY_VISIBILITY, 0);
  glBindTextureUnit(KRAJINA_TEX_SUN_VISIBILITY, 0);
  glBindImageTexture(KRAJINA_IMAGE_OUT, 0, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
  glUseProgram(0);
}

TerrainLighting::~TerrainLighting() {
  if (retiring_.joinable()) retiring_.join();
}

double TerrainLighting::updateSweep(const glm::vec3& sun, bool wait) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool relight = !shadows_requested_ || sun != shadow_sun_;
  sun_moved_ = relight;
  // Made on the first frame that needs a sweep: its worker and maps cost nothing before (nor while a
  // streamed window's own map, stageField's, is for this sun).
  if (!relighter_ && !relight) return msSince(t0);
  if (!relighter_) {
    SunShadowParams params;
    params.threads =
        int(std::max(2u, std::thread::hardware_concurrency()) - 1);  // leave the render thread a core
    relighter_ = std::make_unique<SunRelighter>(*field_, params);
  }
  if (relight) {
    const SunAngles angles = anglesFromDirection(sun);
    relighter_->request(angles.azimuth_deg, angles.elevation_deg);
    shadow_sun_ = sun;
    shadows_requested_ = true;
  }
  // Always wait for the very first map, so no frame shows an unshadowed terrain at start.
  // A sun the sweep refuses (none for a unit direction) publishes no map: the last one stays.
  if (wait || !shadows_shown_) (void)relighter_->waitIdle();
  RelitSunVisibility map;
  if (relighter_->poll(map)) {
    const int w = field_->width(), h = field_->height();
    const Texture* target = &sun_visibility_texture_;
    if (map.transposed && w != h) {
      if (!sun_visibility_t_texture_)
        sun_visibility_t_texture_ = createTexture2D(GL_TEXTURE_2D, GL_R32F, h, w);
      target = &sun_visibility_t_texture_;
    }
    uploadSamples(*target, map.transposed ? h : w, map.transposed ? w : h, map.sunVisibility.data());
    sun_visibility_clear_ = false;
    shadows_transposed_ = map.transposed;
    shadows_shown_ = true;
    shown_transposed_ = map.transposed;
    given_sun_visibility_.reset();
    (map.transposed ? shown_raw_ : shown_sun_visibility_)
        .assign(map.sunVisibility.begin(), map.sunVisibility.end());
    ++sun_visibility_version_;  // read from its own texture until stepSunCompose has put it in the surface's
  }
  return msSince(t0);
}

TerrainLighting::Update TerrainLighting::update(const TerrainLightingFrame& f) {
  last_frame_ = f;
  Update result;
  LightingBlock u{};
  u.lightViewProj = glm::mat4(1.0f);
  u.shadowMode = int(f.shadows);
  u.ambientOcclusion = f.ambientOcclusion && ambient_occlusion_baked_ ? 1 : 0;
  if (f.shadows == TerrainShadows::Exact) {
    const auto t0 = std::chrono::steady_clock::now();
    (void)updateSweep(f.sunDirection, f.waitForShadows);
    stepSunCompose();
    result.cpu_ms = msSince(t0);
    u.sunVisibilityTransposed = shadows_transposed_ ? 1 : 0;
    u.sunInSurface = surface_sun_version_ == sun_visibility_version_ ? 1 : 0;
  } else if (f.shadows == TerrainShadows::Map) {
    if (!shadow_map_) {
      auto made = SunShadowMap::create(*field_);
      if (made) shadow_map_ = std::move(*made);
    }
    if (shadow_map_) {
      const auto t0 = std::chrono::steady_clock::now();
      Pass caster;
      addHeightInputs(caster);
      result.shadowMapRendered = shadow_map_->update(f.sunDirection, caster);
      if (result.shadowMapRendered) result.cpu_ms = msSince(t0);  // 0 when the sun did not move
      u.lightViewProj = shadow_map_->lightViewProj();
      // Normal offset 1.5 texels; depth bias one texel of ground width in depth units.
      u.shadowDepthBias = shadow_map_->texelWorld_m() / shadow_map_->depthRange_m();
      u.shadowNormalOffset_m = 1.5f * shadow_map_->texelWorld_m();
      u.shadowTexel = 1.0f / float(shadow_map_->size());
      u.casterStepX_m = shadow_map_->casterStep_m().x;
      u.casterStepZ_m = shadow_map_->casterStep_m().y;
    } else {
      u.shadowMode = KRAJINA_SHADOWS_OFF;  // no shadow map could be made: unshadowed rather than wrong
    }
  }
  // Off keeps the CPU map: switching back shows it at once and relights from there without waiting.
  glNamedBufferSubData(lighting_ubo_.id(), 0, sizeof(u), &u);
  result.shadowMode = u.shadowMode;
  result.sunTransposed = u.sunVisibilityTransposed != 0;
  result.sunInSurface = u.sunInSurface != 0;
  result.ambientOcclusion = u.ambientOcclusion != 0;
  return result;
}

Status TerrainLighting::replaceField(const Heightfield& field) {
  StagedUploads uploads;
  if (Status s = stageField(field, uploads); !s) return s;
  uploads.step(std::numeric_limits<std::size_t>::max());
  commitStagedField();
  return Ok{};
}

Status TerrainLighting::stageField(const Heightfield& field, StagedUploads& uploads,
                                   const StagedLighting& lit) {
  if (field.width() != field_->width() || field.height() != field_->height())
    return Error{fmt::format("terrain lighting: a {}×{} field cannot replace a {}×{} one", field.width(),
                             field.height(), field_->width(), field_->height())};
  if (ambient_occlusion_baked_ && !lit.skyVisibility)
    return Error{"terrain lighting: the sky visibility is baked for this field; a new field needs its own"};
  for (const auto* v : {lit.skyVisibility.get(), lit.sunVisibility.get()})
    if (v && v->size() != field.sampleCount())
      return Error{fmt::format("terrain lighting: {} visibility values for a field of {} samples", v->size(),
                               field.sampleCount())};
  reserveStaging();
  staged_field_ = &field;
  staged_lit_ = ambient_occlusion_baked_ ? lit : StagedLighting{nullptr, lit.sunVisibility, lit.sun};
  uploads.add({staged_height_texture_.id(), field.width(), field.height(), GL_RED, GL_FLOAT, 4,
               field.heights().data()});
  if (staged_lit_.skyVisibility)
    uploads.add({staged_sky_visibility_texture_.id(), field.width(), field.height(), GL_RED, GL_FLOAT, 4,
                 staged_lit_.skyVisibility->data()});
  if (staged_lit_.sunVisibility) {
    if (!staged_sun_visibility_texture_)
      staged_sun_visibility_texture_ = createTexture2D(GL_TEXTURE_2D, GL_R32F, field.width(), field.height());
    uploads.add({staged_sun_visibility_texture_.id(), field.width(), field.height(), GL_RED, GL_FLOAT, 4,
                 staged_lit_.sunVisibility->data()});
  }
  return Ok{};
}

void TerrainLighting::reserveStaging() {
  if (!staged_height_texture_)
    staged_height_texture_ = createTexture2D(GL_TEXTURE_2D, GL_R32F, field_->width(), field_->height());
  if (ambient_occlusion_baked_ && !staged_sky_visibility_texture_)
    staged_sky_visibility_texture_ =
        createTexture2D(GL_TEXTURE_2D, GL_R32F, field_->width(), field_->height());
}

void TerrainLighting::commitStagedField() {
  if (!staged_field_) return;
  const Heightfield& field = *staged_field_;
  staged_field_ = nullptr;
  field_ = &field;
  std::swap(height_texture_, staged_height_texture_);
  StagedLighting lit = std::move(staged_lit_);
  staged_lit_ = {};
  if (lit.skyVisibility) {
    std::swap(sky_visibility_texture_, staged_sky_visibility_texture_);
    sky_visibility_ = std::move(lit.skyVisibility);
  }
  TerrainBlock t{};
  t.spacing_m = field.spacing();
  t.widthSamples = float(field.width());
  t.heightSamples = float(field.height());
  t.minHeight_m = field.minHeight();
  t.maxHeight_m = field.maxHeight();
  glNamedBufferSubData(terrain_ubo_.id(), 0, sizeof(t), &t);
  if (retiring_.joinable()) retiring_.join();
  if (relighter_ && !relighter_->busy())  // idle: it no longer reads the old field, which may go now
    retiring_ = std::thread([r = std::move(relighter_)]() mutable { r.reset(); });
  relighter_.reset();  // busy: waits for its computation here, while the old field still lives
  shadow_map_.reset();
  shadows_requested_ = shadows_shown_ = false;
  shown_sun_visibility_.clear();
  shown_raw_.clear();
  given_sun_visibility_.reset();
  ++sun_visibility_version_;
  if (lit.sunVisibility) {  // the worker's sweep for lit.sun: shown as the relighter's map would be
    std::swap(sun_visibility_texture_, staged_sun_visibility_texture_);
    sun_visibility_clear_ = false;
    shadows_transposed_ = shown_transposed_ = false;
    shadows_requested_ = shadows_shown_ = true;
    shadow_sun_ = lit.sun;
    given_sun_visibility_ = std::move(lit.sunVisibility);  // held, not copied on the render thread
  } else if (!sun_visibility_clear_) {  // a streamed terrain without shadows never pays for the clear
    const float one = 1.0f;
    glClearTexImage(sun_visibility_texture_.id(), 0, GL_RED, GL_FLOAT, &one);
    sun_visibility_clear_ = true;
  }
  composeSurface();  // the new heights, and the sky and sun visibility that came with them
}

std::span<const float> TerrainLighting::skyVisibilitySamples() const {
  if (!sky_visibility_) return {};
  return *sky_visibility_;
}

std::span<const float> TerrainLighting::sunVisibilitySamples() {
  if (given_sun_visibility_) return *given_sun_visibility_;
  if (shown_transposed_ && untransposed_version_ != sun_visibility_version_) {
    // Stored width rows of height values (an east–west sun's sweep runs along columns): back to the field's.
    const int w = field_->width(), h = field_->height();
    shown_sun_visibility_.resize(shown_raw_.size());
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        shown_sun_visibility_[std::size_t(j) * std::size_t(w) + std::size_t(i)] =
            shown_raw_[std::size_t(i) * std::size_t(h) + std::size_t(j)];
    untransposed_version_ = sun_visibility_version_;
  }
  return shown_sun_visibility_;
}

void TerrainLighting::addHeightInputs(Pass& pass) const {
  pass.read(KRAJINA_TEX_HEIGHT, height_texture_.id())
      .read(KRAJINA_TEX_SURFACE, surface_texture_.id())
      .uniforms(KRAJINA_UBO_TERRAIN, terrain_ubo_.id());
}

void TerrainLighting::addInputs(Pass& pass) const {
  addHeightInputs(pass);
  pass.read(KRAJINA_TEX_SUN_VISIBILITY, sun_visibility_texture_.id())
      .read(KRAJINA_TEX_SUN_VISIBILITY_T,
            sun_visibility_t_texture_ ? sun_visibility_t_texture_.id() : sun_visibility_texture_.id())
      .uniforms(KRAJINA_UBO_LIGHTING, lighting_ubo_.id());
  // The shadow sampler must always have a depth texture with comparison bound (a sampler2DShadow over no
  // texture is undefined), so the map is bound whenever it exists, used or not.
  if (shadow_map_) pass.read(KRAJINA_TEX_SHADOW_MAP, shadow_map_->texture());
}

std::size_t TerrainLighting::gpuBytes() const {
  const std::size_t maps =
      ((sun_visibility_t_texture_ ? 4 : 3) + (staged_height_texture_ ? 1 : 0) +
       (staged_sky_visibility_texture_ ? 1 : 0) + (staged_sun_visibility_texture_ ? 1 : 0) +
       2 /* the surface texture's 8 bytes */) *
      field_->bytes();
  return maps + sizeof(TerrainBlock) + sizeof(LightingBlock) + (shadow_map_ ? shadow_map_->gpuBytes() : 0);
}

}  // namespace krajina::gl
