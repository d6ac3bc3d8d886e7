// CDLOD (F. Strugar, "Continuous Distance-Dependent Level of Detail for Rendering Heightmaps", JGT 2009):
// LOD ranges from the screen-space error, quadtree selection with frustum culling and partial nodes
// (§2.2–2.3), the shared grid mesh and the CPU twin of the morphing vertex shader (§2.4). The formulas and
// the reasoning behind the ranges are in krajina/core/cdlod.h.
//
// Sections: [ranges and morph] [vertex] [build] [select] [drawn triangles]
#include "krajina/core/cdlod.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "lod_methods.h"

namespace krajina {
namespace {

constexpr float kMorphEndOfRange = 0.99f;  // morph end / R (cdlod_node_ranges.cpp uses the same)
constexpr float kMorphSnap = 0.995f;       // k at or above it is 1: collapses complete exactly, no slivers
constexpr float kNoMorphRange_m = 1e30f;  // the top level: k = 0 at any distance (finite: mix(·, ·, 0) exact)
constexpr int kMaxLevels = 32;

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

float mix(float a, float b, float w) {
  return a * (1.0f - w) + b * w;  // GLSL's mix, in the same form
}

}  // namespace

// ---- [ranges and morph] ---------------------------------------------------------------------------------

float cdlodPixelsPerMetre(const View& view) {
  const double t = std::tan(0.5 * double(view.fovY_rad));
  const double aspect = double(view.viewportWidth_px) / double(view.viewportHeight_px);
  const double off_axis = std::sqrt(1.0 + t * t) * std::sqrt(1.0 + t * t * (1.0 + aspect * aspect));
  return float(0.5 * double(view.viewportHeight_px) / t * off_axis);
}

float CdlodLod::lambda(const View& view, float error_px) {
  return cdlodPixelsPerMetre(view) / std::max(error_px, 1e-4f);
}

float cdlodMorphK(float distance_m, float morph_start_m, float morph_end_m) {
  const float k = std::clamp((distance_m - morph_start_m) / (morph_end_m - morph_start_m), 0.0f, 1.0f);
  return k >= kMorphSnap ? 1.0f : k;
}

// ---- [vertex] -------------------------------------------------------------------------------------------

glm::vec3 cdlodGridVertex(const Heightfield& field, const GridInstance& node, int grid_quads, int i, int j,
                          const glm::vec3& camera_m, float* morph_k) {
  const float n = float(grid_quads), q = node.size_m / n;
  const float ex = field.extentX(), ez = field.extentZ();
  // Steps 3–8 for grid vertex (gi, gj): k of the even vertex it slides onto.
  auto morph = [&](int gi, int gj) {
    const float fi = float(gi), fj = float(gj), odd_i = float(gi & 1), odd_j = float(gj & 1);
    const float px = node.origin_m.x + fi * q, pz = node.origin_m.y + fj * q;
    // The even vertex this one slides onto; a vertex on or beyond the terrain's edge stays on the edge.
    const float tx = px >= ex ? ex : node.origin_m.x + (fi - odd_i) * q;
    const float tz = pz >= ez ? ez : node.origin_m.y + (fj - odd_j) * q;
    const float d = glm::length(glm::vec3(tx, field.sampleBilinear(tx, tz), tz) - camera_m);
    // The target's place in the node: its grid index over N, or where the terrain's edge cuts the node.
    const float u = px >= ex ? (ex - node.origin_m.x) / node.size_m : (fi - odd_i) / n;
    const float v = pz >= ez ? (ez - node.origin_m.y) / node.size_m : (fj - odd_j) / n;
    const glm::vec4& c = node.morphRange_m;
    const float range = mix(mix(c.x, c.y, u), mix(c.z, c.w, u), v);
    return cdlodMorphK(d, node.morphStartFraction * range, kMorphEndOfRange * range);
  };
  const float fi = float(i), fj = float(j), odd_i = float(i & 1), odd_j = float(j & 1);
  const float px = node.origin_m.x + fi * q, pz = node.origin_m.y + fj * q;
  float k = morph(i, j);
  // Step 8b: a block's centre (odd i and j, inside the terrain) leads its corner's vertices by a quarter of
  // what is left, as far as the block's east and south edge midpoints have morphed.
  if ((i & j & 1) && px < ex && pz < ez) k = cdlodCentreK(k, morph(i + 1, j), morph(i, j + 1));
  if (morph_k) *morph_k = k;
  const float x = px >= ex ? ex : node.origin_m.x + (fi - odd_i * k) * q;
  const float z = pz >= ez ? ez : node.origin_m.y + (fj - odd_j * k) * q;
  return {x, field.sampleBilinear(x, z), z};
}

float cdlodCentreK(float k0, float k_east, float k_south) {
  return k0 + (1.0f - k0) * kCdlodCentreLead * (k_east * k_south);
}

// ---- [build] --------------------------------------------------------------------------------------------

int cdlodAutoGridQuads(int width_samples, int height_samples) {
  const int side = std::max(width_samples, height_samples) - 1;
  if (side <= 4096) return 8;
  return int(std::clamp(std::bit_ceil((unsigned(side) + 255u) / 256u), 8u, 256u));
}

Status CdlodLod::build(const Heightfield& field, const LodConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n =
      config.cdlodGridQuads == 0 ? cdlodAutoGridQuads(field.width(), field.height()) : config.cdlodGridQuads;
  if (n < 4 || n > 256 || !std::has_single_bit(unsigned(n)))
    return Error{fmt::format("cdlod: cdlodGridQuads = {} is neither 0 (auto) nor a power of two in [4, 256]",
                             config.cdlodGridQuads)};
  if (!(config.cdlodMorphFraction >= 0.05f && config.cdlodMorphFraction <= 0.95f))
    return Error{
        fmt::format("cdlod: cdlodMorphFraction = {} is outside [0.05, 0.95]", config.cdlodMorphFraction)};
  if (field.width() < 2 || field.height() < 2) return Error{"cdlod: the heightfield is smaller than 2x2"};
  field_ = &field;
  grid_quads_ = n;
  morph_fraction_ = config.cdlodMorphFraction;

  tree_.build(field, n);
  if (tree_.levelCount() > kMaxLevels) return Error{"cdlod: the terrain needs more than 32 quadtree levels"};
  ranges_.build(field, tree_, morph_fraction_);
  level_error_m_.assign(std::size_t(tree_.levelCount()), 0.0f);
  for (int l = 1; l < tree_.levelCount(); ++l)
    for (int z = 0; z < tree_.nodesZ(l - 1); ++z)
      for (int x = 0; x < tree_.nodesX(l - 1); ++x)
        level_error_m_[std::size_t(l)] = std::max(level_error_m_[std::size_t(l)], ranges_.error(l - 1, x, z));

  // The shared grid, sub-block by sub-block, then each sub-block's coarse run (see the header for the
  // layout).
  mesh_ = {};
  const auto side = std::uint32_t(n + 1);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh_.positions.emplace_back(float(i) / float(n), 0.0f, float(j) / float(n));
  const int m = n / 4;
  for (const int stride : {1, 2}) {
    if (stride == 2 && !cdlodHasCoarseRuns(n)) break;
    for (int sub = 0; sub < 16; ++sub) {
      const int i0 = cdlodSubBlockI(n, sub), j0 = cdlodSubBlockJ(n, sub);
      for (int j = j0; j < j0 + m; j += stride)
        for (int i = i0; i < i0 + m; i += stride) {
          const std::uint32_t a = std::uint32_t(j) * side + std::uint32_t(i), b = a + std::uint32_t(stride),
                              c = a + std::uint32_t(stride) * side, d = c + std::uint32_t(stride);
          mesh_.indices.insert(mesh_.indices.end(), {a, c, b, b, c, d});
        }
    }
  }
  // Distinct vertices per quadrant states (not drawn, or drawn with one of 16 coarse nibbles).
  vertex_table_.assign(std::size_t(17 * 17 * 17 * 17), 0);
  for (std::uint32_t key = 0; key < vertex_table_.size(); ++key) {
    std::uint32_t mask = 0, coarse = 0;
    for (std::uint32_t q = 0, rest = key; q < 4; ++q, rest /= 17)
      if (rest % 17 > 0) mask |= 1u << q, coarse |= (rest % 17 - 1) << (4 * q);
    vertex_table_[key] = countVertices(mask, coarse);
  }
  for (std::uint32_t mask = 0; mask < 16; ++mask) mask_vertices_[mask] = countVertices(mask, 0);

  stats_ = {};
  stats_.vertices = mesh_.positions.size();
  stats_.triangles = std::size_t(2 * n * n);  // the fine grid (the coarse runs are alternatives to it)
  stats_.meshBytes =
      mesh_.bytes() + tree_.bytes() + ranges_.bytes() + vertex_table_.size() * sizeof(std::uint32_t);
  stats_.buildMs = msSince(t0);
  return Ok{};
}

// ---- [select] -------------------------------------------------------------------------------------------

struct CdlodLod::Frame {
  glm::dvec3 camera{0.0};
  const Frustum* frustum = nullptr;
  double extentX = 0.0, extentZ = 0.0;
  float lambda = 1.0f;
  int top = 0;
  std::array<double, kMaxLevels> nodeSize_m{};
};

void CdlodLod::select(const View& view, float error_px, DrawList& out) {
  const auto t0 = std::chrono::steady_clock::now();
  out.clear();
  if (!field_) return;
  Frame frame;
  frame.camera = view.position_m;
  frame.frustum = &view.frustumRelative;
  frame.extentX = field_->extentX(), frame.extentZ = field_->extentZ();
  frame.lambda = lambda(view, error_px);
  frame.top = tree_.levelCount() - 1;
  for (int l = 0; l <= frame.top; ++l)
    frame.nodeSize_m[std::size_t(l)] = double(tree_.nodeQuads(l)) * field_->spacing();
  selectNode(frame, frame.top, 0, 0, !view.cull, out);
  stats_.lastSelectMs = msSince(t0);
}

// Strugar's LODSelect with per-node ranges. Returns false when the camera is beyond the node's keep range
// R̂, so its parent draws that quadrant; true when the node's area is taken care of (drawn here or deeper, or
// outside the frustum). The frustum test comes first (Strugar tests the range first): a node outside the
// frustum needs no quadrant from its parent.
bool CdlodLod::selectNode(const Frame& frame, int level, int x, int z, bool inside, DrawList& out) const {
  const double size = frame.nodeSize_m[std::size_t(level)];
  const double x0 = double(x) * size, z0 = double(z) * size;
  const glm::dvec3& c = frame.camera;
  const glm::vec3 lo(float(x0 - c.x), float(double(tree_.minHeight(level, x, z)) - c.y), float(z0 - c.z));
  const glm::vec3 hi(float(std::min(x0 + size, frame.extentX) - c.x),
                     float(double(tree_.maxHeight(level, x, z)) - c.y),
                     float(std::min(z0 + size, frame.extentZ) - c.z));
  if (!inside) {
    bool all_in = true;
    for (const glm::vec4& p : frame.frustum->planes) {
      const glm::vec3 far_corner(p.x >= 0 ? hi.x : lo.x, p.y >= 0 ? hi.y : lo.y, p.z >= 0 ? hi.z : lo.z);
      if (glm::dot(glm::vec3(p), far_corner) + p.w < 0.0f) return true;  // outside: nothing to draw
      const glm::vec3 near_corner(p.x >= 0 ? lo.x : hi.x, p.y >= 0 ? lo.y : hi.y, p.z >= 0 ? lo.z : hi.z);
      all_in &= glm::dot(glm::vec3(p), near_corner) + p.w >= 0.0f;
    }
    inside = all_in;  // the children need no test
  }
  // Squared distance from the camera (the origin here) to the box.
  const glm::vec3 gap = glm::max(glm::max(lo, -hi), glm::vec3(0.0f));
  const float distance_sq = glm::dot(gap, gap);
  const bool top = level == frame.top;
  if (!top) {
    const float keep = ranges_.keepRange(level, x, z, frame.lambda);
    if (distance_sq > keep * keep) return false;
  }

  // No child can be within its keep range beyond σ·R of this node (the nesting bound: R̂(child) <= σ·R).
  std::uint32_t mask = 0xF;
  const float children_reach =
      top ? INFINITY : ranges_.morphStartFraction(level) * ranges_.range(level, x, z, frame.lambda);
  if (level > 0 && distance_sq <= children_reach * children_reach) {
    mask = 0;
    const int nx = tree_.nodesX(level - 1), nz = tree_.nodesZ(level - 1);
    for (std::uint32_t quadrant = 0; quadrant < 4; ++quadrant) {
      const int cx = 2 * x + int(quadrant & 1), cz = 2 * z + int(quadrant >> 1);
      if (cx >= nx || cz >= nz) continue;  // beyond the terrain
      if (!selectNode(frame, level - 1, cx, cz, inside, out)) mask |= 1u << quadrant;
    }
    if (mask == 0) return true;
  }
  GridInstance node;
  node.origin_m = glm::vec2(float(x0), float(z0));
  node.size_m = float(size);
  node.level = std::uint32_t(level);
  node.morphStartFraction = ranges_.morphStartFraction(level);
  if (top) {
    node.morphRange_m = glm::vec4(kNoMorphRange_m);
  } else {
    // Each corner's R: the largest of the same-level nodes that meet there.
    const int nx = tree_.nodesX(level), nz = tree_.nodesZ(level);
    float r[3][3];
    for (int dz = -1; dz <= 1; ++dz)
      for (int dx = -1; dx <= 1; ++dx) {
        const int mx = x + dx, mz = z + dz;
        r[dz + 1][dx + 1] =
            mx < 0 || mz < 0 || mx >= nx || mz >= nz ? 0.0f : ranges_.range(level, mx, mz, frame.lambda);
      }
    auto corner = [&](int cx, int cz) {  // cx, cz in {0, 1}: the corner's 2×2 block in r
      return std::max({r[cz][cx], r[cz][cx + 1], r[cz + 1][cx], r[cz + 1][cx + 1]});
    };
    const glm::vec4 r_c(corner(0, 0), corner(1, 0), corner(0, 1), corner(1, 1));
    node.morphRange_m = r_c;
    if (cdlodHasCoarseRuns(grid_quads_)) node.coarseMask = coarseSubBlocks(lo, hi, r_c, float(size), mask);
  }
  node.quadrantMask = mask;
  out.instances.push_back(node);
  out.triangles += instanceTriangles(node);
  out.vertices += verticesFor(mask, node.coarseMask);
  return true;
}

std::uint64_t CdlodLod::instanceTriangles(const GridInstance& node) const {
  const int coarse = std::popcount(node.coarseMask);
  // A sub-block is a sixteenth of the node's 2·N² triangles; a coarse one a quarter of that.
  const std::uint64_t per_sub_block = std::uint64_t(grid_quads_) * std::uint64_t(grid_quads_) / 8;
  return std::uint64_t(4 * std::popcount(node.quadrantMask & 0xFu) - coarse) * per_sub_block +
         std::uint64_t(coarse) * (per_sub_block / 4);
}

void CdlodLod::recount(DrawList& list) const {
  list.triangles = 0;
  list.vertices = 0;
  for (const GridInstance& node : list.instances) {
    list.triangles += instanceTriangles(node);
    list.vertices += verticesFor(node.quadrantMask, node.coarseMask);
  }
}

// Coarse sub-blocks: every target of the sub-block's closed square at k = 1, i.e. its box (the node's
// heights) at least the largest morph end 0.99·R over the sub-block away. R is bilinear, so its largest value
// over a sub-block is at one of the sub-block's corners. `lo`, `hi`: the node's box relative to the camera,
// cut at the terrain's edge (where the edge rule folds the vertices beyond it).
std::uint32_t CdlodLod::coarseSubBlocks(const glm::vec3& lo, const glm::vec3& hi, const glm::vec4& r_c,
                                        float size, std::uint32_t mask) const {
  // None can be coarse while the node's farthest point is nearer than its smallest morph end.
  const glm::vec3 far = glm::max(-lo, hi);
  const float r_min = kMorphEndOfRange * std::min({r_c.x, r_c.y, r_c.z, r_c.w});
  if (glm::dot(far, far) < r_min * r_min) return 0;
  // The sub-blocks' corner lines, cut where the terrain's edge cuts the node (the vertices beyond it take
  // their R there: step 7 of the vertex formula), in quarters of the node's side; the box's gap to the camera
  // along each axis per column and row of sub-blocks (the distance is separable).
  const float step = 0.25f * size;
  const float u_edge = (hi.x - lo.x) / step, v_edge = (hi.z - lo.z) / step;
  float u_line[5], v_line[5], gap_x[4], gap_z[4];
  for (int k = 0; k < 5; ++k) u_line[k] = std::min(float(k), u_edge), v_line[k] = std::min(float(k), v_edge);
  for (int k = 0; k < 4; ++k) {
    const float x_lo = lo.x + step * u_line[k], x_hi = lo.x + step * u_line[k + 1];
    const float z_lo = lo.z + step * v_line[k], z_hi = lo.z + step * v_line[k + 1];
    gap_x[k] = std::max({x_lo, -x_hi, 0.0f}), gap_z[k] = std::max({z_lo, -z_hi, 0.0f});
  }
  const float gap_y = std::max({lo.y, -hi.y, 0.0f});
  const float r_max = kMorphEndOfRange * std::max({r_c.x, r_c.y, r_c.z, r_c.w});
  // R along the node's north and south edges at the corner lines (step 7 mixes along u first).
  float r_north[5], r_south[5];
  for (int k = 0; k < 5; ++k) {
    const float wu = 0.25f * u_line[k];
    r_north[k] = mix(r_c.x, r_c.y, wu), r_south[k] = mix(r_c.z, r_c.w, wu);
  }
  std::uint32_t coarse = 0;
  for (int sub = 0; sub < 16; ++sub) {
    if (!(mask >> (sub >> 2) & 1)) continue;
    const int u = cdlodSubBlockI(4, sub), v = cdlodSubBlockJ(4, sub);  // the sub-block's place, 0..3
    const float gap_sq = gap_x[u] * gap_x[u] + gap_y * gap_y + gap_z[v] * gap_z[v];
    if (gap_sq < r_min * r_min) continue;  // nearer than every morph end
    float end = r_max;
    if (gap_sq < r_max * r_max) {
      // R is bilinear: its largest value over the (cut) sub-block is at one of its corners, mixed as the
      // shader mixes.
      auto range_at = [&](int cu, int cv) {
        return mix(r_north[cu], r_south[cu], 0.25f * v_line[cv]);
      };
      end = kMorphEndOfRange *
            std::max({range_at(u, v), range_at(u + 1, v), range_at(u, v + 1), range_at(u + 1, v + 1)});
    }
    if (gap_sq >= end * end) coarse |= 1u << sub;
  }
  return coarse;
}

// Distinct grid vertices of the drawn sub-blocks (quadrants of `mask`), those of `coarse` by their coarse
// runs (even vertices only): each sub-block's interior, each edge between sub-block corners (all its vertices
// if a fine sub-block beside it is drawn, else its even ones), each corner once.
std::uint32_t CdlodLod::countVertices(std::uint32_t mask, std::uint32_t coarse) const {
  const int m = grid_quads_ / 4;
  // state: 0 not drawn, 1 coarse, 2 fine; by sub-block place (u, v), 0..3.
  int state[4][4];
  for (int sub = 0; sub < 16; ++sub)
    state[cdlodSubBlockJ(4, sub)][cdlodSubBlockI(4, sub)] = !(mask >> (sub >> 2) & 1) ? 0
                                                            : (coarse >> sub & 1)     ? 1
                                                                                      : 2;
  auto at = [&](int u, int v) {
    return u < 0 || v < 0 || u > 3 || v > 3 ? 0 : state[v][u];
  };
  auto inner = [&](int s) {
    return s == 2 ? m - 1 : s == 1 ? m / 2 - 1 : 0;
  };  // points inside a segment
  std::uint32_t count = 0;
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 4; ++u) count += std::uint32_t(inner(at(u, v)) * inner(at(u, v)));
  for (int v = 0; v <= 4; ++v)
    for (int u = 0; u < 4; ++u) count += std::uint32_t(inner(std::max(at(u, v - 1), at(u, v))));  // rows
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u <= 4; ++u) count += std::uint32_t(inner(std::max(at(u - 1, v), at(u, v))));  // columns
  for (int v = 0; v <= 4; ++v)
    for (int u = 0; u <= 4; ++u)
      count += std::max({at(u - 1, v - 1), at(u, v - 1), at(u - 1, v), at(u, v)}) > 0 ? 1u : 0u;
  return count;
}

// ---- [drawn triangles] ----------------------------------------------------------------------------------

void CdlodLod::drawnTriangles(const View& view, const DrawList& list, TriangleMesh& out) const {
  if (!field_) return;
  const int n = grid_quads_;
  const glm::vec3 camera(view.position_m);
  std::vector<std::uint32_t> slot(mesh_.positions.size());
  for (const GridInstance& node : list.instances) {
    std::fill(slot.begin(), slot.end(), UINT32_MAX);
    auto vertex = [&](std::uint32_t v) {
      if (slot[v] == UINT32_MAX) {
        slot[v] = std::uint32_t(out.positions.size());
        // Step 1 of the vertex formula: the grid indices from the shared mesh's position.
        const int i = int(mesh_.positions[v].x * float(n)), j = int(mesh_.positions[v].z * float(n));
        out.positions.push_back(cdlodGridVertex(*field_, node, n, i, j, camera));
      }
      return slot[v];
    };
    for (int sub = 0; sub < 16; ++sub) {
      if (!(node.quadrantMask >> (sub >> 2) & 1)) continue;
      const CdlodRun run = cdlodSubBlockRun(n, sub, node.coarseMask >> sub & 1);
      const std::uint32_t first = run.first, count = run.count;
      for (std::uint32_t k = first; k < first + count; k += 3) {
        const std::uint32_t a = vertex(mesh_.indices[k]), b = vertex(mesh_.indices[k + 1]),
                            c = vertex(mesh_.indices[k + 2]);
        const auto& p = out.positions;
        if (p[a] == p[b] || p[b] == p[c] || p[c] == p[a]) continue;  // collapsed: covers no pixel
        out.indices.insert(out.indices.end(), {a, b, c});
      }
    }
  }
}

std::unique_ptr<LodMethod> makeCdlodLod() {
  return std::make_unique<CdlodLod>();
}

}  // namespace krajina
