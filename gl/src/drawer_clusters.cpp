// DrawKind::Clusters (RUSTiC, rustic.h): the library's cluster shape uploaded once as the static mesh; one
// draw of all its indices per cluster, terrain_clusters.vert maps it onto the cluster's bintree triangle.
// The draws keep the bintree's order (spatially coherent, not sorted nearest first as the other drawers'
// are: a cluster's corners are in samples, and the drawer does not know the spacing).
#include "terrain_drawer.h"

namespace krajina::gl {
namespace {

class ClusterDrawer final : public TerrainDrawer {
 public:
  ClusterDrawer(const LodMethod& method, Program program)
      : TerrainDrawer(DrawKind::Clusters, std::move(program), *method.staticMesh()),
        lattice_side_(method.drawParameter()) {}

 private:
  // Per draw: a = (apex x, z, end 0 x, z), b = (end 1 x, z, 0, 0) in samples, i = (S, depth, 0, 0). The
  // footprint (the far-field split) is the triangle's bounding rectangle, in metres when the split gives the
  // spacing.
  void pack(const DrawList& list) override {
    for (const ClusterInstance& c : list.clusters) {
      const glm::vec2 a(c.apex), b(c.end0), d(c.end1);
      const float nearest = spacing_m_ > 0.0f ? footprintDistance(glm::min(a, glm::min(b, d)) * spacing_m_,
                                                                  glm::max(a, glm::max(b, d)) * spacing_m_)
                                              : 0.0f;
      add(0, mesh_index_count_, 0,
          {glm::vec4(float(c.apex.x), float(c.apex.y), float(c.end0.x), float(c.end0.y)),
           glm::vec4(float(c.end1.x), float(c.end1.y), 0.0f, 0.0f), glm::uvec4(lattice_side_, c.depth, 0, 0)},
          nearest);
    }
  }
  std::uint32_t lattice_side_;
};

}  // namespace

std::unique_ptr<TerrainDrawer> createClusterDrawer(const LodMethod& method, Program program) {
  return std::make_unique<ClusterDrawer>(method, std::move(program));
}

}  // namespace krajina::gl
