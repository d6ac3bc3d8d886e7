// DrawKind::DynamicMesh (ROAM): the frame's positions and indices streamed into one persistently mapped,
// coherent buffer (GL 4.5 buffer storage) cut into kRegions regions used in turn, one per frame. A region is
// rewritten only after the fence put behind the draws that last read it has signalled, so the CPU never
// writes what the GPU may still read, and with three regions it does not wait for the frame just submitted.
// One draw per frame: the mesh is one index list over shared vertices (baseVertex and firstIndex point into
// the region). The buffer grows geometrically (after waiting for every region) when a frame does not fit.
#include <array>
#include <cstring>

#include "terrain_drawer.h"

namespace krajina::gl {
namespace {

constexpr int kRegions = 3;
constexpr std::size_t kVertexBytes = sizeof(glm::vec3);
constexpr GLbitfield kMapFlags = GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;

class DynamicMeshDrawer final : public TerrainDrawer {
 public:
  DynamicMeshDrawer(Program program) : TerrainDrawer(DrawKind::DynamicMesh, std::move(program), nullptr) {}
  ~DynamicMeshDrawer() override {
    for (GLsync& f : fences_) wait(f);
    if (ring_.id() != 0) glUnmapNamedBuffer(ring_.id());
  }
  std::size_t gpuBytes() const override { return std::size_t(kRegions) * region_bytes_; }
  // Frames that found their region still in use by the GPU (and waited): 0 when the ring is deep enough.
  std::uint64_t stalls() const { return stalls_; }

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
    if (list.indices.empty()) return;
    const std::size_t vbytes = list.positions.size() * kVertexBytes;
    const std::size_t ibytes = list.indices.size() * sizeof(std::uint32_t);
    // Vertices at the region's start (a multiple of 12 B: baseVertex), indices after them (firstIndex).
    const std::size_t need = (vbytes + ibytes + 47) / 48 * 48;
    if (need > region_bytes_) grow(need);
    GLsync& fence = fences_[std::size_t(region_)];
    if (fence) {
      if (glClientWaitSync(fence, 0, 0) == GL_TIMEOUT_EXPIRED) ++stalls_;
      wait(fence);
    }
    const std::size_t base = std::size_t(region_) * region_bytes_;
    std::memcpy(mapped_ + base, list.positions.data(), vbytes);
    std::memcpy(mapped_ + base + vbytes, list.indices.data(), ibytes);
    add(GLuint((base + vbytes) / sizeof(std::uint32_t)), GLuint(list.indices.size()),
        GLint(base / kVertexBytes), {glm::vec4(0), glm::vec4(0), glm::uvec4(0)});
    region_ = (region_ + 1) % kRegions;
  }

  void grow(std::size_t need) {
    for (GLsync& f : fences_) wait(f);
    if (ring_.id() != 0) glUnmapNamedBuffer(ring_.id());
    region_bytes_ = std::max(need, region_bytes_ * 2);
    const auto bytes = GLsizeiptr(std::size_t(kRegions) * region_bytes_);
    ring_ = createBuffer(bytes, nullptr, kMapFlags);
    mapped_ = static_cast<std::uint8_t*>(glMapNamedBufferRange(ring_.id(), 0, bytes, kMapFlags));
    glVertexArrayVertexBuffer(vertexArray(), 0, ring_.id(), 0, GLsizei(kVertexBytes));
    glVertexArrayElementBuffer(vertexArray(), ring_.id());
    region_ = 0;
  }

  Buffer ring_;
  std::uint8_t* mapped_ = nullptr;
  std::size_t region_bytes_ = 0;
  int region_ = 0;
  std::uint64_t frames_ = 0, stalls_ = 0;
  std::array<GLsync, kRegions> fences_{};
};

}  // namespace

std::unique_ptr<TerrainDrawer> createDynamicMeshDrawer(const LodMethod& /*method*/, Program program) {
  return std::make_unique<DynamicMeshDrawer>(std::move(program));
}

}  // namespace krajina::gl
