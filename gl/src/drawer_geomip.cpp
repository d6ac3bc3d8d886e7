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
        block_side_(method.drawParameter()) {}

 private:
  // Per draw: a.x = the block's morph factor; i = (base vertex, level and edge code, block side S).
  void pack(const DrawList& list) override {
    for (const DrawRange& r : list.ranges)
      add(r.firstIndex, r.indexCount, r.baseVertex,
          {glm::vec4(r.morph, 0, 0, 0), glm::vec4(0),
           glm::uvec4(std::uint32_t(r.baseVertex), r.level, block_side_, 0)});
  }
  std::uint32_t block_side_;
};

}  // namespace

std::unique_ptr<TerrainDrawer> createGeoMipDrawer(const LodMethod& method, Program program) {
  return std::make_unique<GeoMipDrawer>(method, std::move(program));
}

}  // namespace krajina::gl
