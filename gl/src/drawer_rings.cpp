// DrawKind::Rings (the thesis's nested rings): the static ring mesh in camera-snapped local metres, one draw
// per range; the list's instances are not draws but the per-level table (centre, step, morph band) that
// terrain_rings.vert looks each vertex's level up in, from a storage buffer.
#include "bindings.h"
#include "terrain_drawer.h"

namespace krajina::gl {
namespace {

class RingsDrawer final : public TerrainDrawer {
 public:
  RingsDrawer(const LodMethod& method, Program program)
      : TerrainDrawer(DrawKind::Rings, std::move(program), *method.staticMesh()),
        mesh_(method.staticMesh()),
        revision_(mesh_->revision),
        footprints_(mesh_) {}

  void addInputs(Pass& pass) const override { pass.storage(KRAJINA_SSBO_RING_LEVELS, levels_.id()); }

 private:
  // Per draw: a = (morph, level); per level k: [2k] = (centre x, centre z, step, 0), [2k+1] = (morph start,
  // morph end, 0, 0).
  // Every level shares one centre, so a range's footprint is its rectangle in the mesh's local metres moved
  // there (and clamped into the terrain, as the vertex shader clamps; the morph moves heights only).
  void pack(const DrawList& list) override {
    if (mesh_->revision != revision_) {  // the rings' per-view layout rebuilt the mesh (rings.h)
      replaceMesh(*mesh_);
      revision_ = mesh_->revision;
      footprints_ = RangeFootprints(mesh_);
    }
    const glm::vec2 centre = list.instances.empty() ? glm::vec2(0.0f) : list.instances.front().origin_m;
    for (const DrawRange& r : list.ranges) {
      add(r.firstIndex, r.indexCount, r.baseVertex,
          {glm::vec4(r.morph, float(r.level), 0, 0), glm::vec4(0), glm::uvec4(0)},
          list.instances.empty() ? Footprint{} : rangeFootprint(footprints_, r, centre));
    }
    level_table_.clear();
    for (const GridInstance& g : list.instances) {
      level_table_.emplace_back(g.origin_m.x, g.origin_m.y, g.size_m, 0.0f);
      level_table_.emplace_back(g.morphStart_m, g.morphEnd_m, 0.0f, 0.0f);
    }
    if (!level_table_.empty())
      upload(levels_, levels_capacity_, level_table_.data(), level_table_.size() * sizeof(glm::vec4));
  }
  const StaticMesh* mesh_;  // the method's; it outlives this drawer (Renderer::setLodMethod)
  std::uint64_t revision_;
  RangeFootprints footprints_;
  std::vector<glm::vec4> level_table_;
  Buffer levels_;
  std::size_t levels_capacity_ = 0;
};

}  // namespace

std::unique_ptr<TerrainDrawer> createRingsDrawer(const LodMethod& method, Program program) {
  return std::make_unique<RingsDrawer>(method, std::move(program));
}

}  // namespace krajina::gl
