// RUSTiC's clusters (rustic.h): the library shape, the cluster errors E_c and the CPU twin of
// terrain_clusters.vert.
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "krajina/core/rustic.h"

namespace krajina {
namespace {

// ROAM's split applied `levels` times to (a; b0, b1) on the lattice, in the bintree's order.
void subdivide(glm::ivec2 a, glm::ivec2 b0, glm::ivec2 b1, int levels, std::vector<glm::ivec2>& corners) {
  if (levels == 0) {
    corners.insert(corners.end(), {a, b0, b1});
    return;
  }
  const glm::ivec2 c = (b0 + b1) / 2;
  subdivide(c, a, b0, levels - 1, corners);
  subdivide(c, b1, a, levels - 1, corners);
}

}  // namespace

StaticMesh rusticClusterShape(int depth) {
  const int side = 1 << (depth / 2);
  std::vector<glm::ivec2> corners;
  subdivide({0, 0}, {side, 0}, {0, side}, depth, corners);
  StaticMesh shape;
  std::map<std::pair<int, int>, std::uint32_t> index;
  for (const glm::ivec2& p : corners) {
    const auto [it, added] = index.try_emplace({p.x, p.y}, std::uint32_t(shape.positions.size()));
    if (added) shape.positions.emplace_back(float(p.x), 0.0f, float(p.y));
    shape.indices.push_back(it->second);
  }
  return shape;
}

namespace {

// The largest |h − plane| over the samples of the flat triangle (a; b0, b1), boundary included.
float triangleError(const Heightfield& field, glm::ivec2 a, glm::ivec2 b0, glm::ivec2 b1) {
  const glm::ivec2 du = b0 - a, dv = b1 - a;
  const long long det = static_cast<long long>(du.x) * dv.y - static_cast<long long>(du.y) * dv.x;
  const long long sign = det > 0 ? 1 : -1, area = det * sign;
  const float ha = field.at(a.x, a.y), hu = field.at(b0.x, b0.y) - ha, hv = field.at(b1.x, b1.y) - ha;
  const glm::ivec2 lo = glm::min(a, glm::min(b0, b1)), hi = glm::max(a, glm::max(b0, b1));
  const float inv = 1.0f / float(area);
  float worst = 0.0f;
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) {
      const long long px = x - a.x, py = y - a.y;
      const long long un = (px * dv.y - py * dv.x) * sign, vn = (du.x * py - du.y * px) * sign;
      if (un < 0 || vn < 0 || un + vn > area) continue;
      const float plane = ha + float(un) * inv * hu + float(vn) * inv * hv;
      worst = std::max(worst, std::abs(field.at(x, y) - plane));
    }
  return worst;
}

}  // namespace

void raiseToClusterErrors(RoamErrorMap& map, const Heightfield& field, int depth) {
  const int n = map.levels, size = map.size - 1;
  const std::size_t count = map.entries.size();
  // 1. X: each diamond's exact error as its two flat triangles, for the depths a cluster's triangles have.
  std::vector<float> value(count, 0.0f);
  for (int j = 0; j <= size; ++j)
    for (int i = 0; i <= size; ++i) {
      const RoamDiamond d = roamDiamond(i, j, n);
      if (!d.valid || d.depth < depth) continue;
      float x = 0.0f;
      for (int k = 0; k < d.apexes; ++k) x = std::max(x, triangleError(field, d.apex[k], d.end[0], d.end[1]));
      value[map.index(i, j)] = x;
    }
  auto at = [&](int i, int j) -> float& {
    return value[map.index(i, j)];
  };
  // 2. The max of X `depth` levels down: one level of descent per pass, coarse diamonds first, so a diamond
  // reads its children before they are raised in the same pass (a square at level k reads the edges of level
  // k, an edge the squares of k − 1). Edges: one coordinate an odd multiple of h, the other an even one (the
  // border included); their children, squares of level k − 1, at (i ± h/2, j ± h/2) inside the map.
  auto edgeChildren = [&](int i, int j, int h, auto&& take) {
    for (const int dj : {-h / 2, h / 2})
      for (const int di : {-h / 2, h / 2})
        if (i + di >= 0 && i + di <= size && j + dj >= 0 && j + dj <= size) take(at(i + di, j + dj));
  };
  auto edges = [&](int h, auto&& visit) {
    for (int j = 0; j <= size; j += 2 * h)
      for (int i = h; i < size; i += 2 * h) visit(i, j);
    for (int j = h; j < size; j += 2 * h)
      for (int i = 0; i <= size; i += 2 * h) visit(i, j);
  };
  for (int pass = 0; pass < depth; ++pass)
    for (int k = n - 1; k >= 0; --k) {
      const int h = 1 << k;
      for (int j = h; j < size; j += 2 * h)
        for (int i = h; i < size; i += 2 * h)
          at(i, j) = std::max({at(i - h, j), at(i + h, j), at(i, j - h), at(i, j + h)});
      edges(h, [&](int i, int j) {
        float e = 0.0f;
        if (k > 0) edgeChildren(i, j, h, [&](float c) { e = std::max(e, c); });
        at(i, j) = e;
      });
    }
  // 3. Nested: each diamond at least its children (fine to coarse), so that {p > τ} stays closed under
  // parents (roam.h); then quantized like the bounds (rounded up).
  for (int k = 0; k < n; ++k) {
    const int h = 1 << k;
    if (k > 0)
      edges(h, [&](int i, int j) {
        float& e = at(i, j);
        edgeChildren(i, j, h, [&](float c) { e = std::max(e, c); });
      });
    for (int j = h; j < size; j += 2 * h)
      for (int i = h; i < size; i += 2 * h)
        at(i, j) = std::max({at(i, j), at(i - h, j), at(i + h, j), at(i, j - h), at(i, j + h)});
  }
  const float inv_eq = 1.0f / map.errorQuantum_m;
  for (std::size_t s = 0; s < count; ++s)
    map.entries[s].error =
        value[s] > 0.0f ? std::uint16_t(std::min(65535, int(value[s] * inv_eq + 0.05f) + 1)) : 0;
}

void expandClusters(const Heightfield& field, const StaticMesh& shape, int lattice_side,
                    const std::vector<ClusterInstance>& clusters, TriangleMesh& out) {
  const float spacing = field.spacing();
  for (const ClusterInstance& c : clusters) {
    const auto base = std::uint32_t(out.positions.size());
    const glm::ivec2 du = c.end0 - c.apex, dv = c.end1 - c.apex;
    for (const glm::vec3& p : shape.positions) {
      const glm::ivec2 s = c.apex + (int(p.x) * du + int(p.z) * dv) / lattice_side;
      out.positions.emplace_back(float(s.x) * spacing, field.at(s.x, s.y), float(s.y) * spacing);
    }
    for (const std::uint32_t v : shape.indices) out.indices.push_back(base + v);
  }
}

}  // namespace krajina
