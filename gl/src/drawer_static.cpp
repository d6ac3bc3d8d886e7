// DrawKind::StaticRanges (the reference grid, and any method drawing ranges of a static world-space mesh):
// one draw per range with its base vertex; terrain_static.vert moves each vertex down by morph · δv.
#include "terrain_drawer.h"

namespace krajina::gl {
namespace {

class StaticRangesDrawer final : public TerrainDrawer {
 public:
  StaticRangesDrawer(const LodMethod& method, Program program)
      : TerrainDrawer(DrawKind::StaticRanges, std::move(program), *method.staticMesh()),
        mesh_(method.staticMesh()),
        footprints_(mesh_) {}

 private:
  // Per draw: a = (morph factor, level).
  // Nearest first by each range's first vertex (a reference tile's north-west corner).
  void pack(const DrawList& list) override {
    const auto& ranges = list.ranges;
    for (std::uint32_t k : nearestFirst(ranges.size(), [&](std::size_t n) {
           const DrawRange& r = ranges[n];
           return mesh_->positions[std::size_t(std::int64_t(mesh_->indices[r.firstIndex]) + r.baseVertex)];
         })) {
      const DrawRange& r = ranges[k];
      // The vertex shader only lowers vertices: the range's own rectangle holds them.
      add(r.firstIndex, r.indexCount, r.baseVertex,
          {glm::vec4(r.morph, float(r.level), 0, 0), glm::vec4(0), glm::uvec4(0)},
          rangeFootprint(footprints_, r));
    }
  }
  const StaticMesh* mesh_;  // the method's; it outlives this drawer (Renderer::setLodMethod)
  RangeFootprints footprints_;
};

}  // namespace

std::unique_ptr<TerrainDrawer> createStaticRangesDrawer(const LodMethod& method, Program program) {
  return std::make_unique<StaticRangesDrawer>(method, std::move(program));
}

}  // namespace krajina::gl
