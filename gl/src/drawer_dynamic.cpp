// DrawKind::DynamicMesh (ROAM): one persistently mapped, coherent buffer (GL 4.5 buffer storage) cut into
// kRegions regions used in turn, one per frame. A region is rewritten only after the fence put behind the
// draws that last read it has signalled, so the CPU never writes what the GPU may still read, and with
// three regions it does not wait for the frame just submitted. A region holds either
//  - a mirror of the queues' stream (list.stream, core/lod.h): its vertex slots (32 B of geomorph attributes
//    each, morphed by terrain_dynamic.vert) and its triangle pages, brought up to date by StreamMirrors
//    (core/mesh_stream.h): the pages changed since the region was last written, or all of it for a new
//    stream; drawn as the frame's runs of visible pages, one indirect command each, one shared record with
//    the frame's geomorph uniforms; or
//  - the frame's own mesh (the rebuild, the queues after a jump): its positions and indices, copied whole,
//    one draw.
// The buffer grows geometrically (after waiting for every region) when a frame does not fit; every mirror
// is then written whole again.
#include <array>
#include <cstring>

#include "bindings.h"
#include "krajina/core/mesh_stream.h"
#include "terrain_drawer.h"

namespace krajina::gl {
namespace {

constexpr int kRegions = 3;
constexpr std::size_t kPositionBytes = sizeof(glm::vec3), kStreamVertexBytes = sizeof(StreamVertex);
constexpr GLbitfield kMapFlags = GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;
static_assert(kStreamVertexBytes == 32);

class DynamicMeshDrawer final : public TerrainDrawer {
 public:
  DynamicMeshDrawer(Program program)
      : TerrainDrawer(DrawKind::DynamicMesh, std::move(program), nullptr), mirrors_(kRegions) {
    glVertexArrayAttribFormat(vertexArray(), KRAJINA_ATTR_MORPH_DELTA, 4, GL_FLOAT, GL_FALSE,
                              GLuint(sizeof(glm::vec4)));
    glVertexArrayAttribBinding(vertexArray(), KRAJINA_ATTR_MORPH_DELTA, 0);
  }
  ~DynamicMeshDrawer() override {
    for (GLsync& f : fences_) wait(f);
    if (ring_.id() != 0) glUnmapNamedBuffer(ring_.id());
  }
  std::size_t gpuBytes() const override { return std::size_t(kRegions) * region_bytes_; }

 private:
  static void wait(GLsync& fence) {
    if (!fence) return;
    glClientWaitSync(fence, GL_SYNC_FLUSH_COMMANDS_BIT, GLuint64(10'000'000'000));
    glDeleteSync(fence);
    fence = nullptr;
  }

  void pack(const DrawList& list) override {
    // The draws issued since the last pack read the previous region: fence them.
    if (frames_ > 0) {
      GLsync& previous = fences_[std::size_t((region_ + kRegions - 1) % kRegions)];
      if (previous) glDeleteSync(previous);
      previous = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
    }
    ++frames_;
    const bool stream = list.stream.generation != 0;
    if (stream ? list.ranges.empty() : list.indices.empty()) return;
    // A region: vertices from its start (a multiple of 96 B, so a whole number of either vertex), indices
    // from `vertex_bytes_` on.
    const std::size_t vbytes =
        stream ? list.stream.vertices.size_bytes() : list.positions.size() * kPositionBytes;
    const std::size_t ibytes =
        (stream ? list.stream.indices.size() : list.indices.size()) * sizeof(std::uint32_t);
    if (vbytes > vertex_bytes_ || ibytes > region_bytes_ - vertex_bytes_) grow(vbytes, ibytes);
    GLsync& fence = fences_[std::size_t(region_)];
    if (fence) wait(fence);
    const std::size_t base = std::size_t(region_) * region_bytes_;
    std::uint8_t* const at = mapped_ + base;
    const auto first_index = GLuint((base + vertex_bytes_) / sizeof(std::uint32_t));
    const GLuint vao = vertexArray();
    if (stream) {
      mirrors_.update(
          list.stream, region_,
          {reinterpret_cast<StreamVertex*>(at), reinterpret_cast<std::uint32_t*>(at + vertex_bytes_)});
      glVertexArrayVertexBuffer(vao, 0, ring_.id(), 0, GLsizei(kStreamVertexBytes));
      glVertexArrayAttribFormat(vao, KRAJINA_ATTR_POSITION, 4, GL_FLOAT, GL_FALSE, 0);
      glEnableVertexArrayAttrib(vao, KRAJINA_ATTR_MORPH_DELTA);
      const StreamMorph& u = list.stream.morph;
      const GLint base_vertex = GLint(base / kStreamVertexBytes);
      const GLuint record = GLuint(records_.size());
      records_.push_back({glm::vec4(u.eye, u.pixelsPerMetre), glm::vec4(u.tau, u.splitAt, u.margin_m, 0.0f),
                          glm::uvec4(1, 0, 0, 0)});
      for (const DrawRange& r : list.ranges) {
        commands_.push_back({r.indexCount, 1, first_index + r.firstIndex, base_vertex, record});
        draw_footprints_.push_back({});
      }
    } else {
      mirrors_.invalidate(region_);
      std::memcpy(at, list.positions.data(), vbytes);
      std::memcpy(at + vertex_bytes_, list.indices.data(), ibytes);
      glVertexArrayVertexBuffer(vao, 0, ring_.id(), 0, GLsizei(kPositionBytes));
      glVertexArrayAttribFormat(vao, KRAJINA_ATTR_POSITION, 3, GL_FLOAT, GL_FALSE, 0);
      glDisableVertexArrayAttrib(vao, KRAJINA_ATTR_MORPH_DELTA);
      add(first_index, GLuint(list.indices.size()), GLint(base / kPositionBytes),
          {glm::vec4(0), glm::vec4(0), glm::uvec4(0)});
    }
    region_ = (region_ + 1) % kRegions;
  }

  void grow(std::size_t vbytes, std::size_t ibytes) {
    for (GLsync& f : fences_) wait(f);
    if (ring_.id() != 0) glUnmapNamedBuffer(ring_.id());
    const std::size_t old_indices = region_bytes_ - vertex_bytes_;
    vertex_bytes_ = (std::max(vbytes, vertex_bytes_ * 2) + 95) / 96 * 96;
    region_bytes_ = vertex_bytes_ + (std::max(ibytes, old_indices * 2) + 95) / 96 * 96;
    const auto bytes = GLsizeiptr(std::size_t(kRegions) * region_bytes_);
    ring_ = createBuffer(bytes, nullptr, kMapFlags);
    mapped_ = static_cast<std::uint8_t*>(glMapNamedBufferRange(ring_.id(), 0, bytes, kMapFlags));
    glVertexArrayElementBuffer(vertexArray(), ring_.id());
    mirrors_.invalidateAll();
    region_ = 0;
  }

  Buffer ring_;
  std::uint8_t* mapped_ = nullptr;
  std::size_t region_bytes_ = 0, vertex_bytes_ = 0;
  int region_ = 0;
  std::uint64_t frames_ = 0;
  std::array<GLsync, kRegions> fences_{};
  StreamMirrors mirrors_;
};

}  // namespace

std::unique_ptr<TerrainDrawer> createDynamicMeshDrawer(const LodMethod& /*method*/, Program program) {
  return std::make_unique<DynamicMeshDrawer>(std::move(program));
}

}  // namespace krajina::gl
