// The far field's CPU parts (far_field.h).
#include "krajina/core/far_field.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace krajina {

std::size_t cullInsideHole(DrawList& list, const FarFieldHole& hole, float margin_m, const CdlodLod& method) {
  const FarFieldHole inner{hole.lo + margin_m, hole.hi - margin_m};
  if (inner.lo.x >= inner.hi.x || inner.lo.y >= inner.hi.y || list.instances.empty()) return 0;
  std::size_t dropped = 0;
  std::vector<GridInstance> kept;
  kept.reserve(list.instances.size());
  for (GridInstance g : list.instances) {
    const float half = 0.5f * g.size_m;
    for (std::uint32_t q = 0; q < 4; ++q) {
      if (!(g.quadrantMask & (1u << q))) continue;
      const glm::vec2 lo = g.origin_m + glm::vec2(float(q & 1u) * half, float(q >> 1) * half);
      if (inner.contains(lo, lo + half)) {
        g.quadrantMask &= ~(1u << q);
        g.coarseMask &= ~(0xFu << (4 * q));  // the quadrant's four sub-blocks
        ++dropped;
      }
    }
    if (g.quadrantMask & 0xFu) kept.push_back(g);
  }
  if (dropped == 0) return 0;
  list.instances = std::move(kept);
  method.recount(list);
  return dropped;
}

FarFieldDrop farFieldDrop(float coarse_spacing_m, double error_px, double fov_y_deg, int height_px) {
  const double per_px =
      2.0 * std::tan(0.5 * fov_y_deg * 3.14159265358979323846 / 180.0) / double(std::max(1, height_px));
  return {coarse_spacing_m, float(2.0 * std::max(0.0, error_px) * per_px), coarse_spacing_m};
}

float coarseLevelError_m(const Heightfield& fine, glm::dvec2 fine_origin_m, const Heightfield& coarse,
                         glm::dvec2 coarse_origin_m) {
  float worst = 0.0f;
  const double cs = coarse.spacing();
  const double cx1 = double(coarse.width() - 1) * cs, cz1 = double(coarse.height() - 1) * cs;
  for (int j = 0; j < fine.height(); ++j) {
    for (int i = 0; i < fine.width(); ++i) {
      const double x = fine_origin_m.x + double(i) * fine.spacing() - coarse_origin_m.x;
      const double z = fine_origin_m.y + double(j) * fine.spacing() - coarse_origin_m.y;
      if (x < 0.0 || z < 0.0 || x > cx1 || z > cz1) continue;
      worst = std::max(worst, std::abs(fine.at(i, j) - coarse.sampleBilinear(float(x), float(z))));
    }
  }
  return worst;
}

double farFieldFogDensity(double edge_m) {
  return std::log(5.0) / std::max(1.0, edge_m);
}

}  // namespace krajina
