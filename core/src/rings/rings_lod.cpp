// The nested-rings LOD method (thesis ch. 3 "Model – vlastní metoda"): build once, then per frame only snap
// the centre, pick the sections in the frustum and let the vertex shader read the heights (rings.h has the
// formula). Also the thesis's model update on the CPU and its Table 2 experiment.
//
// Sections:
//   [height update]   updateRingHeights, ringOrigin
//   [method]          RingsLod: build, select, drawnTriangles (the CPU twin of the vertex shader)
//   [Table 2]         the thesis's numbers and their reproduction
#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "krajina/core/rings.h"
#include "lod_methods.h"

namespace krajina {
namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// floor(a / b) for b > 0.
int floorDiv(int a, int b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// The largest triangle count a layout from τ may have before build() refuses it (a very small τ on a rough
// map).
constexpr std::uint64_t kMaxTriangles = 64u << 20;

// Per-view layouts (region bounds): a new layout is made for the needed distances × (1 + kRingMargin), so
// that the next views keep it a while, and kept until it no longer holds τ or has more than kRingShrink ×
// the triangles the view needs.
constexpr double kRingMargin = 0.15;
constexpr double kRingShrink = 1.3;

}  // namespace

// ---- [height update] ----

glm::ivec2 ringOrigin(const RingLayout& layout, float spacing_m, double camera_x_m, double camera_z_m) {
  const double s = layout.snapStep_samples();
  return {int(std::floor(camera_x_m / spacing_m / s + 0.5)) * int(s),
          int(std::floor(camera_z_m / spacing_m / s + 0.5)) * int(s)};
}

void updateRingHeights(const RingMesh& mesh, const RingLayout& layout, const Heightfield& field,
                       glm::ivec2 origin_samples, glm::vec2 camera_samples, std::span<float> heights) {
  assert(heights.size() == mesh.local_samples.size());
  const int max_x = field.width() - 1, max_z = field.height() - 1;
  auto at = [&](int x, int z) {
    return field.at(std::clamp(x, 0, max_x), std::clamp(z, 0, max_z));
  };
  auto inside = [&](int x, int z) {
    return x >= 0 && z >= 0 && x <= max_x && z <= max_z;
  };
  const std::size_t n = mesh.local_samples.size();
  for (std::size_t v = 0; v < n; ++v) {
    const glm::ivec2 p = origin_samples + mesh.local_samples[v];
    const int k = mesh.level[v];
    const RingLevel& l = layout.levels[std::size_t(k)];
    float h = at(p.x, p.y);
    if (l.morphEnd_samples > l.morphStart_samples) {
      const float d =
          std::max(std::abs(float(p.x) - camera_samples.x), std::abs(float(p.y) - camera_samples.y));
      const float alpha =
          std::clamp((d - l.morphStart_samples) / (l.morphEnd_samples - l.morphStart_samples), 0.0f, 1.0f);
      const int gx = p.x >> k, gz = p.y >> k;  // p is on level k's lattice; >> floors
      const bool ox = (gx & 1) != 0, oz = (gz & 1) != 0;
      int ex = ox ? l.step_samples : 0, ez = oz ? l.step_samples : 0;
      if (ox && oz && (((gx >> 1) + (gz >> 1)) & 1) != 0) ez = -ez;
      if (alpha > 0.0f && inside(p.x - ex, p.y - ez) && inside(p.x + ex, p.y + ez) && inside(p.x, p.y))
        h += alpha * (0.5f * (field.at(p.x - ex, p.y - ez) + field.at(p.x + ex, p.y + ez)) - h);
    }
    heights[v] = h;
  }
}

// ---- [method] ----

Status RingsLod::build(const Heightfield& field, const LodConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!isRingDuplicateSearch(config.ringDuplicateVariant))
    return Error{fmt::format("rings: duplicate-vertex variant {} is not one of 0, 1, 2, 3, 12, 13",
                             config.ringDuplicateVariant)};
  if (!std::isfinite(config.ringErrorPx) || config.ringErrorPx < 0.0f)
    return Error{fmt::format("rings: error {} px must be >= 0 (0: the thesis's layout)", config.ringErrorPx)};
  if (!std::isfinite(config.ringProjectionScale_px) || config.ringProjectionScale_px <= 0.0f)
    return Error{fmt::format("rings: projection scale {} px must be > 0", config.ringProjectionScale_px)};
  field_ = &field;
  const int extent = std::max(field.width(), field.height()) - 1;
  int max_level = 0;
  while ((1 << max_level) < extent) ++max_level;
  if (config.ringTriangles < 0)
    return Error{
        fmt::format("rings: triangle budget {} must be >= 0 (0: the thesis's layout)", config.ringTriangles)};
  region_bounds_ = config.ringErrorPx > 0.0f && config.ringRegionBounds;
  search_ = RingDuplicateSearch(config.ringDuplicateVariant);
  mesh_rebuilds_ = 0;
  if (region_bounds_) {
    profile_ = analyseRingErrors(field, max_level);
    // The coarsest layout until the first view asks for more.
    RingViewReach none;
    none.appear_samples.assign(profile_.levelError_m.size(), 0.0);
    none.morph_samples.assign(profile_.levelError_m.size(), 0.0);
    layout_ = ringLayoutForReach(none, field);
    layout_error_px_ = config.ringErrorPx;
  } else if (config.ringErrorPx > 0.0f) {
    profile_ = analyseRingErrors(field, max_level);
    layout_ = ringLayoutForError(profile_, field, config.ringErrorPx, config.ringProjectionScale_px);
    layout_error_px_ = config.ringErrorPx;
    if (layout_.triangles() > kMaxTriangles)
      return Error{
          fmt::format("rings: an error of {} px on this terrain needs {} M triangles (limit {} M); allow a "
                      "larger error",
                      config.ringErrorPx, layout_.triangles() >> 20, kMaxTriangles >> 20)};
  } else if (config.ringTriangles > 0) {
    profile_ = analyseRingErrors(field, max_level);
    layout_ = ringLayoutForTriangles(profile_, field, std::uint64_t(config.ringTriangles),
                                     config.ringProjectionScale_px);
    // What the layout achieves (when not even the coarsest pop-free layout fits the budget, that one's).
    layout_error_px_ = ringErrorBoundPx(layout_, profile_, field.spacing(), config.ringProjectionScale_px);
  } else {
    layout_ = thesisRingLayout();
    layout_error_px_ = 0.0f;
    profile_ = analyseRingErrors(field, std::min(max_level, int(layout_.levels.size())));
  }
  stats_ = {};
  static_mesh_ = {};
  rebuildMesh();
  stats_.buildMs = msSince(t0);
  return Ok{};
}

void RingsLod::rebuildMesh() {
  mesh_ = buildRingMesh(layout_, region_bounds_ ? RingDuplicateSearch::kExact : search_, true);
  const float s = field_->spacing();
  static_mesh_.positions.resize(mesh_.local_samples.size());
  for (std::size_t v = 0; v < mesh_.local_samples.size(); ++v)
    static_mesh_.positions[v] = glm::vec3(float(mesh_.local_samples[v].x) * s, float(mesh_.level[v]),
                                          float(mesh_.local_samples[v].y) * s);
  static_mesh_.indices = mesh_.indices;
  ++static_mesh_.revision;
  stats_.vertices = mesh_.vertices();
  stats_.triangles = mesh_.drawnTriangles;
  stats_.meshBytes = mesh_.bytes() + mesh_.sections.size() * sizeof(RingSection);
  if (region_bounds_)  // the region bounds: 2 floats per block and level
    stats_.meshBytes += profile_.blockError_m.size() * profile_.blockError_m.front().size() * 8;
}

void RingsLod::select(const View& view, float /*error_px: the layout was fixed at build*/, DrawList& out) {
  const auto t0 = std::chrono::steady_clock::now();
  out.clear();
  if (!field_) return;
  if (region_bounds_) {
    const RingViewReach reach = ringViewReach(profile_, *field_, view, layout_error_px_);
    const RingLayout needed = ringLayoutForReach(reach, *field_);
    if (ringViewErrorBoundPx(layout_, profile_, *field_, view) > layout_error_px_ ||
        double(layout_.triangles()) > kRingShrink * double(needed.triangles())) {
      RingViewReach wide = reach;
      for (double& d : wide.appear_samples) d *= 1.0 + kRingMargin;
      for (double& d : wide.morph_samples) d *= 1.0 + kRingMargin;
      RingLayout next = ringLayoutForReach(wide, *field_);
      if (next.triangles() > kMaxTriangles) next = needed;
      if (next.triangles() <= kMaxTriangles) {
        layout_ = std::move(next);
        rebuildMesh();
        ++mesh_rebuilds_;
      }
    }
  }
  const float spacing = field_->spacing();
  const int snap = layout_.snapStep_samples();
  const glm::ivec2 o = ringOrigin(layout_, spacing, view.position_m.x, view.position_m.z);
  const int parity = (floorDiv(o.x, snap) + floorDiv(o.y, snap)) & 1;
  for (std::size_t k = 0; k < layout_.levels.size(); ++k) {
    const RingLevel& l = layout_.levels[k];
    GridInstance g;
    g.origin_m = glm::vec2(float(o.x) * spacing, float(o.y) * spacing);
    g.size_m = float(l.step_samples) * spacing;
    g.level = std::uint32_t(k);
    g.morphStart_m = l.morphStart_samples * spacing;
    g.morphEnd_m = l.morphEnd_samples * spacing;
    g.quadrantMask = 0;  // a table entry, not a draw
    g.variant = std::uint32_t(parity);
    out.instances.push_back(g);
  }
  const int max_x = field_->width() - 1, max_z = field_->height() - 1;
  const glm::vec3 eye(view.position_m);
  for (const RingSection& sec : mesh_.sections) {
    if (sec.parity >= 0 && sec.parity != parity) continue;
    const glm::ivec2 lo = o + sec.lo, hi = o + sec.hi;
    // Wholly beyond the border, the clamp flattens every triangle onto it: nothing to draw.
    if (hi.x <= 0 || hi.y <= 0 || lo.x >= max_x || lo.y >= max_z) continue;
    const glm::vec3 box_lo(float(std::max(lo.x, 0)) * spacing, field_->minHeight(),
                           float(std::max(lo.y, 0)) * spacing);
    const glm::vec3 box_hi(float(std::min(hi.x, max_x)) * spacing, field_->maxHeight(),
                           float(std::min(hi.y, max_z)) * spacing);
    if (view.cull && !view.frustumRelative.intersectsBox(box_lo - eye, box_hi - eye)) continue;
    DrawRange* last = out.ranges.empty() ? nullptr : &out.ranges.back();
    if (last && last->level == std::uint32_t(sec.level) &&
        last->firstIndex + last->indexCount == sec.firstIndex)
      last->indexCount += sec.indexCount;
    else
      out.ranges.push_back({sec.firstIndex, sec.indexCount, 0, std::uint32_t(sec.level), 0.0f});
    out.triangles += sec.indexCount / 3;
    out.vertices += sec.vertexCount;
  }
  stats_.lastSelectMs = msSince(t0);
}

void RingsLod::drawnTriangles(const View& view, const DrawList& list, TriangleMesh& out) const {
  if (!field_ || list.instances.empty()) return;
  const Heightfield& f = *field_;
  const float ex = f.extentX(), ez = f.extentZ();
  const float cx = float(view.position_m.x), cz = float(view.position_m.z);
  // The vertex shader, vertex by vertex (rings.h).
  auto world = [&](const glm::vec3& vtx) {
    const GridInstance& g = list.instances[std::size_t(vtx.y)];
    const float px = g.origin_m.x + vtx.x, pz = g.origin_m.y + vtx.z;
    const float qx = std::clamp(px, 0.0f, ex), qz = std::clamp(pz, 0.0f, ez);
    float y = f.sampleBilinear(qx, qz);
    if (g.morphEnd_m > g.morphStart_m) {
      const float d = std::max(std::abs(px - cx), std::abs(pz - cz));
      const float alpha = std::clamp((d - g.morphStart_m) / (g.morphEnd_m - g.morphStart_m), 0.0f, 1.0f);
      const auto gx = int(std::lround(px / g.size_m)), gz = int(std::lround(pz / g.size_m));
      const bool ox = (gx & 1) != 0, oz = (gz & 1) != 0;
      float dx = ox ? g.size_m : 0.0f, dz = oz ? g.size_m : 0.0f;
      if (ox && oz && (((gx >> 1) + (gz >> 1)) & 1) != 0) dz = -dz;
      auto inside = [&](float x, float z) {
        return x >= 0.0f && z >= 0.0f && x <= ex && z <= ez;
      };
      // Only where the vertex and what it morphs to are on the terrain (see rings.h: the border rule).
      if (inside(px, pz) && inside(px - dx, pz - dz) && inside(px + dx, pz + dz)) {
        const float h1 = 0.5f * (f.sampleBilinear(px - dx, pz - dz) + f.sampleBilinear(px + dx, pz + dz));
        y += alpha * (h1 - y);
      }
    }
    return glm::vec3(qx, y, qz);
  };
  const StaticMesh& mesh = static_mesh_;
  std::vector<std::uint32_t> slot(mesh.positions.size(), ~0u);
  std::vector<glm::vec3> at(mesh.positions.size());
  std::vector<bool> done(mesh.positions.size(), false);
  for (const DrawRange& r : list.ranges)
    for (std::uint32_t k = r.firstIndex; k + 2 < r.firstIndex + r.indexCount; k += 3) {
      std::uint32_t v[3];
      for (int c = 0; c < 3; ++c) {
        v[c] = std::uint32_t(std::int64_t(mesh.indices[k + c]) + r.baseVertex);
        if (!done[v[c]]) at[v[c]] = world(mesh.positions[v[c]]), done[v[c]] = true;
      }
      const glm::vec3 &a = at[v[0]], &b = at[v[1]], &c = at[v[2]];
      // Flattened onto the border by the clamp: the GPU rasterises nothing there.
      if ((b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x) == 0.0f) continue;
      for (std::uint32_t w : v) {
        if (slot[w] == ~0u) slot[w] = std::uint32_t(out.positions.size()), out.positions.push_back(at[w]);
        out.indices.push_back(slot[w]);
      }
    }
}

float RingsLod::errorBoundPx(const View& view) const {
  if (!field_) return 0.0f;
  if (region_bounds_) return ringViewErrorBoundPx(layout_, profile_, *field_, view);
  return ringErrorBoundPx(layout_, profile_, field_->spacing(), projectionScalePx(view));
}

float RingsLod::popBound_m(float step_m) const {
  if (!field_) return 0.0f;
  const float step = step_m / field_->spacing();
  float bound = 0.0f;
  for (std::size_t k = 0; k + 1 < layout_.levels.size(); ++k) {
    const RingLevel& l = layout_.levels[k];
    const float width = l.morphEnd_samples - l.morphStart_samples;
    if (width > 0.0f && k + 1 < profile_.morphDelta_m.size())
      bound = std::max(bound, profile_.morphDelta_m[k + 1] * std::min(1.0f, step / width));
  }
  return bound;
}

void RingsLod::updateHeights(const View& view, std::vector<float>& heights) const {
  if (!field_) return;
  const float s = field_->spacing();
  heights.resize(mesh_.vertices());
  updateRingHeights(mesh_, layout_, *field_, ringOrigin(layout_, s, view.position_m.x, view.position_m.z),
                    glm::vec2(float(view.position_m.x / s), float(view.position_m.z / s)), heights);
}

std::unique_ptr<LodMethod> makeRingsLod() {
  return std::make_unique<RingsLod>();
}

// ---- [Table 2] ----

std::span<const ThesisTable2Row> thesisTable2() {
  using S = RingDuplicateSearch;
  static constexpr ThesisTable2Row kRows[] = {
      {S::kNone, 118656, 4171, 157, 118},
      {S::kNeighbourBlock, 115416, 4070, 8233, 115},
      {S::kThisBlock, 21656, 1140, 1051, 26},
      {S::kRecent, 21996, 1150, 203, 27},
      {S::kNeighbourAndThisBlock, 20356, 1099, 1736, 25},
      {S::kNeighbourAndRecent, 20676, 1109, 980, 25},
  };
  return kRows;
}

std::vector<RingTable2Row> measureRingTable2(const Heightfield& field, int repetitions) {
  assert(repetitions >= 1);
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  const RingLayout layout = thesisRingLayout();
  const float s = field.spacing();
  // The camera over the middle of the map, as the thesis's test flew over it.
  const double cx = 0.5 * field.extentX(), cz = 0.5 * field.extentZ();
  const glm::ivec2 origin = ringOrigin(layout, s, cx, cz);
  std::vector<RingTable2Row> rows;
  for (const RingDuplicateSearch search : kRingDuplicateSearches) {
    RingTable2Row row;
    row.search = search;
    std::vector<double> build_ms, update_ms;
    RingMesh mesh;
    for (int r = 0; r < repetitions; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      mesh = buildRingMesh(layout, search, false);
      build_ms.push_back(msSince(t0));
    }
    std::vector<float> heights(mesh.vertices());
    for (int r = 0; r < repetitions; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      updateRingHeights(mesh, layout, field, origin, glm::vec2(float(cx / s), float(cz / s)), heights);
      update_ms.push_back(msSince(t0));
    }
    row.vertices = mesh.vertices();
    row.triangles = mesh.triangles();
    row.thesisMemory_kB = double(mesh.thesisBytes()) / 1024.0;
    row.memory_kB = double(mesh.bytes()) / 1024.0;
    row.buildMs = median(build_ms);
    row.updateMs = median(update_ms);
    rows.push_back(row);
  }
  return rows;
}

std::string ringTable2Markdown(std::span<const RingTable2Row> rows) {
  std::string out =
      "| search | vertices (thesis) | memory kB as the thesis stored it (thesis) | memory kB, krajina "
      "| build ms (thesis, E5200) | update ms (thesis, E5200) |\n"
      "|---|---|---|---|---|---|\n";
  for (const RingTable2Row& r : rows) {
    const auto thesis = std::find_if(thesisTable2().begin(), thesisTable2().end(),
                                     [&](const ThesisTable2Row& t) { return t.search == r.search; });
    out += fmt::format("| {} | {} ({}) | {:.0f} ({}) | {:.0f} | {:.2f} ({}) | {:.3f} ({}) |\n",
                       ringDuplicateSearchName(r.search), r.vertices, thesis->vertices, r.thesisMemory_kB,
                       thesis->memory_kB, r.memory_kB, r.buildMs, thesis->build_ms, r.updateMs,
                       thesis->update_ms);
  }
  return out;
}

}  // namespace krajina
