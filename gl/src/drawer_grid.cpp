// DrawKind::GridInstances (CDLOD, Strugar 2009): one shared N×N grid drawn per selected node;
// terrain_grid.vert places, displaces and morphs it. The grid's indices are four equal quadrant runs (NW, NE,
// SW, SE) of four sub-blocks each, then each sub-block's coarse run (the next level's grid; cdlod.h): a whole
// node is one draw, and a partial node, or one with fully morphed sub-blocks (GridInstance::coarseMask), one
// draw per run of sub-blocks whose indices follow each other.
#include <bit>
#include <cmath>
#include <cstdint>

#include "krajina/core/cdlod.h"
#include "terrain_drawer.h"

namespace krajina::gl {
namespace {

class GridDrawer final : public TerrainDrawer {
 public:
  GridDrawer(const LodMethod& method, Program program)
      : TerrainDrawer(DrawKind::GridInstances, std::move(program), *method.staticMesh()),
        n_(int(std::lround(std::sqrt(double(method.staticMesh()->positions.size())))) - 1) {}

 private:
  // Per draw: a = (origin x, origin z, size, level), b = the morph range R at the NW, NE, SW, SE corners,
  // i = (N, bits of σ, 0, 0). Nearest node first.
  void pack(const DrawList& list) override {
    const int n = n_;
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
      if ((g.quadrantMask & 0xF) == 0xF && g.coarseMask == 0) {
        add(0, GLuint(6 * n * n), 0, data, fp);
        continue;
      }
      // One draw per run of sub-blocks whose index runs follow each other.
      CdlodRun pending;
      for (int sub = 0; sub < 16; ++sub) {
        if (!(g.quadrantMask >> (sub >> 2) & 1)) continue;
        const CdlodRun run = cdlodSubBlockRun(n, sub, g.coarseMask >> sub & 1);
        if (pending.count > 0 && pending.first + pending.count == run.first) {
          pending.count += run.count;
          continue;
        }
        if (pending.count > 0) add(pending.first, pending.count, 0, data, fp);
        pending = run;
      }
      if (pending.count > 0) add(pending.first, pending.count, 0, data, fp);
    }
  }

  int n_;  // N, the grid's quads per side: its (N + 1)² vertices
};

}  // namespace

std::unique_ptr<TerrainDrawer> createGridDrawer(const LodMethod& method, Program program) {
  return std::make_unique<GridDrawer>(method, std::move(program));
}

}  // namespace krajina::gl
