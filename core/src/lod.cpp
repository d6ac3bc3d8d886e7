#include <algorithm>
#include <cstdint>
#include <unordered_map>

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
  // The frame's own mesh is drawn as it is.
  const auto base = std::uint32_t(out.positions.size());
  out.positions.insert(out.positions.end(), list.positions.begin(), list.positions.end());
  for (const std::uint32_t v : list.indices) out.indices.push_back(base + v);
  const StaticMesh* mesh = staticMesh();
  if (!mesh) return;
  // Copy the vertices each range uses, once per range (ranges may morph the same vertex differently; weld by
  // position afterwards where one surface is wanted).
  std::unordered_map<std::uint32_t, std::uint32_t> remap;
  for (const DrawRange& r : list.ranges) {
    remap.clear();
    for (std::uint32_t k = r.firstIndex; k < r.firstIndex + r.indexCount; ++k) {
      const auto v = std::uint32_t(std::int64_t(mesh->indices[k]) + r.baseVertex);
      const auto [it, added] = remap.try_emplace(v, std::uint32_t(out.positions.size()));
      if (added) {
        glm::vec3 pos = mesh->positions[v];
        if (!mesh->morphDelta_m.empty()) pos.y -= r.morph * mesh->morphDelta_m[v];
        out.positions.push_back(pos);
      }
      out.indices.push_back(it->second);
    }
  }
}

std::vector<std::string> lodMethodNames() {
  return {"reference", "geomipmap", "cdlod", "rings", "roam", "clipmap", "rustic"};
}

Result<std::unique_ptr<LodMethod>> makeLodMethod(std::string_view name) {
  if (name == "reference") return makeReferenceLod();
  if (name == "geomipmap") return makeGeoMipMapLod();
  if (name == "cdlod") return makeCdlodLod();
  if (name == "rings") return makeRingsLod();
  if (name == "roam") return makeRoamLod();
  if (name == "clipmap") return makeClipmapLod();
  if (name == "rustic") return makeRusticLod();
  std::string known;
  for (const auto& n : lodMethodNames()) known += (known.empty() ? "" : ", ") + n;
  return Error{fmt::format("unknown LOD method '{}' (known: {})", name, known)};
}

}  // namespace krajina
