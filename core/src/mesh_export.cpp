// Welding and Wavefront OBJ export of exactly what a LOD method draws (`krajina mesh`).
#include <array>
#include <cstring>
#include <iterator>
#include <unordered_map>

#include <fmt/format.h>

#include "krajina/core/file_io.h"
#include "krajina/core/lod.h"

namespace krajina {
namespace {

std::array<std::uint32_t, 3> bitsOf(const glm::vec3& p) {
  std::array<std::uint32_t, 3> b;
  std::memcpy(b.data(), &p, sizeof(b));
  return b;
}
struct PositionHash {
  std::size_t operator()(const std::array<std::uint32_t, 3>& b) const {
    return (std::size_t(b[0]) * 73856093u) ^ (std::size_t(b[1]) * 19349663u) ^
           (std::size_t(b[2]) * 83492791u);
  }
};

}  // namespace

void weldByPosition(TriangleMesh& mesh) {
  std::unordered_map<std::array<std::uint32_t, 3>, std::uint32_t, PositionHash> index;
  index.reserve(mesh.positions.size());
  std::vector<glm::vec3> welded;
  std::vector<std::uint32_t> remap(mesh.positions.size());
  for (std::size_t k = 0; k < mesh.positions.size(); ++k) {
    const auto [it, added] = index.try_emplace(bitsOf(mesh.positions[k]), std::uint32_t(welded.size()));
    if (added) welded.push_back(mesh.positions[k]);
    remap[k] = it->second;
  }
  for (std::uint32_t& i : mesh.indices) i = remap[i];
  mesh.positions = std::move(welded);
}

Status writeObj(const std::string& path, TriangleMesh mesh) {
  if (auto st = checkOutputPath(path); !st) return st;
  weldByPosition(mesh);
  std::string buf = fmt::format("# krajina mesh: {} vertices, {} triangles\n", mesh.positions.size(),
                                mesh.indices.size() / 3);
  for (const glm::vec3& p : mesh.positions)
    fmt::format_to(std::back_inserter(buf), "v {} {} {}\n", p.x, p.y, p.z);
  for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3)
    fmt::format_to(std::back_inserter(buf), "f {} {} {}\n", mesh.indices[k] + 1, mesh.indices[k + 1] + 1,
                   mesh.indices[k + 2] + 1);
  return writeWholeFile(path, buf);
}

}  // namespace krajina
