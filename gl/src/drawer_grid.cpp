// DrawKind::GridInstances (CDLOD, Strugar 2009): one shared N×N grid drawn per selected node;
// terrain_grid.vert places, displaces and morphs it. The grid's indices are four equal quadrant runs (NW, NE,
// SW, SE), so a whole node is one draw and a partial node one draw per quadrant it keeps.
#include <bit>
#include <cmath>
#include <cstdint>

#include "terrain_drawer.h"

namespace krajina::gl {
namespace {

class GridDrawer final : public TerrainDrawer {
 public:
  GridDrawer(const LodMethod& method, Program program)
      : TerrainDrawer(DrawKind::GridInstances, std::move(program), *method.staticMesh()) {}

 private:
  // Per draw: a = (origin x, origin z, size, level), b = the morph range R at the NW, NE, SW, SE corners,
  // i = (N, bits of σ, 0, 0). Nearest node first.
  void pack(const DrawList& list) override {
    const GLuint quarter = mesh_index_count_ / 4;
    const float n = std::sqrt(float(mesh_index_count_ / 6));
    const auto& nodes = list.instances;
    for (std::uint32_t k : nearestFirst(nodes.size(), [&](std::size_t m) {
           const GridInstance& g = nodes[m];
           const glm::vec2 c = g.origin_m + 0.5f * g.size_m;
           return glm::vec3(c.x, 0.0f, c.y);
         })) {
      const GridInstance& g = nodes[k];
      const DrawData data{
          glm::vec4(g.origin_m.x, g.origin_m.y, g.size_m, float(g.level)), g.morphRange_m,
          glm::uvec4(std::uint32_t(n), std::bit_cast<std::uint32_t>(g.morphStartFraction), 0, 0)};
      // The node's square holds every vertex after the morph (which moves them within the node).
      const Footprint fp = footprint(g.origin_m, g.origin_m + glm::vec2(g.size_m));
      if ((g.quadrantMask & 0xF) == 0xF) {
        add(0, mesh_index_count_, 0, data, fp);
        continue;
      }
      for (GLuint q = 0; q < 4; ++q)
        if (g.quadrantMask & (1u << q)) add(q * quarter, quarter, 0, data, fp);
    }
  }
};

}  // namespace

std::unique_ptr<TerrainDrawer> createGridDrawer(const LodMethod& method, Program program) {
  return std::make_unique<GridDrawer>(method, std::move(program));
}

}  // namespace krajina::gl
