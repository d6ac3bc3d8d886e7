// Wavefront OBJ export of exactly what a LOD method draws (`krajina mesh`).
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "krajina/core/lod.h"

namespace krajina {

Status writeObj(const std::string& path, const StaticMesh& mesh, const DrawList& list) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return Error{fmt::format("{}: cannot open for writing", path)};
  // Remap the used vertices to a dense 1-based numbering, in first-use order.
  std::vector<std::uint32_t> remap(mesh.positions.size(), 0);
  std::vector<std::uint32_t> order;
  for (const DrawRange& r : list.ranges)
    for (std::uint32_t k = r.firstIndex; k < r.firstIndex + r.indexCount; ++k) {
      const std::uint32_t v = mesh.indices[k];
      if (remap[v] == 0) {
        order.push_back(v);
        remap[v] = std::uint32_t(order.size());
      }
    }
  std::string buf = fmt::format("# krajina mesh: {} vertices, {} triangles\n", order.size(), list.triangles);
  for (std::uint32_t v : order) {
    const glm::vec3& p = mesh.positions[v];
    fmt::format_to(std::back_inserter(buf), "v {} {} {}\n", p.x, p.y, p.z);
  }
  for (const DrawRange& r : list.ranges)
    for (std::uint32_t k = r.firstIndex; k + 2 < r.firstIndex + r.indexCount; k += 3)
      fmt::format_to(std::back_inserter(buf), "f {} {} {}\n", remap[mesh.indices[k]], remap[mesh.indices[k + 1]],
                     remap[mesh.indices[k + 2]]);
  out.write(buf.data(), std::streamsize(buf.size()));
  if (!out) return Error{fmt::format("{}: write failed", path)};
  return Ok{};
}

}  // namespace krajina
