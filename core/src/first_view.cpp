// The first view of any terrain: the rule is written in first_view.h.
#include "krajina/core/first_view.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace krajina {
namespace {

constexpr int kCellsAlongLongerSide = 16;
constexpr double kMargin = 1.3;
constexpr double kGoodCoverage = 0.9;
constexpr double kFogOpticalDepthOverExtent = 0.8;
constexpr double kAerialPhysicalUpTo_m = 30000.0;

// Per-cell height range over a coarse grid of square cells. At most ~4 M samples are read (a stride on
// bigger maps), so a 16k² map costs as much as a 2k² one.
struct CellGrid {
  int nx = 0, nz = 0;
  double cell_m = 0.0;
  std::vector<float> lo, hi;
};

CellGrid cellRanges(const Heightfield& field) {
  CellGrid g;
  const double longer = std::max(field.extentX(), field.extentZ());
  g.cell_m = longer / kCellsAlongLongerSide;
  g.nx = std::max(1, int(std::ceil(field.extentX() / g.cell_m - 1e-9)));
  g.nz = std::max(1, int(std::ceil(field.extentZ() / g.cell_m - 1e-9)));
  g.lo.assign(std::size_t(g.nx) * std::size_t(g.nz), std::numeric_limits<float>::infinity());
  g.hi.assign(g.lo.size(), -std::numeric_limits<float>::infinity());
  const double samples = double(field.width()) * double(field.height());
  const int stride = std::max(1, int(std::sqrt(samples / 4e6)));
  for (int j = 0; j < field.height(); j += stride) {
    const int cz = std::min(g.nz - 1, int(double(j) * field.spacing() / g.cell_m));
    for (int i = 0; i < field.width(); i += stride) {
      const int cx = std::min(g.nx - 1, int(double(i) * field.spacing() / g.cell_m));
      const std::size_t c = std::size_t(cz) * std::size_t(g.nx) + std::size_t(cx);
      const float h = field.at(i, j);
      g.lo[c] = std::min(g.lo[c], h);
      g.hi[c] = std::max(g.hi[c], h);
    }
  }
  return g;
}

struct Area {
  double x0_m, z0_m, side_m;  // north-west corner and side
  float lo, hi;
};

// The window of w × w cells whose heights span most; ties go to the window nearer the map's centre.
Area mostRelief(const Heightfield& field, const CellGrid& g) {
  const int w = std::max(1, kCellsAlongLongerSide / 4);
  const int wx = std::min(w, g.nx), wz = std::min(w, g.nz);
  Area best{0, 0, 0, 0, 0};
  double best_relief = -1.0, best_off_centre = 0.0;
  for (int z0 = 0; z0 + wz <= g.nz; ++z0) {
    for (int x0 = 0; x0 + wx <= g.nx; ++x0) {
      float lo = std::numeric_limits<float>::infinity(), hi = -lo;
      for (int z = z0; z < z0 + wz; ++z)
        for (int x = x0; x < x0 + wx; ++x) {
          const std::size_t c = std::size_t(z) * std::size_t(g.nx) + std::size_t(x);
          lo = std::min(lo, g.lo[c]);
          hi = std::max(hi, g.hi[c]);
        }
      if (!(hi >= lo)) continue;  // cells with no sample read (stride)
      const double relief = double(hi) - double(lo);
      const double off_centre = std::hypot((x0 + 0.5 * wx) * g.cell_m - 0.5 * field.extentX(),
                                           (z0 + 0.5 * wz) * g.cell_m - 0.5 * field.extentZ());
      if (relief > best_relief || (relief == best_relief && off_centre < best_off_centre)) {
        best_relief = relief;
        best_off_centre = off_centre;
        best = {x0 * g.cell_m, z0 * g.cell_m, std::max(wx, wz) * g.cell_m, lo, hi};
      }
    }
  }
  best.side_m = std::min(best.side_m, double(std::max(field.extentX(), field.extentZ())));
  return best;
}

// The highest terrain under a disc of `radius_m` around (x, z), on a 5 × 5 pattern.
float highestAround(const Heightfield& field, double x, double z, double radius_m) {
  float h = -std::numeric_limits<float>::infinity();
  for (int dj = -2; dj <= 2; ++dj)
    for (int di = -2; di <= 2; ++di)
      h = std::max(h, field.sampleBilinear(float(x + di * radius_m / 2), float(z + dj * radius_m / 2)));
  return h;
}

bool rayHitsTerrain(const Heightfield& field, glm::dvec3 origin, glm::dvec3 dir) {
  const double ex = field.extentX(), ez = field.extentZ();
  const double lo = field.minHeight(), hi = field.maxHeight();
  const double min_step = 0.5 * field.spacing();
  const double t_max = 4.0 * std::hypot(ex, ez) + std::abs(origin.y - lo);
  double t = 0.0;
  for (int step = 0; step < 4000 && t < t_max; ++step) {
    const glm::dvec3 p = origin + t * dir;
    const bool inside = p.x >= 0.0 && p.x <= ex && p.z >= 0.0 && p.z <= ez;
    const double ground = inside ? field.sampleBilinear(float(p.x), float(p.z)) : hi;
    const double above = p.y - ground;
    if (inside && above <= 0.0) return true;
    if (p.y < lo && dir.y <= 0.0) return false;  // under the lowest terrain, off the map: missed it
    if (p.y > hi && dir.y >= 0.0) return false;  // above the highest, rising
    t += std::max(min_step, 0.5 * std::abs(above));
  }
  return false;
}

}  // namespace

namespace {

// Coverage of the whole frame and of its lower half (where a miss is the map's edge, not the sky).
struct Coverage {
  double whole = 0.0, lower_half = 0.0;
};

Coverage coverageOf(const Heightfield& field, const Camera& camera, double aspect, int cols, int rows) {
  Coverage c;
  if (field.empty() || cols < 1 || rows < 1) return c;
  const glm::dvec3 f = camera.forward(), r = camera.right(), u = camera.up();
  const double ty = std::tan(glm::radians(camera.fovY_deg) * 0.5), tx = ty * aspect;
  int hits = 0, lower_hits = 0, lower = 0;
  for (int j = 0; j < rows; ++j) {
    const double v = 1.0 - 2.0 * (j + 0.5) / rows;
    for (int i = 0; i < cols; ++i) {
      const double s = 2.0 * (i + 0.5) / cols - 1.0;
      const bool hit = rayHitsTerrain(field, camera.position_m, glm::normalize(f + s * tx * r + v * ty * u));
      hits += hit ? 1 : 0;
      if (v < 0.0) lower_hits += hit ? 1 : 0, ++lower;
    }
  }
  c.whole = double(hits) / double(cols * rows);
  c.lower_half = lower > 0 ? double(lower_hits) / double(lower) : 1.0;
  return c;
}

}  // namespace

double terrainCoverage(const Heightfield& field, const Camera& camera, double aspect, int cols, int rows) {
  return coverageOf(field, camera, aspect, cols, rows).whole;
}

double aerialDistanceScaleForExtent(const Heightfield& field) {
  const double longer = std::max(field.extentX(), field.extentZ());
  return field.empty() || !(longer > kAerialPhysicalUpTo_m) ? 1.0 : kAerialPhysicalUpTo_m / longer;
}

double fogDensityForExtent(const Heightfield& field) {
  const double longer = std::max(field.extentX(), field.extentZ());
  return field.empty() || !(longer > 0.0) ? 0.0 : kFogOpticalDepthOverExtent / longer;
}

namespace {
// Rule 3's lift: the camera clears the terrain below it by 2 % of its distance to the target.
void clearTheGround(const Heightfield& field, double distance, Camera& c) {
  const double floor = double(highestAround(field, c.position_m.x, c.position_m.z, 0.05 * distance));
  c.position_m.y = std::max(c.position_m.y, floor + 0.02 * distance);
}
}  // namespace

Camera firstViewFacing(const Heightfield& field, const FirstView& view, double yaw_deg, double pitch_deg) {
  Camera c = view.camera;
  c.yaw_deg = yaw_deg;
  c.pitch_deg = pitch_deg;
  c.position_m = view.target_m - view.distance_m * c.forward();
  if (!field.empty()) clearTheGround(field, view.distance_m, c);
  return c;
}

FirstView firstView(const Heightfield& field, double aspect) {
  FirstView best;
  if (field.empty() || !(std::max(field.extentX(), field.extentZ()) > 0.0)) return best;
  const CellGrid grid = cellRanges(field);
  const Area area = mostRelief(field, grid);
  const double tx = std::clamp(area.x0_m + 0.5 * area.side_m, 0.0, double(field.extentX()));
  const double tz = std::clamp(area.z0_m + 0.5 * area.side_m, 0.0, double(field.extentZ()));
  const glm::dvec3 target(tx, 0.5 * (double(area.lo) + double(area.hi)), tz);
  best.target_m = target;
  best.relief_m = double(area.hi) - double(area.lo);

  Camera base;
  const double half_h = std::atan(std::tan(glm::radians(base.fovY_deg) * 0.5) * aspect);
  const double distance = kMargin * 0.5 * area.side_m / std::tan(half_h);
  best.distance_m = distance;
  // Cameras above the map first (one outside it sees the map's edge below it); outside only if none is.
  constexpr std::array<double, 3> kPitches = {-25.0, -35.0, -45.0};
  best.coverage = -1.0;
  double best_score = -1.0;
  for (const bool want_inside : {true, false}) {
    for (double pitch : kPitches) {
      for (int k = 0; k < 8; ++k) {
        Camera c = base;
        c.yaw_deg = 45.0 * k;
        c.pitch_deg = pitch;
        c.position_m = target - distance * c.forward();
        const bool inside = c.position_m.x >= 0.0 && c.position_m.x <= field.extentX() &&
                            c.position_m.z >= 0.0 && c.position_m.z <= field.extentZ();
        if (inside != want_inside) continue;
        clearTheGround(field, distance, c);
        const Coverage cov = coverageOf(field, c, aspect, 24, 14);
        // Ranked by the lower half first (the map's edge in the foreground is the worst flaw), then the
        // whole.
        const double score = cov.lower_half * 2.0 + cov.whole;
        if (score > best_score) {
          best.camera = c;
          best.coverage = cov.whole;
          best_score = score;
        }
        if (cov.whole >= kGoodCoverage && cov.lower_half >= 1.0) return best;
      }
    }
    if (best.coverage >= 0.0) return best;  // the best camera above the map
  }
  return best;
}

}  // namespace krajina
