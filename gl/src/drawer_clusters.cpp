// DrawKind::Clusters (RUSTiC, rustic.h): the library's cluster shape uploaded once as the static mesh; one
// draw of all its indices per cluster, terrain_clusters.vert maps it onto the cluster's bintree triangle.
// The draws are sorted nearest first by the triangle's centroid (the corners are in samples: the split
// passes the spacing), and each carries its triangle's rectangle as its footprint for the far-field split.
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
    const auto& clusters = list.clusters;
    const auto draw = [&](const ClusterInstance& c) {
      const glm::vec2 a(c.apex), b(c.end0), d(c.end1);
      const Footprint fp = spacing_m_ > 0.0f ? footprint(glm::min(a, glm::min(b, d)) * spacing_m_,
                                                         glm::max(a, glm::max(b, d)) * spacing_m_)
                                             : Footprint{};
      add(0, mesh_index_count_, 0,
          {glm::vec4(float(c.apex.x), float(c.apex.y), float(c.end0.x), float(c.end0.y)),
           glm::vec4(float(c.end1.x), float(c.end1.y), 0.0f, 0.0f), glm::uvec4(lattice_side_, c.depth, 0, 0)},
          fp);
    };
    if (spacing_m_ <= 0.0f) {  // no spacing: the bintree's order
      for (const ClusterInstance& c : clusters) draw(c);
      return;
    }
    // Nearest first by the triangle's centroid, as the other drawers order theirs.
    for (std::uint32_t k : nearestFirst(clusters.size(), [&](std::size_t n) {
           const ClusterInstance& c = clusters[n];
           const glm::vec2 centroid = glm::vec2(c.apex + c.end0 + c.end1) * (spacing_m_ / 3.0f);
           return glm::vec3(centroid.x, 0.0f, centroid.y);
         }))
      draw(clusters[k]);
  }
  std::uint32_t lattice_side_;
};

}  // namespace

std::unique_ptr<TerrainDrawer> createClusterDrawer(const LodMethod& method, Program program) {
  return std::make_unique<ClusterDrawer>(method, std::move(program));
}

}  // namespace krajina::gl
