// Geometry clipmaps (clipmap.h): the layout, the level corners, the error bound and the static mesh.
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_set>

#include <fmt/format.h>

#include "krajina/core/clipmap.h"

namespace krajina {

Result<ClipmapLayout> makeClipmapLayout(int ring_size, int terrain_extent_samples) {
  const int n = ring_size;
  if (n < kClipmapMinRingSize || n > kClipmapMaxRingSize || ((n + 1) & n) != 0)
    return Error{
        fmt::format("clipmap: ring size {} is not 2^k - 1 between {} and {} (15, 31, 63, 127, 255, "
                    "511 or 1023)",
                    n, kClipmapMinRingSize, kClipmapMaxRingSize)};
  ClipmapLayout l;
  l.ringSize = n;
  const int h = l.half();
  l.transitionWidth = std::max(1, std::min((n - 1) / 10, (h - 5) / 2));
  const double reach = 1.125 * double(std::max(terrain_extent_samples, 1));
  l.levels = 2;
  while (double(h - 1) * std::ldexp(1.0, l.levels - 1) < reach && l.levels < 24) ++l.levels;
  return l;
}

ClipmapOrigins clipmapOrigins(const ClipmapLayout& layout, glm::dvec2 camera_samples) {
  ClipmapOrigins o;
  const int h = layout.half(), m = (layout.ringSize + 1) / 4;
  o.corner.resize(std::size_t(layout.levels));
  o.trim.assign(std::size_t(layout.levels), glm::ivec2(0));
  for (int a = 0; a < 2; ++a)
    o.corner[0][a] = 2 * int(std::floor((camera_samples[a] - double(h)) / 2.0 + 0.5));
  for (std::size_t l = 1; l < o.corner.size(); ++l)
    for (int a = 0; a < 2; ++a) {
      const int half_corner = o.corner[l - 1][a] / 2;  // even: exact
      int c = half_corner - m;
      if ((c & 1) != 0) ++c, o.trim[l][a] = 1;  // the gap beside the finer level on the high side
      o.corner[l][a] = c;
    }
  return o;
}

float clipmapErrorBoundPx(const ClipmapLayout& layout, const RingErrorProfile& profile, float spacing_m,
                          float projection_scale_px) {
  const double h = layout.half(), w = layout.transitionWidth;
  auto delta = [&](int l) {
    return std::size_t(l) < profile.levelError_m.size() ? double(profile.levelError_m[std::size_t(l)]) : 0.0;
  };
  auto eps = [&](int l) {
    return std::size_t(l) < profile.morphDelta_m.size() ? double(profile.morphDelta_m[std::size_t(l)]) : 0.0;
  };
  double worst = 0.0;  // metres of error per metre of distance
  for (int l = 1; l < layout.levels; ++l) {
    const double s = std::ldexp(1.0, l - 1) * spacing_m;  // a level-(l−1) cell in metres
    worst = std::max({worst, delta(l) / ((h - 1.0) * s), (delta(l - 1) + eps(l)) / ((h - 1.0 - w) * s),
                      (delta(l) + eps(l) / w) / ((h - 2.0) * s)});
  }
  return float(worst * projection_scale_px);
}

// ---- The static mesh ----

namespace {

struct Tri {
  std::uint32_t v[3];
  int block;
};

}  // namespace

ClipmapMesh buildClipmapMesh(int ring_size, int blocks) {
  const int n = ring_size, m = (n + 1) / 4, cells = n - 1;
  blocks = std::clamp(blocks, 1, cells);
  ClipmapMesh mesh;
  mesh.ringSize = n;
  mesh.local.resize(std::size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) mesh.local[std::size_t(j) * n + i] = {i, j};
  auto id = [&](int i, int j) {
    return std::uint32_t(j * n + i);
  };
  auto block_of = [&](int ci, int cj) {
    const int bi = std::min(blocks - 1, ci * blocks / cells), bj = std::min(blocks - 1, cj * blocks / cells);
    return bj * blocks + bi;
  };
  // Counter-clockwise seen from above (the reference's (i,j) -> (i,j+1) -> (i+1,j)): cross2 in x/z < 0.
  auto tri = [&](std::vector<Tri>& out, glm::ivec2 a, glm::ivec2 b, glm::ivec2 c) {
    const int cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (cross > 0) std::swap(b, c);
    const glm::ivec2 centre = (a + b + c) / 3;
    out.push_back({{id(a.x, a.y), id(b.x, b.y), id(c.x, c.y)},
                   block_of(std::min(centre.x, cells - 1), std::min(centre.y, cells - 1))});
  };
  auto cell = [&](std::vector<Tri>& out, int i, int j) {
    const glm::ivec2 p00{i, j}, p10{i + 1, j}, p01{i, j + 1}, p11{i + 1, j + 1};
    if (((i + j) & 1) == 0) {  // the union jack of rings.h: even cells along (0,0)–(1,1)
      tri(out, p00, p10, p11), tri(out, p00, p11, p01);
    } else {
      tri(out, p00, p10, p01), tri(out, p10, p11, p01);
    }
  };
  auto emit = [&](std::vector<Tri>& tris, ClipmapPart part, int trim) {
    std::stable_sort(tris.begin(), tris.end(), [](const Tri& a, const Tri& b) { return a.block < b.block; });
    for (std::size_t k = 0; k < tris.size();) {
      ClipmapSection s;
      s.part = part;
      s.trim = trim;
      s.firstIndex = std::uint32_t(mesh.indices.size());
      s.lo = glm::ivec2(n), s.hi = glm::ivec2(-1);
      std::unordered_set<std::uint32_t> used;
      const int b = tris[k].block;
      for (; k < tris.size() && tris[k].block == b; ++k)
        for (std::uint32_t v : tris[k].v) {
          mesh.indices.push_back(v);
          used.insert(v);
          s.lo = glm::min(s.lo, mesh.local[v]), s.hi = glm::max(s.hi, mesh.local[v]);
        }
      s.indexCount = std::uint32_t(mesh.indices.size()) - s.firstIndex;
      s.vertexCount = std::uint32_t(used.size());
      mesh.sections.push_back(s);
    }
  };
  auto in_hole = [&](int i, int j) {
    return i >= m - 1 && i < 3 * m - 1 && j >= m - 1 && j < 3 * m - 1;
  };
  auto outer = [&](int i, int j) {
    return i == 0 || j == 0 || i == cells - 1 || j == cells - 1;
  };
  std::vector<Tri> tris;

  // Outer row, stitched: per side, a fan per pair of cells over the outline's even vertices.
  for (int side = 0; side < 4; ++side) {
    auto at = [&](int t, int d) -> glm::ivec2 {
      switch (side) {
        case 0:
          return {t, d};
        case 1:
          return {t, cells - d};
        case 2:
          return {d, t};
        default:
          return {cells - d, t};
      }
    };
    const int pairs = cells / 2;
    for (int a = 0; a < pairs; ++a) {
      tri(tris, at(2 * a, 0), at(2 * a + 2, 0), at(2 * a + 1, 1));
      if (a + 1 < pairs) {
        tri(tris, at(2 * a + 2, 0), at(2 * a + 2, 1), at(2 * a + 1, 1));
        tri(tris, at(2 * a + 2, 0), at(2 * a + 3, 1), at(2 * a + 2, 1));
      }
    }
  }
  emit(tris, ClipmapPart::OuterStitched, 0);
  tris.clear();
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i)
      if (outer(i, j)) cell(tris, i, j);
  emit(tris, ClipmapPart::OuterPlain, 0);
  tris.clear();
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i)
      if (!outer(i, j) && !in_hole(i, j)) cell(tris, i, j);
  emit(tris, ClipmapPart::Ring, 0);
  tris.clear();
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i)
      if (in_hole(i, j)) cell(tris, i, j);
  emit(tris, ClipmapPart::Hole, 0);
  for (int t = 0; t < 4; ++t) {
    // The finer level covers [f, f + 2m − 1) on each axis, f = m (gap low) or m − 1 (gap high).
    const int fx = (t & 1) ? m - 1 : m, fz = (t & 2) ? m - 1 : m;
    tris.clear();
    for (int j = m - 1; j < 3 * m - 1; ++j)
      for (int i = m - 1; i < 3 * m - 1; ++i)
        if (!(i >= fx && i < fx + 2 * m - 1 && j >= fz && j < fz + 2 * m - 1)) cell(tris, i, j);
    emit(tris, ClipmapPart::Trim, t);
  }
  return mesh;
}

}  // namespace krajina
