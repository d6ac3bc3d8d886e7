// DrawKind::GeoMipBlocks (de Boer 2000, thesis eq. 5–6): the full-resolution vertex buffer, one draw per
// block with a base vertex; terrain_geomip.vert finds each vertex's edge and morphs what the next level
// drops.
#include "terrain_drawer.h"

namespace krajina::gl {
namespace {

class GeoMipDrawer final : public TerrainDrawer {
 public:
  GeoMipDrawer(const LodMethod& method, Program program)
      : TerrainDrawer(DrawKind::GeoMipBlocks, std::move(program), *method.staticMesh()),
        block_side_(method.drawParameter()),
        mesh_(method.staticMesh()) {
    // The vertex buffer holds every sample row-major: the spacing is its first step in x.
    const auto& p = mesh_->positions;
    if (p.size() > 1) block_m_ = float(block_side_) * std::abs(p[1].x - p[0].x);
  }

 private:
  // Per draw: a.x = the block's morph factor; i = (base vertex, level and edge code, block side S).
  // Nearest first by the block's north-west corner, the vertex its base vertex names; its footprint is the
  // full block side from there (a narrower last block lies inside it).
  void pack(const DrawList& list) override {
    const auto& ranges = list.ranges;
    for (std::uint32_t k : nearestFirst(ranges.size(), [&](std::size_t n) {
           return mesh_->positions[std::size_t(ranges[n].baseVertex)];
         })) {
      const DrawRange& r = ranges[k];
      const glm::vec3& nw = mesh_->positions[std::size_t(r.baseVertex)];
      const glm::vec2 lo(nw.x, nw.z);
      add(r.firstIndex, r.indexCount, r.baseVertex,
          {glm::vec4(r.morph, 0, 0, 0), glm::vec4(0),
           glm::uvec4(std::uint32_t(r.baseVertex), r.level, block_side_, 0)},
          footprint(lo, lo + glm::vec2(block_m_)));
    }
  }
  std::uint32_t block_side_;
  const StaticMesh* mesh_;  // the method's; it outlives this drawer (Renderer::setLodMethod)
  float block_m_ = 0.0f;    // a block's side in metres
};

}  // namespace

std::unique_ptr<TerrainDrawer> createGeoMipDrawer(const LodMethod& method, Program program) {
  return std::make_unique<GeoMipDrawer>(method, std::move(program));
}

}  // namespace krajina::gl
