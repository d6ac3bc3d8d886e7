#include "krajina/gl/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>

#include <glm/matrix.hpp>

#include "bindings.h"
#include "krajina/gl/context.h"
#include "krajina/gl/far_field.h"
#include "krajina/gl/pipeline.h"
#include "krajina/gl/shaders.h"
#include "krajina/gl/splat_cache.h"  // Renderer::updateSplatCache is defined there
#include "terrain_drawer.h"
#include "terrain_staging.h"
#include "uniform_blocks.h"

namespace krajina::gl {
namespace {

double aerialScale(const FrameSettings& s) {
  return std::isfinite(s.aerialDistanceScale) ? std::clamp(s.aerialDistanceScale, 1e-3, 1.0) : 1.0;
}

// The sky and the aerial volume's per-frame view: deep enough for the farthest corner of the terrain, in
// whole kilometres so small moves keep it.
SkyFrame skyFrame(const FrameSettings& s, const Heightfield& field, const glm::mat4& inv_view_proj,
                  const FarFieldTerrain* far_field) {
  SkyFrame f;
  f.sunDirection = s.sunDirection;
  f.sunColor = s.sunColor;
  f.viewerAltitude_m = s.camera.position_m.y;
  f.invViewProjRel = inv_view_proj;
  double farthest = 0.0;
  const double extent_x = double(field.width() - 1) * field.spacing();
  const double extent_z = double(field.height() - 1) * field.spacing();
  for (double cx : {0.0, extent_x})
    for (double cz : {0.0, extent_z})
      farthest = std::max(farthest, std::hypot(cx - s.camera.position_m.x, cz - s.camera.position_m.z));
  if (far_field != nullptr && far_field->draws() > 0)
    farthest = std::max(farthest, far_field->farthestCorner_m(glm::vec3(s.camera.position_m)));
  // In the atmosphere's own (scaled) distances: the volume covers the farthest corner after the scale.
  f.aerialDepth_m = std::max(2000.0, std::ceil(farthest * aerialScale(s) / 1000.0) * 1000.0);
  return f;
}

}  // namespace

Renderer::~Renderer() = default;

Result<std::unique_ptr<Renderer>> Renderer::create(const Heightfield& field, const LodMethod& method,
                                                   const RendererOptions& options) {
  std::unique_ptr<Renderer> r(new Renderer());
  r->holes_ = options.materials.holes != nullptr;
  auto drawer = createTerrainDrawer(method, r->holes_);
  if (!drawer) return drawer.error();
  r->drawer_ = std::move(*drawer);
  auto lighting = TerrainLighting::create(field, options.ambientOcclusion, options.cache, options.terrain,
                                          options.ambientOcclusion ? options.skyVisibility : nullptr);
  if (!lighting) return lighting.error();
  r->lighting_ = std::move(*lighting);
  auto materials = TerrainMaterials::create(field, r->lighting_->skyVisibilitySamples(), options.materials);
  if (!materials) return materials.error();
  r->materials_ = std::move(*materials);
  r->splat_cache_params_ = options.splatCache;
  auto sky =
      Sky::create(options.atmosphere, options.skyDetail, options.skyRings, queryContextInfo().renderer);
  if (!sky) return sky.error();
  r->sky_ = std::move(*sky);
  auto resolve = buildProgram({"sky.vert", "resolve.frag"});
  if (!resolve) return resolve.error();
  r->resolve_program_ = std::move(*resolve);
  constexpr std::string_view kSameSize[] = {"KRAJINA_RESOLVE_SAME_SIZE"};
  auto resolve_same = buildProgram({"sky.vert", "resolve.frag"}, kSameSize);
  if (!resolve_same) return resolve_same.error();
  r->resolve_same_size_program_ = std::move(*resolve_same);
  auto sea = SeaSurface::create(r->holes_);
  if (!sea) return sea.error();
  r->sea_ = std::move(*sea);
  r->frame_ubo_ = createBuffer(sizeof(FrameBlock), nullptr, GL_DYNAMIC_STORAGE_BIT);
  r->empty_vao_ = createVertexArray();
  for (auto& ring : r->queries_)
    for (auto& q : ring) q = createQuery(GL_TIME_ELAPSED);
  return r;
}

Status Renderer::setLodMethod(const LodMethod& method) {
  auto drawer = createTerrainDrawer(method, holes_);
  if (!drawer) return drawer.error();
  drawer_ = std::move(*drawer);
  return Ok{};
}

Status Renderer::replaceTerrain(const Heightfield& field, SplatMap splat, MapTexels colour,
                                glm::dvec2 world_origin_m) {
  if (holes_) return Error{"renderer: a terrain with holes is replaced with its mask (stageTerrain)"};
  if (Status s = stageTerrain(field, std::move(splat), std::move(colour), world_origin_m); !s) return s;
  uploadStaged(std::numeric_limits<std::size_t>::max());
  return Ok{};
}

Status Renderer::stageTerrain(const Heightfield& field, SplatMap splat, MapTexels colour,
                              glm::dvec2 world_origin_m, std::vector<std::uint8_t> holes,
                              std::vector<std::vector<std::uint32_t>> colour_levels,
                              const StagedLighting& lit) {
  if (!staged_) staged_ = std::make_unique<TerrainStaging>();
  return staged_->stage(*lighting_, *materials_, field, std::move(splat), std::move(colour), world_origin_m,
                        std::move(holes), std::move(colour_levels), lit);
}

bool Renderer::uploadStaged(std::size_t budget_bytes) {
  const bool committed = staged_ && staged_->upload(*lighting_, *materials_, budget_bytes);
  if (committed && splat_cache_) splat_cache_->invalidate();  // another field under the cache
  return committed;
}

void Renderer::reserveStaging() {
  TerrainStaging::reserve(*lighting_, *materials_);
}

bool Renderer::staging() const {
  return staged_ && staged_->staging();
}

std::size_t Renderer::stagedBytesLeft() const {
  return staged_ ? staged_->bytesLeft() : 0;
}

namespace {

double processCpuMs() {
  return double(std::clock()) * 1000.0 / double(CLOCKS_PER_SEC);
}

}  // namespace

void Renderer::timeStep(std::string_view name) {
  if (!time_passes_) return;
  glFinish();
  const auto now = std::chrono::steady_clock::now();
  const double cpu = processCpuMs();
  if (!name.empty())
    last_pass_times_.push_back(
        {name, std::chrono::duration<double, std::milli>(now - step_wall0_).count(), cpu - step_cpu0_});
  step_wall0_ = now;
  step_cpu0_ = cpu;
}

void Renderer::run(const Pass& pass) {
  runPass(pass);
  last_passes_.push_back(pass.name);
  timeStep(pass.name);
}

void Renderer::collectTimings(int k, bool wait) {
  if (!query_pending_[k]) return;
  GLint available = 0;
  glGetQueryObjectiv(queries_[k][kTimed - 1].id(), GL_QUERY_RESULT_AVAILABLE, &available);
  if (!available && !wait) return;
  std::array<GLuint64, kTimed> ns{};
  for (int q = 0; q < kTimed; ++q) glGetQueryObjectui64v(queries_[k][q].id(), GL_QUERY_RESULT, &ns[q]);
  last_timings_ = {double(ns[0]) * 1e-6, double(ns[1]) * 1e-6, double(ns[2]) * 1e-6, true};
  query_pending_[k] = false;
}

GpuTimings Renderer::render(const FrameSettings& s, const DrawList& list, bool wait_for_timings) {
  GLint output_fbo = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &output_fbo);
  const PassTarget output{GLuint(output_fbo), s.width_px, s.height_px};
  const double scale = std::clamp(s.renderScale, 0.05, 1.0);
  const int w = std::max(1, int(std::lround(s.width_px * scale))),
            h = std::max(1, int(std::lround(s.height_px * scale)));
  hdr_.ensureSize(w, h);
  last_passes_.clear();
  last_pass_times_.clear();
  time_passes_ = s.timePasses;
  timeStep({});  // the start
  const Heightfield& field = lighting_->field();

  // What the passes read: the terrain's light (and the shadow map's pass), the sky's LUTs, the frame block.
  TerrainLightingFrame light;
  light.sunDirection = s.sunDirection;
  light.shadows = s.terrainShadows;
  light.waitForShadows = s.waitForShadows;
  light.ambientOcclusion = s.ambientOcclusion;
  const TerrainLighting::Update shadows = lighting_->update(light);
  if (shadows.shadowMapRendered) last_passes_.push_back("sun shadow map");
  TerrainMaterialsFrame look;
  look.mode = s.materials;
  look.lighting = s.lighting;
  look.sunDirection = s.sunDirection;
  if (s.lighting == TerrainLightingModel::LightMap && s.terrainShadows == TerrainShadows::Exact) {
    look.sunVisibility = lighting_->sunVisibilitySamples();
    look.sunVisibilityVersion = lighting_->sunVisibilityVersion();
  }
  materials_->update(look);
  const bool cache = s.materials == MaterialMode::Splat && s.splatCache && updateSplatCache(s, h);

  const float aspect = float(s.width_px) / float(std::max(1, s.height_px));
  FrameBlock u{};
  u.viewProjRel = s.camera.viewProjectionRelative(aspect);
  u.invViewProjRel = glm::inverse(u.viewProjRel);
  sky_->update(s.sky, skyFrame(s, field, u.invViewProjRel, far_field_));
  u.cameraPos = glm::vec4(glm::vec3(s.camera.position_m), 1.0f);
  u.viewport = glm::vec4(float(w), float(h), 1.0f / float(w), 1.0f / float(h));
  u.exposure = float(sky_->exposure());
  // The fog thins with height over half the terrain's relief (at least 100 m, so a flat terrain's fog does
  // not vanish a metre above it), from the terrain's mean height.
  u.fogDensity = float(s.fogDensity_per_m);
  u.fogFalloff = 2.0f / std::max(field.maxHeight() - field.minHeight(), 200.0f);
  u.fogHeight_m = 0.5f * (field.minHeight() + field.maxHeight());
  u.aerialPerspective = sky_->aerialPerspective() ? 1 : 0;
  // The volume's depth in world kilometres: a surface at world distance d reads the slice of the atmosphere
  // at d · scale (atmosphere_apply.glsl divides by this).
  u.aerialDepth_km = float(sky_->aerialDepth_km() / aerialScale(s));
  glNamedBufferSubData(frame_ubo_.id(), 0, sizeof(u), &u);
  // The draws wholly beyond the materials' far field are drawn apart with its cheaper block (splat).
  DrawSplit split;
  if (s.splitFarField) split.distance_m = materials_->farFieldFrom_m();
  split.terrainExtent_m = glm::vec2(field.extentX(), field.extentZ());
  split.minHeight_m = field.minHeight();
  split.maxHeight_m = field.maxHeight();
  split.spacing_m = field.spacing();
  if (s.splitFarField && s.splitFlatField && !cache) {  // the cache's program reads no plane
    split.slopes = materials_->slopeBounds();
    split.flatNormalY = materials_->flatNormalY();
  }
  const int slot = frame_index_ % kQueryRing;
  for (int k = 1; k < kQueryRing; ++k) collectTimings((slot + k) % kQueryRing, false);
  collectTimings(slot, true);  // before its queries are reused
  timeStep("prepare");
  drawer_->prepare(list, glm::vec3(s.camera.position_m), split);
  timeStep("terrain drawer");  // the list's packing and upload (drawer_*.cpp)

  // The terrain: the near draws first (those flat by the slope bounds first, with splat's program without the
  // side plane), then the far field's; only the depth test orders them. The first pass clears.
  // Each terrain pass draws with the program variant of its shading (terrain_shading.h): what the blocks
  // say this frame, fixed at compile time.
  TerrainShading shading;
  shading.materials = s.materials;
  shading.lighting = s.lighting;
  shading.shadowMode = shadows.shadowMode;
  shading.sunTransposed = shadows.sunTransposed;
  shading.sunInSurface = shadows.sunInSurface;
  shading.ambientOcclusion = shadows.ambientOcclusion;
  shading.sky = s.sky.model;
  shading.aerialPerspective = sky_->aerialPerspective();
  shading.fog = u.fogDensity > 0.0f;
  using DrawSet = TerrainDrawer::DrawSet;
  const bool far_pass = drawer_->farDraws() > 0;
  const bool flat_pass = drawer_->flatDraws() > 0;
  auto terrain_pass = [&](DrawSet set, bool first) {
    Pass terrain;
    terrain.name = set == DrawSet::Far        ? "terrain far field"
                   : set == DrawSet::NearFlat ? "terrain top plane"
                                              : "terrain";
    terrain.target = hdr_.target();
    terrain.state.wireframe = s.wireframe;
    if (first) {
      terrain.clearColor = glm::vec4(s.clearColor, 1.0f);
      terrain.clearDepth = 0.0f;  // reversed-Z: infinitely far
    }
    TerrainShading pass_shading = shading;
    if (set == DrawSet::Far) pass_shading.materials = MaterialMode::Texture;  // the far field's block
    pass_shading.topOnly = set == DrawSet::NearFlat;
    pass_shading.splatCache = cache && set != DrawSet::Far;
    terrain.program = s.genericTerrainProgram ? drawer_->program() : drawer_->program(pass_shading);
    terrain.uniforms(KRAJINA_UBO_FRAME, frame_ubo_.id());
    lighting_->addInputs(terrain);
    if (set == DrawSet::Far)
      materials_->addFarFieldInputs(terrain);
    else
      materials_->addInputs(terrain);
    if (pass_shading.splatCache) splat_cache_->addInputs(terrain);
    sky_->addSurfaceInputs(terrain);
    drawer_->addInputs(terrain);
    terrain.draw = [this, set] {
      drawer_->draw(set);
    };
    return terrain;
  };
  glBeginQuery(GL_TIME_ELAPSED, queries_[slot][0].id());
  // The sea, timed with the terrain, first: the depth test then keeps the terrain only where it rises above
  // the water (or, seen from below the surface, lies between), the same picture as the sea drawn after the
  // terrain, but the sea floor under the water is not shaded only to be covered (its colour is not seen:
  // sea.frag tints by the floor's depth alone).
  const bool sea = s.seaLevel_m && std::isfinite(*s.seaLevel_m) && double(field.minHeight()) < *s.seaLevel_m;
  if (sea) {
    Pass water =
        sea_->pass(hdr_.target(), frame_ubo_.id(), *lighting_, *sky_, field, float(*s.seaLevel_m),
                   s.wireframe, materials_->holesTexture(), s.genericTerrainProgram ? nullptr : &shading);
    water.clearColor = glm::vec4(s.clearColor, 1.0f);
    water.clearDepth = 0.0f;  // reversed-Z: infinitely far
    run(water);
  }
  if (flat_pass) {  // the flat ground is often the nearest (under the camera): first, for early depth
    run(terrain_pass(DrawSet::NearFlat, !sea));
    run(terrain_pass(DrawSet::NearSteep, false));
  } else {
    run(terrain_pass(far_pass ? DrawSet::Near : DrawSet::All, !sea));
  }
  if (far_pass) run(terrain_pass(DrawSet::Far, false));
  if (far_field_ && far_field_->draws() > 0)
    run(far_field_->pass(hdr_.target(), u, shading, light, s.lighting, s.wireframe, *sky_));
  glEndQuery(GL_TIME_ELAPSED);

  glBeginQuery(GL_TIME_ELAPSED, queries_[slot][1].id());
  if (s.drawSky) {
    run(sky_->skyPass(hdr_.target(), frame_ubo_.id()));
    if (auto sun = sky_->sunPass(hdr_.target(), frame_ubo_.id())) run(*sun);
  }
  glEndQuery(GL_TIME_ELAPSED);

  // (Vegetation, clouds and transparent surfaces go here, into the HDR frame.)

  if (s.colorByLevel) {
    // The debug overlay: the LOD levels' hues over the lit terrain, at the terrain's own depth.
    Pass overlay;
    overlay.name = "debug overlay";
    overlay.target = hdr_.target();
    overlay.state.depthFunc = GL_GEQUAL;
    overlay.state.depthWrite = false;
    overlay.state.blend = Blend::Over;
    overlay.state.wireframe = s.wireframe;
    overlay.program = drawer_->overlayProgram();
    overlay.uniforms(KRAJINA_UBO_FRAME, frame_ubo_.id());
    lighting_->addHeightInputs(overlay);
    materials_->addInputs(overlay);
    drawer_->addInputs(overlay);
    overlay.draw = [this] {
      drawer_->draw();
    };
    run(overlay);
  }

  Pass resolve;
  resolve.name = "resolve";
  resolve.target = output;
  resolve.state = PipelineState::fullScreen();
  resolve.program =
      w == output.width && h == output.height ? resolve_same_size_program_.id() : resolve_program_.id();
  resolve.uniforms(KRAJINA_UBO_FRAME, frame_ubo_.id()).read(KRAJINA_TEX_HDR_COLOR, hdr_.color());
  resolve.draw = [this, &output] {
    glUniform2f(0, float(output.width), float(output.height));
    glBindVertexArray(empty_vao_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
  };
  glBeginQuery(GL_TIME_ELAPSED, queries_[slot][2].id());
  run(resolve);
  glEndQuery(GL_TIME_ELAPSED);
  query_pending_[slot] = true;
  ++frame_index_;

  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, output.framebuffer);
  if (wait_for_timings) collectTimings(slot, true);
  GpuTimings t = last_timings_;
  t.shadowUpdate_ms = shadows.cpu_ms;
  return t;
}

std::size_t Renderer::terrainVariants() const {
  return drawer_->variantsBuilt();
}

const std::string& Renderer::terrainVariantError() const {
  return drawer_->variantError();
}

std::size_t Renderer::gpuBytes() const {
  return drawer_->gpuBytes() + lighting_->gpuBytes() + materials_->gpuBytes() + sky_->gpuBytes() +
         hdr_.gpuBytes() + sizeof(FrameBlock) + (far_field_ ? far_field_->gpuBytes() : 0) +
         (splat_cache_ ? splat_cache_->gpuBytes() : 0);
}

}  // namespace krajina::gl
