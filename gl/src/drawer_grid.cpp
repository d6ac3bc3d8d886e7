// DrawKind::GridInstances (CDLOD, Strugar 2009): one shared N×N grid drawn per selected node;
// terrain_grid.vert places, displaces and morphs it. The grid's indices are four equal quadrant runs (NW, NE,
// SW, SE), then each quadrant's coarse run (the next level's grid), so a whole node is one draw and a
// partial node, or one with fully morphed quadrants (GridInstance::coarseMask), one draw per quadrant.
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
    // The fine runs (6·N² indices) and then the four coarse runs (a quarter of a fine one each).
    const auto n = GLuint(std::lround(std::sqrt(double(mesh_index_count_) / 7.5)));
    const GLuint fine = 6 * n * n, quarter = fine / 4, coarse_quarter = quarter / 4;
    const auto& nodes = list.instances;
    for (std::uint32_t k : nearestFirst(nodes.size(), [&](std::size_t m) {
           const GridInstance& g = nodes[m];
           const glm::vec2 c = g.origin_m + 0.5f * g.size_m;
           return glm::vec3(c.x, 0.0f, c.y);
         })) {
      const GridInstance& g = nodes[k];
      const DrawData data{glm::vec4(g.origin_m.x, g.origin_m.y, g.size_m, float(g.level)), g.morphRange_m,
                          glm::uvec4(n, std::bit_cast<std::uint32_t>(g.morphStartFraction), 0, 0)};
      // The node's square holds every vertex after the morph (which moves them within the node).
      const Footprint fp = footprint(g.origin_m, g.origin_m + glm::vec2(g.size_m));
      if ((g.quadrantMask & 0xF) == 0xF && (g.coarseMask & 0xF) == 0) {
        add(0, fine, 0, data, fp);
        continue;
      }
      for (GLuint q = 0; q < 4; ++q) {
        if (!(g.quadrantMask & (1u << q))) continue;
        if (g.coarseMask & (1u << q))
          add(fine + q * coarse_quarter, coarse_quarter, 0, data, fp);
        else
          add(q * quarter, quarter, 0, data, fp);
      }
    }
  }
};

}  // namespace

std::unique_ptr<TerrainDrawer> createGridDrawer(const LodMethod& method, Program program) {
  return std::make_unique<GridDrawer>(method, std::move(program));
}

}  // namespace krajina::gl
