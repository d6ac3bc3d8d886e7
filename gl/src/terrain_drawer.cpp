#include "terrain_drawer.h"

#include <algorithm>
#include <array>

#include <fmt/format.h>
#include <glm/vec3.hpp>

#include "bindings.h"
#include "krajina/core/cdlod.h"
#include "krajina/gl/context.h"
#include "krajina/gl/shaders.h"

namespace krajina::gl {

TerrainDrawer::TerrainDrawer(DrawKind kind, Program program, const StaticMesh* mesh)
    : kind_(kind), program_(std::move(program)), flush_chunks_(queryContextInfo().software ? 4 : 1) {
  const StaticMesh none;
  const StaticMesh& m = mesh ? *mesh : none;
  const auto vbytes = GLsizeiptr(m.positions.size() * sizeof(glm::vec3));
  const auto ibytes = GLsizeiptr(m.indices.size() * sizeof(std::uint32_t));
  vao_ = createVertexArray();
  const GLuint vao = vao_.id();
  if (mesh) {
    vertices_ = createBuffer(vbytes, m.positions.data(), 0);
    indices_ = createBuffer(ibytes, m.indices.data(), 0);
    glVertexArrayVertexBuffer(vao, 0, vertices_.id(), 0, sizeof(glm::vec3));
    glVertexArrayElementBuffer(vao, indices_.id());
  }
  glEnableVertexArrayAttrib(vao, KRAJINA_ATTR_POSITION);
  glVertexArrayAttribFormat(vao, KRAJINA_ATTR_POSITION, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao, KRAJINA_ATTR_POSITION, 0);
  GLsizeiptr morph_bytes = 0;
  if (!m.morphDelta_m.empty()) {
    morph_bytes = GLsizeiptr(m.morphDelta_m.size() * sizeof(float));
    morph_deltas_ = createBuffer(morph_bytes, m.morphDelta_m.data(), 0);
    glVertexArrayVertexBuffer(vao, 1, morph_deltas_.id(), 0, sizeof(float));
    glEnableVertexArrayAttrib(vao, KRAJINA_ATTR_MORPH_DELTA);
    glVertexArrayAttribFormat(vao, KRAJINA_ATTR_MORPH_DELTA, 1, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(vao, KRAJINA_ATTR_MORPH_DELTA, 1);
  }
  // Binding 2: the per-draw record, divisor 1, selected by each command's baseInstance.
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
  mesh_index_count_ = std::uint32_t(m.indices.size());
  mesh_bytes_ = std::size_t(vbytes + ibytes + morph_bytes);
}

void TerrainDrawer::replaceMesh(const StaticMesh& m) {
  const auto vbytes = GLsizeiptr(std::max<std::size_t>(m.positions.size(), 1) * sizeof(glm::vec3));
  const auto ibytes = GLsizeiptr(std::max<std::size_t>(m.indices.size(), 1) * sizeof(std::uint32_t));
  vertices_ = createBuffer(vbytes, m.positions.empty() ? nullptr : m.positions.data(), 0);
  indices_ = createBuffer(ibytes, m.indices.empty() ? nullptr : m.indices.data(), 0);
  glVertexArrayVertexBuffer(vao_.id(), 0, vertices_.id(), 0, sizeof(glm::vec3));
  glVertexArrayElementBuffer(vao_.id(), indices_.id());
  mesh_bytes_ = std::size_t(vbytes + ibytes) + m.morphDelta_m.size() * sizeof(float);
  mesh_index_count_ = std::uint32_t(m.indices.size());
}

void TerrainDrawer::upload(Buffer& buffer, std::size_t& capacity, const void* data, std::size_t bytes) {
  if (bytes > capacity) {
    capacity = std::max(bytes, capacity * 2);
    buffer = createBuffer(GLsizeiptr(capacity), nullptr, GL_DYNAMIC_STORAGE_BIT);
  }
  glNamedBufferSubData(buffer.id(), 0, GLsizeiptr(bytes), data);
}

void TerrainDrawer::prepare(const DrawList& list, const glm::vec3& eye, const DrawSplit& split) {
  eye_ = eye;
  extent_ = split.terrainExtent_m;
  heights_ = {split.minHeight_m, split.maxHeight_m};
  spacing_m_ = split.spacing_m;
  split_m_ = split.distance_m;
  slopes_ = split.slopes;
  flat_normal_y_ = split.flatNormalY;
  const float split_m = split_m_;
  commands_.clear();
  records_.clear();
  draw_footprints_.clear();
  pack(list);
  draw_count_ = near_count_ = steep_count_ = GLsizei(commands_.size());
  if (commands_.empty()) return;
  if (std::isfinite(split_m)) {
    // A stable partition: NearSteep, NearFlat, Far, each still nearest first.
    flat_commands_.clear();
    far_commands_.clear();
    std::size_t steep = 0;
    for (std::size_t k = 0; k < commands_.size(); ++k) {
      if (draw_footprints_[k].nearest_m >= split_m)
        far_commands_.push_back(commands_[k]);
      else if (draw_footprints_[k].flat)
        flat_commands_.push_back(commands_[k]);
      else
        commands_[steep++] = commands_[k];
    }
    auto at =
        std::copy(flat_commands_.begin(), flat_commands_.end(), commands_.begin() + std::ptrdiff_t(steep));
    std::copy(far_commands_.begin(), far_commands_.end(), at);
    steep_count_ = GLsizei(steep);
    near_count_ = GLsizei(steep + flat_commands_.size());
  }
  slopes_ = nullptr;  // the materials' (they may replace it before the next prepare)
  upload(command_buffer_, command_capacity_, commands_.data(), commands_.size() * sizeof(DrawCommand));
  upload(record_buffer_, record_capacity_, records_.data(), records_.size() * sizeof(DrawData));
  glVertexArrayVertexBuffer(vao_.id(), 2, record_buffer_.id(), 0, sizeof(DrawData));
}

void TerrainDrawer::draw(DrawSet set) const {
  GLsizei first = 0, end = draw_count_;
  switch (set) {
    case DrawSet::All:
      break;
    case DrawSet::Near:
      end = near_count_;
      break;
    case DrawSet::NearSteep:
      end = steep_count_;
      break;
    case DrawSet::NearFlat:
      first = steep_count_, end = near_count_;
      break;
    case DrawSet::Far:
      first = near_count_;
      break;
  }
  const GLsizei count = end - first;
  if (count <= 0) return;
  glBindVertexArray(vao_.id());
  glBindBuffer(GL_DRAW_INDIRECT_BUFFER, command_buffer_.id());
  // In the draws' order: nearest first for the kinds whose pack sorts (the rasteriser gets the nearest
  // pixels first); ROAM's stream runs are in storage order, which only overlaps the stages.
  const GLsizei chunk = (count + GLsizei(flush_chunks_) - 1) / GLsizei(flush_chunks_);
  for (GLsizei at = first; at < end; at += chunk) {
    glMultiDrawElementsIndirect(GL_TRIANGLES, GL_UNSIGNED_INT,
                                reinterpret_cast<const void*>(std::size_t(at) * sizeof(DrawCommand)),
                                std::min(chunk, end - at), 0);
    if (at + chunk < end) glFlush();
  }
  glBindBuffer(GL_DRAW_INDIRECT_BUFFER, 0);
  glBindVertexArray(0);
}

GLuint TerrainDrawer::program(const TerrainShading& shading) {
  const TerrainShading key = shading.normalized();
  auto it = variants_.find(key);
  if (it == variants_.end()) {
    std::vector<std::string> defines = key.defines();
    defines.insert(defines.end(), base_defines_.begin(), base_defines_.end());
    const std::vector<std::string_view> views(defines.begin(), defines.end());
    auto built = buildProgram({vertex_shader_, "terrain.frag"}, views);
    if (!built) variant_error_ = built.error().message;
    it = variants_.emplace(key, built ? std::move(*built) : Program()).first;
  }
  return it->second.id() != 0 ? it->second.id() : program_.id();
}

const RangeFootprints::Rect& RangeFootprints::of(GLuint first, GLuint count, GLint base_vertex) {
  const auto key = std::make_tuple(first, count, base_vertex);
  if (auto it = rects_.find(key); it != rects_.end()) return it->second;
  if (rects_.size() >= 65536) rects_.clear();
  Rect r{glm::vec2(std::numeric_limits<float>::infinity()),
         glm::vec2(-std::numeric_limits<float>::infinity())};
  for (GLuint k = first; k < first + count; ++k) {
    const glm::vec3& p = mesh_->positions[std::size_t(std::int64_t(mesh_->indices[k]) + base_vertex)];
    r.lo = glm::min(r.lo, glm::vec2(p.x, p.z));
    r.hi = glm::max(r.hi, glm::vec2(p.x, p.z));
  }
  return rects_.emplace(key, r).first->second;
}

std::vector<std::string> drawerDefines(DrawKind kind) {
  // CDLOD's block-centre lead (core/cdlod.h step 8b): the CPU twin's constant, so the two cannot disagree.
  if (kind == DrawKind::GridInstances)
    return {fmt::format("KRAJINA_CDLOD_CENTRE_LEAD {:.9g}", kCdlodCentreLead)};
  return {};
}

std::span<const TerrainDrawerEntry> terrainDrawers() {
  static constexpr std::array<TerrainDrawerEntry, 7> kDrawers{{
      {DrawKind::StaticRanges, "terrain_static.vert", createStaticRangesDrawer},
      {DrawKind::GridInstances, "terrain_grid.vert", createGridDrawer},
      {DrawKind::GeoMipBlocks, "terrain_geomip.vert", createGeoMipDrawer},
      {DrawKind::Rings, "terrain_rings.vert", createRingsDrawer},
      {DrawKind::DynamicMesh, "terrain_dynamic.vert", createDynamicMeshDrawer},
      {DrawKind::Clipmap, "terrain_clipmap.vert", createClipmapDrawer},
      {DrawKind::Clusters, "terrain_clusters.vert", createClusterDrawer},
  }};
  return kDrawers;
}

Result<std::unique_ptr<TerrainDrawer>> createTerrainDrawer(const LodMethod& method, bool holes) {
  const StaticMesh* mesh = method.staticMesh();
  if (method.drawKind() != DrawKind::DynamicMesh && (!mesh || mesh->positions.empty()))
    return Error{"renderer: the LOD method has no mesh to draw"};
  for (const TerrainDrawerEntry& e : terrainDrawers()) {
    if (e.kind != method.drawKind()) continue;
    const std::vector<std::string> kind_defines = drawerDefines(e.kind);
    const std::vector<std::string_view> kind_views(kind_defines.begin(), kind_defines.end());
    std::vector<std::string> defines = kind_defines;
    if (holes) defines.emplace_back("KRAJINA_HOLES");
    const std::vector<std::string_view> views(defines.begin(), defines.end());
    auto program = buildProgram({e.vertexShader, "terrain.frag"}, views);
    if (!program) return program.error();
    auto overlay = buildProgram({e.vertexShader, "terrain_overlay.frag"}, kind_views);
    if (!overlay) return overlay.error();
    std::unique_ptr<TerrainDrawer> drawer = e.create(method, std::move(*program));
    if (!drawer) return Error{fmt::format("renderer: '{}' cannot be drawn as its draw kind", method.name())};
    drawer->overlay_program_ = std::move(*overlay);
    drawer->vertex_shader_ = e.vertexShader;
    drawer->base_defines_ = std::move(defines);
    return drawer;
  }
  return Error{fmt::format("renderer: no terrain drawer for the draw kind of '{}'", method.name())};
}

}  // namespace krajina::gl
