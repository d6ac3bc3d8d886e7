#include <algorithm>
#include <cstdint>

#include <fmt/format.h>

#include "lod_methods.h"

namespace krajina {

View View::fromCamera(const Camera& camera, int viewport_width_px, int viewport_height_px, bool cull) {
  View v;
  v.position_m = camera.position_m;
  v.viewportWidth_px = std::max(1, viewport_width_px);
  v.viewportHeight_px = std::max(1, viewport_height_px);
  v.viewProjectionRelative =
      camera.viewProjectionRelative(float(v.viewportWidth_px) / float(v.viewportHeight_px));
  v.frustumRelative = Frustum::fromViewProjection(v.viewProjectionRelative);
  v.fovY_rad = float(camera.fovY_deg * 3.14159265358979323846 / 180.0);
  v.cull = cull;
  return v;
}

void LodMethod::drawnTriangles(const View& /*view*/, const DrawList& list, TriangleMesh& out) const {
  const StaticMesh* mesh = staticMesh();
  if (!mesh) return;
  // Copy only the vertices the ranges use, in first-use order.
  std::vector<std::uint32_t> remap(mesh->positions.size(), UINT32_MAX);
  for (const DrawRange& r : list.ranges)
    for (std::uint32_t k = r.firstIndex; k < r.firstIndex + r.indexCount; ++k) {
      std::uint32_t& slot = remap[mesh->indices[k]];
      if (slot == UINT32_MAX) {
        slot = std::uint32_t(out.positions.size());
        out.positions.push_back(mesh->positions[mesh->indices[k]]);
      }
      out.indices.push_back(slot);
    }
}

std::vector<std::string> lodMethodNames() {
  return {"reference"};
}

Result<std::unique_ptr<LodMethod>> makeLodMethod(std::string_view name) {
  if (name == "reference") return makeReferenceLod();
  std::string known;
  for (const auto& n : lodMethodNames()) known += (known.empty() ? "" : ", ") + n;
  return Error{fmt::format("unknown LOD method '{}' (known: {})", name, known)};
}

}  // namespace krajina
