#include "krajina/core/lod_checks.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include <glm/vec4.hpp>

namespace krajina {
namespace {

// A uniform grid over x/z, each cell listing the items whose bounding box touches it.
class XzGrid {
 public:
  XzGrid(float lo_x, float lo_z, float hi_x, float hi_z, std::size_t items) {
    lo_x_ = lo_x, lo_z_ = lo_z;
    const float ex = std::max(hi_x - lo_x, 1e-3f), ez = std::max(hi_z - lo_z, 1e-3f);
    const double cells = std::max<double>(1.0, double(items));
    n_ = std::clamp(int(std::sqrt(cells)), 1, 2048);
    cell_x_ = ex / float(n_), cell_z_ = ez / float(n_);
    cells_.resize(std::size_t(n_) * n_);
  }
  void insert(std::uint32_t item, float x0, float z0, float x1, float z1) {
    const int i0 = cx(x0), i1 = cx(x1), j0 = cz(z0), j1 = cz(z1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) cells_[std::size_t(j) * n_ + i].push_back(item);
  }
  const std::vector<std::uint32_t>& at(float x, float z) const {
    return cells_[std::size_t(cz(z)) * n_ + cx(x)];
  }

 private:
  int cx(float x) const { return std::clamp(int((x - lo_x_) / cell_x_), 0, n_ - 1); }
  int cz(float z) const { return std::clamp(int((z - lo_z_) / cell_z_), 0, n_ - 1); }
  float lo_x_, lo_z_, cell_x_, cell_z_;
  int n_;
  std::vector<std::vector<std::uint32_t>> cells_;
};

struct Bounds {
  float lo_x = 1e30f, lo_z = 1e30f, hi_x = -1e30f, hi_z = -1e30f;
  void add(const glm::vec3& p) {
    lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_z = std::min(lo_z, p.z),
    hi_z = std::max(hi_z, p.z);
  }
};

float cross2(float ax, float az, float bx, float bz) {
  return ax * bz - az * bx;
}

}  // namespace

WatertightReport checkWatertight(TriangleMesh mesh, const Heightfield& field, bool cull_outline_ok) {
  weldByPosition(mesh);
  WatertightReport r;
  r.triangles = mesh.indices.size() / 3;
  const auto& p = mesh.positions;
  std::unordered_map<std::uint64_t, std::uint32_t> edge_use;
  edge_use.reserve(mesh.indices.size());
  auto key = [](std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
  };
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    const float area = cross2(p[b].x - p[a].x, p[b].z - p[a].z, p[c].x - p[a].x, p[c].z - p[a].z);
    if (std::abs(area) < 1e-9f) ++r.degenerate;
    ++edge_use[key(a, b)], ++edge_use[key(b, c)], ++edge_use[key(c, a)];
  }
  const float ex = field.extentX(), ez = field.extentZ(), eps = 1e-3f * field.spacing();
  auto on_outline = [&](const glm::vec3& v) {
    return std::abs(v.x) < eps || std::abs(v.z) < eps || std::abs(v.x - ex) < eps || std::abs(v.z - ez) < eps;
  };
  for (const auto& [k, uses] : edge_use) {
    const auto a = std::uint32_t(k >> 32), b = std::uint32_t(k & 0xffffffffu);
    if (uses >= 3) {
      ++r.nonManifoldEdges;
    } else if (uses == 1) {
      const bool outline = on_outline(p[a]) && on_outline(p[b]) &&
                           (std::abs(p[a].x - p[b].x) < eps || std::abs(p[a].z - p[b].z) < eps);
      if (outline || cull_outline_ok)
        ++r.borderEdges;
      else
        ++r.openEdges;
    }
  }
  // T-junctions: a vertex inside (not at the end of) an edge, in x/z. Buckets keep it near-linear.
  Bounds bounds;
  for (const auto& v : p) bounds.add(v);
  XzGrid grid(bounds.lo_x, bounds.lo_z, bounds.hi_x, bounds.hi_z, p.size());
  for (std::uint32_t v = 0; v < p.size(); ++v) grid.insert(v, p[v].x, p[v].z, p[v].x, p[v].z);
  for (const auto& [k, uses] : edge_use) {
    const auto a = std::uint32_t(k >> 32), b = std::uint32_t(k & 0xffffffffu);
    const glm::vec3 &pa = p[a], &pb = p[b];
    const float len2 = (pb.x - pa.x) * (pb.x - pa.x) + (pb.z - pa.z) * (pb.z - pa.z);
    if (len2 <= 0.0f) continue;
    // Walk the cells along the edge by sampling it at cell-sized steps.
    const int steps = 1 + int(std::sqrt(len2) / std::max(1e-3f, field.spacing() * 0.5f));
    std::vector<std::uint32_t> seen;
    for (int s = 0; s <= steps; ++s) {
      const float t = float(s) / float(steps);
      for (std::uint32_t v : grid.at(pa.x + t * (pb.x - pa.x), pa.z + t * (pb.z - pa.z))) {
        if (v == a || v == b || std::find(seen.begin(), seen.end(), v) != seen.end()) continue;
        seen.push_back(v);
        const glm::vec3& pv = p[v];
        const float along = ((pv.x - pa.x) * (pb.x - pa.x) + (pv.z - pa.z) * (pb.z - pa.z)) / len2;
        if (along <= 1e-4f || along >= 1.0f - 1e-4f) continue;
        const float off = cross2(pb.x - pa.x, pb.z - pa.z, pv.x - pa.x, pv.z - pa.z) / std::sqrt(len2);
        if (std::abs(off) < eps) ++r.tJunctions;
      }
    }
  }
  return r;
}

ScreenErrorReport measureScreenSpaceError(const Heightfield& field, const TriangleMesh& mesh,
                                          const View& view, int stride) {
  ScreenErrorReport r;
  const auto& p = mesh.positions;
  Bounds bounds;
  for (const auto& v : p) bounds.add(v);
  if (p.empty()) return r;
  const std::size_t tris = mesh.indices.size() / 3;
  XzGrid grid(bounds.lo_x, bounds.lo_z, bounds.hi_x, bounds.hi_z, tris);
  for (std::uint32_t t = 0; t < tris; ++t) {
    Bounds b;
    for (int k = 0; k < 3; ++k) b.add(p[mesh.indices[3 * t + k]]);
    grid.insert(t, b.lo_x, b.lo_z, b.hi_x, b.hi_z);
  }
  const glm::dvec3 eye = view.position_m;
  const float half_h = 0.5f * float(view.viewportHeight_px);
  auto project = [&](double x, double y, double z, glm::vec3& ndc) {
    const glm::vec4 c =
        view.viewProjectionRelative * glm::vec4(float(x - eye.x), float(y - eye.y), float(z - eye.z), 1);
    if (c.w <= 1e-4f) return false;
    ndc = glm::vec3(c) / c.w;
    return true;
  };
  double sum = 0.0;
  stride = std::max(stride, 1);
  for (int j = 0; j < field.height(); j += stride)
    for (int i = 0; i < field.width(); i += stride) {
      const float x = float(i) * field.spacing(), z = float(j) * field.spacing(), h = field.at(i, j);
      glm::vec3 ndc_true;
      if (!project(x, h, z, ndc_true) || std::abs(ndc_true.x) > 1 || std::abs(ndc_true.y) > 1 ||
          ndc_true.z > 1)
        continue;
      // The mesh height under (x, z): barycentric interpolation in the triangle that contains it.
      bool found = false;
      float mesh_h = 0.0f;
      for (std::uint32_t t : grid.at(x, z)) {
        const glm::vec3 &a = p[mesh.indices[3 * t]], &b = p[mesh.indices[3 * t + 1]],
                        &c = p[mesh.indices[3 * t + 2]];
        const float d = cross2(b.x - a.x, b.z - a.z, c.x - a.x, c.z - a.z);
        if (std::abs(d) < 1e-12f) continue;
        const float u = cross2(x - a.x, z - a.z, c.x - a.x, c.z - a.z) / d;
        const float v = cross2(b.x - a.x, b.z - a.z, x - a.x, z - a.z) / d;
        const float tol = -1e-5f;
        if (u < tol || v < tol || u + v > 1.0f - tol) continue;
        mesh_h = a.y + u * (b.y - a.y) + v * (c.y - a.y);
        found = true;
        break;
      }
      if (!found) {
        ++r.uncovered;
        continue;
      }
      glm::vec3 ndc_mesh;
      if (!project(x, mesh_h, z, ndc_mesh)) continue;
      const double err = std::abs(double(ndc_true.y - ndc_mesh.y)) * half_h;
      r.maxErrorPx = std::max(r.maxErrorPx, err);
      sum += err;
      ++r.samples;
    }
  r.meanErrorPx = r.samples ? sum / double(r.samples) : 0.0;
  return r;
}

}  // namespace krajina
