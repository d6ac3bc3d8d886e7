// DrawKind::StaticRanges (the reference grid, and any method drawing ranges of a static world-space mesh):
// one draw per range with its base vertex; terrain_static.vert moves each vertex down by morph · δv.
#include "terrain_drawer.h"

namespace krajina::gl {
namespace {

class StaticRangesDrawer final : public TerrainDrawer {
 public:
  StaticRangesDrawer(const LodMethod& method, Program program)
      : TerrainDrawer(DrawKind::StaticRanges, std::move(program), *method.staticMesh()) {}

 private:
  // Per draw: a = (morph factor, level).
  void pack(const DrawList& list) override {
    for (const DrawRange& r : list.ranges)
      add(r.firstIndex, r.indexCount, r.baseVertex,
          {glm::vec4(r.morph, float(r.level), 0, 0), glm::vec4(0), glm::uvec4(0)});
  }
};

}  // namespace

std::unique_ptr<TerrainDrawer> createStaticRangesDrawer(const LodMethod& method, Program program) {
  return std::make_unique<StaticRangesDrawer>(method, std::move(program));
}

}  // namespace krajina::gl
