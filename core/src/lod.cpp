#include <algorithm>

#include <fmt/format.h>

#include "lod_methods.h"

namespace krajina {


View View::fromCamera(const Camera& camera, int viewport_width_px, int viewport_height_px, bool cull) {
  View v;
  v.position_m = camera.position_m;
  v.viewportWidth_px = std::max(1, viewport_width_px);
  v.viewportHeight_px = std::max(1, viewport_height_px);
  v.viewProjectionRelative = camera.viewProjectionRelative(float(v.viewportWidth_px) / float(v.viewportHeight_px));
  v.frustumRelative = Frustum::fromViewProjection(v.viewProjectionRelative);
  v.fovY_rad = float(camera.fovY_deg * 3.14159265358979323846 / 180.0);
  v.cull = cull;
  return v;
}

std::vector<std::string> lodMethodNames() { return {"reference"}; }

Result<std::unique_ptr<LodMethod>> makeLodMethod(std::string_view name) {
  if (name == "reference") return makeReferenceLod();
  std::string known;
  for (const auto& n : lodMethodNames()) known += (known.empty() ? "" : ", ") + n;
  return Error{fmt::format("unknown LOD method '{}' (known: {})", name, known)};
}

}  // namespace krajina
