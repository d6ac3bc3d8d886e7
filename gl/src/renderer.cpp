#include "krajina/gl/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>

#include "bindings.h"
#include "frame_uniforms.h"
#include "krajina/core/shadow_height.h"
#include "krajina/core/sky_visibility.h"
#include "krajina/core/sun.h"
#include "krajina/gl/context.h"
#include "krajina/gl/pipeline.h"
#include "krajina/gl/shaders.h"

namespace krajina::gl {

Result<std::unique_ptr<Renderer>> Renderer::create(const Heightfield& field, const LodMethod& method,
                                                   const RendererOptions& options) {
  const StaticMesh* mesh = method.staticMesh();
  if (!mesh || mesh->positions.empty()) return Error{"renderer: the LOD method has no mesh to draw"};
  std::unique_ptr<Renderer> r(new Renderer());
  r->field_ = &field;
  r->kind_ = method.drawKind();
  r->draw_parameter_ = method.drawParameter();
  const char* vertex_shader = r->kind_ == DrawKind::GridInstances  ? "terrain_grid.vert"
                              : r->kind_ == DrawKind::GeoMipBlocks ? "terrain_geomip.vert"
                              : r->kind_ == DrawKind::Rings        ? "terrain_rings.vert"
                                                                   : "terrain_static.vert";
  auto terrain = buildProgram({vertex_shader, "terrain.frag"});
  if (!terrain) return terrain.error();
  r->terrain_program_ = std::move(*terrain);
  auto sky =
      Sky::create(options.atmosphere, options.skyDetail, options.skyRings, queryContextInfo().renderer);
  if (!sky) return sky.error();
  r->sky_ = std::move(*sky);

  const auto vbytes = GLsizeiptr(mesh->positions.size() * sizeof(glm::vec3));
  const auto ibytes = GLsizeiptr(mesh->indices.size() * sizeof(std::uint32_t));
  r->vertices_ = createBuffer(vbytes, mesh->positions.data(), 0);
  r->indices_ = createBuffer(ibytes, mesh->indices.data(), 0);
  r->frame_ubo_ = createBuffer(sizeof(FrameUniforms), nullptr, GL_DYNAMIC_STORAGE_BIT);
  r->terrain_vao_ = createVertexArray();
  const GLuint vao = r->terrain_vao_.id();
  glVertexArrayVertexBuffer(vao, 0, r->vertices_.id(), 0, sizeof(glm::vec3));
  glVertexArrayElementBuffer(vao, r->indices_.id());
  glEnableVertexArrayAttrib(vao, KRAJINA_ATTR_POSITION);
  glVertexArrayAttribFormat(vao, KRAJINA_ATTR_POSITION, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao, KRAJINA_ATTR_POSITION, 0);
  GLsizeiptr morph_bytes = 0;
  if (!mesh->morphDelta_m.empty()) {
    morph_bytes = GLsizeiptr(mesh->morphDelta_m.size() * sizeof(float));
    r->morph_deltas_ = createBuffer(morph_bytes, mesh->morphDelta_m.data(), 0);
    glVertexArrayVertexBuffer(vao, 1, r->morph_deltas_.id(), 0, sizeof(float));
    glEnableVertexArrayAttrib(vao, KRAJINA_ATTR_MORPH_DELTA);
    glVertexArrayAttribFormat(vao, KRAJINA_ATTR_MORPH_DELTA, 1, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(vao, KRAJINA_ATTR_MORPH_DELTA, 1);
  }
  // Binding 2: per-draw data, one record per indirect command (divisor 1, selected by baseInstance).
  for (GLuint attr : {GLuint(KRAJINA_ATTR_DRAW_A), GLuint(KRAJINA_ATTR_DRAW_B)}) {
    glEnableVertexArrayAttrib(vao, attr);
    glVertexArrayAttribFormat(vao, attr, 4, GL_FLOAT, GL_FALSE,
                              attr == KRAJINA_ATTR_DRAW_A ? 0 : GLuint(sizeof(glm::vec4)));
    glVertexArrayAttribBinding(vao, attr, 2);
  }
  glEnableVertexArrayAttrib(vao, KRAJINA_ATTR_DRAW_I);
  glVertexArrayAttribIFormat(vao, KRAJINA_ATTR_DRAW_I, 4, GL_UNSIGNED_INT, GLuint(2 * sizeof(glm::vec4)));
  glVertexArrayAttribBinding(vao, KRAJINA_ATTR_DRAW_I, 2);
  glVertexArrayBindingDivisor(vao, 2, 1);
  r->mesh_index_count_ = std::uint32_t(mesh->indices.size());

  // Per-sample maps: R32F, one texel per sample.
  const auto upload = [&](const Texture& t, const float* values) {
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(t.id(), 0, 0, 0, field.width(), field.height(), GL_RED, GL_FLOAT, values);
  };
  r->height_texture_ = createTexture2D(GL_TEXTURE_2D, GL_R32F, field.width(), field.height());
  upload(r->height_texture_, field.heights().data());
  const float one = 1.0f;
  r->sun_visibility_texture_ = createTexture2D(GL_TEXTURE_2D, GL_R32F, field.width(), field.height());
  glClearTexImage(r->sun_visibility_texture_.id(), 0, GL_RED, GL_FLOAT, &one);  // all lit until a map comes
  r->sky_visibility_texture_ = createTexture2D(GL_TEXTURE_2D, GL_R32F, field.width(), field.height());
  if (options.ambientOcclusion) {
    std::vector<float> sky_visibility(field.sampleCount());
    const int directions = std::max(field.width(), field.height()) <= 2049 ? 16 : 8;
    computeSkyVisibility(field, {directions, 0}, sky_visibility);
    upload(r->sky_visibility_texture_, sky_visibility.data());
  } else {
    glClearTexImage(r->sky_visibility_texture_.id(), 0, GL_RED, GL_FLOAT, &one);
  }
  r->gpu_bytes_ = std::size_t(vbytes + ibytes + morph_bytes) + 3 * field.bytes() + sizeof(FrameUniforms);

  for (auto& pair : r->queries_)
    for (auto& q : pair) q = createQuery(GL_TIME_ELAPSED);
  return r;
}

double Renderer::updateShadows(const glm::vec3& sun, bool wait) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!relighter_) {  // on the first frame with exact shadows: its worker and maps cost nothing before
    SunShadowParams relight;
    relight.threads =
        int(std::max(2u, std::thread::hardware_concurrency()) - 1);  // leave the render thread a core
    relighter_ = std::make_unique<SunRelighter>(*field_, relight);
  }
  if (!shadows_requested_ || sun != shadow_sun_) {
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
    GLuint target = sun_visibility_texture_.id();
    if (map.transposed && w != h) {
      if (!sun_visibility_t_texture_)
        sun_visibility_t_texture_ = createTexture2D(GL_TEXTURE_2D, GL_R32F, h, w);
      target = sun_visibility_t_texture_.id();
    }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(target, 0, 0, 0, map.transposed ? h : w, map.transposed ? w : h, GL_RED, GL_FLOAT,
                        map.sunVisibility.data());
    shadows_transposed_ = map.transposed;
    shadows_shown_ = true;
  }
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

GpuTimings Renderer::render(const FrameSettings& s, const DrawList& list, bool wait_for_timings) {
  double shadow_ms = 0.0;
  const bool use_map = s.terrainShadows == TerrainShadows::Map;
  if (use_map) {
    // The CPU map is not read; the depth pass runs below, once the frame's uniforms are bound.
  } else if (s.terrainShadows == TerrainShadows::Exact) {
    shadow_ms = updateShadows(s.sunDirection, s.waitForShadows);
  }
  // Off is the shader's choice (shadowParams.x = 2): the CPU map stays, so switching back shows it at once
  // and relights from there without waiting.
  const float aspect = float(s.width_px) / float(std::max(1, s.height_px));

  FrameUniforms u{};
  u.viewProjRel = s.camera.viewProjectionRelative(aspect);
  u.invViewProjRel = glm::inverse(u.viewProjRel);
  u.cameraPos = glm::vec4(glm::vec3(s.camera.position_m), 1.0f);
  const float mean_height = 0.5f * (field_->minHeight() + field_->maxHeight());
  // Fog thins with height over a scale of half the terrain's relief (at least 100 m, so a flat terrain's
  // fog does not vanish a metre above it).
  const float relief = std::max(field_->maxHeight() - field_->minHeight(), 200.0f);
  u.fogParams = glm::vec4(float(s.fogDensity_per_m), 2.0f / relief, mean_height, 0.0f);
  u.terrainParams =
      glm::vec4(field_->spacing(), float(field_->width()), float(field_->height()), field_->minHeight());
  u.terrainParams2 =
      glm::vec4(field_->maxHeight(), s.colorByLevel ? 1.0f : 0.0f, s.ambientOcclusion ? 1.0f : 0.0f,
                shadows_transposed_ && !use_map ? 1.0f : 0.0f);
  if (s.terrainShadows == TerrainShadows::Off) u.shadowParams.x = 2.0f;
  u.viewport =
      glm::vec4(float(s.width_px), float(s.height_px), 1.0f / float(s.width_px), 1.0f / float(s.height_px));
  if (use_map) {
    if (!shadow_map_) {
      auto made = SunShadowMap::create(*field_);
      if (made) shadow_map_ = std::move(*made);
    }
    if (shadow_map_) {
      glNamedBufferSubData(frame_ubo_.id(), 0, sizeof(u), &u);  // the caster reads the terrain parameters
      glBindBufferBase(GL_UNIFORM_BUFFER, KRAJINA_UBO_FRAME, frame_ubo_.id());
      glBindTextureUnit(KRAJINA_TEX_HEIGHT, height_texture_.id());
      const auto t0 = std::chrono::steady_clock::now();
      if (shadow_map_->update(s.sunDirection))
        shadow_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      u.lightViewProj = shadow_map_->lightViewProj();
      // Normal offset 1.5 texels; depth bias one texel of ground width in depth units.
      u.shadowParams = glm::vec4(1.0f, shadow_map_->texelWorld_m() / shadow_map_->depthRange_m(),
                                 1.5f * shadow_map_->texelWorld_m(), 1.0f / float(shadow_map_->size()));
      u.shadowParams2 = glm::vec4(shadow_map_->casterStep_m(), 0.0f, 0.0f);
    }
  }
  glNamedBufferSubData(frame_ubo_.id(), 0, sizeof(u), &u);
  glBindBufferBase(GL_UNIFORM_BUFFER, KRAJINA_UBO_FRAME, frame_ubo_.id());

  // The sky first: its uniforms, LUTs and aerial volume feed the terrain's lighting and fog.
  SkyFrame sky_frame;
  sky_frame.sunDirection = s.sunDirection;
  sky_frame.sunColor = s.sunColor;
  sky_frame.viewerAltitude_m = s.camera.position_m.y;
  sky_frame.invViewProjRel = u.invViewProjRel;
  // Deep enough for the farthest corner of the terrain, in whole kilometres so small moves keep it.
  double farthest = 0.0;
  const double extent_x = double(field_->width() - 1) * field_->spacing();
  const double extent_z = double(field_->height() - 1) * field_->spacing();
  for (double cx : {0.0, extent_x})
    for (double cz : {0.0, extent_z})
      farthest = std::max(farthest, std::hypot(cx - s.camera.position_m.x, cz - s.camera.position_m.z));
  sky_frame.aerialDepth_m = std::max(2000.0, std::ceil(farthest / 1000.0) * 1000.0);
  sky_->update(s.sky, sky_frame);

  // Collect the previous use of this ring slot before reusing its queries.
  const int slot = frame_index_ % kQueryRing;
  auto collect = [&](int k, bool wait) {
    if (!query_pending_[k]) return;
    GLint available = 0;
    glGetQueryObjectiv(queries_[k][1].id(), GL_QUERY_RESULT_AVAILABLE, &available);
    if (!available && !wait) return;
    GLuint64 terrain_ns = 0, sky_ns = 0;
    glGetQueryObjectui64v(queries_[k][0].id(), GL_QUERY_RESULT, &terrain_ns);
    glGetQueryObjectui64v(queries_[k][1].id(), GL_QUERY_RESULT, &sky_ns);
    last_timings_ = {double(terrain_ns) * 1e-6, double(sky_ns) * 1e-6, true};
    query_pending_[k] = false;
  };
  for (int k = 1; k < kQueryRing; ++k) collect((slot + k) % kQueryRing, false);
  collect(slot, true);

  glDepthMask(GL_TRUE);
  glClearDepthf(0.0f);  // reversed-Z: 0 is infinitely far
  glClearColor(s.clearColor.x, s.clearColor.y, s.clearColor.z, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  glBeginQuery(GL_TIME_ELAPSED, queries_[slot][0].id());
  PipelineState terrain_state;
  terrain_state.wireframe = s.wireframe;
  applyPipeline(terrain_state);
  glUseProgram(terrain_program_.id());
  glBindTextureUnit(KRAJINA_TEX_HEIGHT, height_texture_.id());
  glBindTextureUnit(KRAJINA_TEX_SUN_VISIBILITY, sun_visibility_texture_.id());
  glBindTextureUnit(KRAJINA_TEX_SUN_VISIBILITY_T, sun_visibility_t_texture_ ? sun_visibility_t_texture_.id()
                                                                            : sun_visibility_texture_.id());
  glBindTextureUnit(KRAJINA_TEX_SKY_VISIBILITY, sky_visibility_texture_.id());
  if (shadow_map_) glBindTextureUnit(KRAJINA_TEX_SHADOW_MAP, shadow_map_->texture());
  glBindVertexArray(terrain_vao_.id());
  if (const GLsizei draws = buildDraws(list); draws > 0) {
    glBindBuffer(GL_DRAW_INDIRECT_BUFFER, commands_.id());
    glMultiDrawElementsIndirect(GL_TRIANGLES, GL_UNSIGNED_INT, nullptr, draws, 0);
    glBindBuffer(GL_DRAW_INDIRECT_BUFFER, 0);
  }
  glEndQuery(GL_TIME_ELAPSED);

  // The sky only where no terrain was drawn: its triangle sits at depth 0, the cleared value.
  glBeginQuery(GL_TIME_ELAPSED, queries_[slot][1].id());
  if (s.drawSky) sky_->draw();
  glEndQuery(GL_TIME_ELAPSED);
  query_pending_[slot] = true;
  ++frame_index_;

  glBindVertexArray(0);
  glUseProgram(0);
  if (wait_for_timings) collect(slot, true);
  GpuTimings t = last_timings_;
  t.shadowUpdate_ms = shadow_ms;
  return t;
}

GLsizei Renderer::buildDraws(const DrawList& list) {
  command_list_.clear();
  draw_list_.clear();
  auto add = [&](GLuint first, GLuint count, GLint base_vertex, const DrawData& data) {
    command_list_.push_back({count, 1, first, base_vertex, GLuint(draw_list_.size())});
    draw_list_.push_back(data);
  };
  if (kind_ == DrawKind::StaticRanges || kind_ == DrawKind::Rings) {
    for (const DrawRange& r : list.ranges)
      add(r.firstIndex, r.indexCount, r.baseVertex,
          {glm::vec4(r.morph, float(r.level), 0, 0), glm::vec4(0), glm::uvec4(0)});
  } else if (kind_ == DrawKind::GeoMipBlocks) {
    for (const DrawRange& r : list.ranges)
      add(r.firstIndex, r.indexCount, r.baseVertex,
          {glm::vec4(r.morph, 0, 0, 0), glm::vec4(0),
           glm::uvec4(std::uint32_t(r.baseVertex), r.level, draw_parameter_, 0)});
  } else {
    // The grid's indices are four equal quadrant runs (NW, NE, SW, SE): a whole node is one draw, a partial
    // node one draw per quadrant it keeps.
    const GLuint quarter = mesh_index_count_ / 4;
    const float n = std::sqrt(float(mesh_index_count_ / 6));
    for (const GridInstance& g : list.instances) {
      const DrawData data{glm::vec4(g.origin_m.x, g.origin_m.y, g.size_m, float(g.level)),
                          glm::vec4(g.morphStart_m, g.morphEnd_m, n, 0.0f), glm::uvec4(0)};
      if ((g.quadrantMask & 0xF) == 0xF) {
        add(0, mesh_index_count_, 0, data);
        continue;
      }
      for (GLuint q = 0; q < 4; ++q)
        if (g.quadrantMask & (1u << q)) add(q * quarter, quarter, 0, data);
    }
  }
  if (command_list_.empty()) return 0;
  // Grow the two dynamic buffers geometrically; they are rewritten whole each frame.
  auto upload = [](Buffer& buffer, std::size_t& capacity, const void* data, std::size_t bytes) {
    if (bytes > capacity) {
      capacity = std::max(bytes, capacity * 2);
      buffer = createBuffer(GLsizeiptr(capacity), nullptr, GL_DYNAMIC_STORAGE_BIT);
    }
    glNamedBufferSubData(buffer.id(), 0, GLsizeiptr(bytes), data);
  };
  upload(commands_, commands_capacity_, command_list_.data(), command_list_.size() * sizeof(DrawCommand));
  upload(draw_data_, draw_data_capacity_, draw_list_.data(), draw_list_.size() * sizeof(DrawData));
  glVertexArrayVertexBuffer(terrain_vao_.id(), 2, draw_data_.id(), 0, sizeof(DrawData));
  if (kind_ == DrawKind::Rings) {
    // The per-level table the ring vertex shader looks its level up in (instances are not draws here).
    ring_level_list_.clear();
    for (const GridInstance& g : list.instances) {
      ring_level_list_.emplace_back(g.origin_m.x, g.origin_m.y, g.size_m, 0.0f);
      ring_level_list_.emplace_back(g.morphStart_m, g.morphEnd_m, 0.0f, 0.0f);
    }
    upload(ring_levels_, ring_levels_capacity_, ring_level_list_.data(),
           ring_level_list_.size() * sizeof(glm::vec4));
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, KRAJINA_SSBO_RING_LEVELS, ring_levels_.id());
  }
  return GLsizei(command_list_.size());
}

}  // namespace krajina::gl
