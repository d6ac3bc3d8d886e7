// Geometry clipmaps (clipmap.h): the LOD method — build (ring size for τ), select (the level corners, the
// toroidal height update, the blocks each level draws, culled) and drawnTriangles, the CPU twin of
// gl/shaders/terrain_clipmap.vert.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "krajina/core/clipmap.h"
#include "lod_methods.h"

namespace krajina {
namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Status ClipmapLod::build(const Heightfield& field, const LodConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  if (config.clipmapRingSize != 0) {
    if (auto l = makeClipmapLayout(config.clipmapRingSize, 1); !l) return l.error();
  } else if (!std::isfinite(config.clipmapErrorPx) || config.clipmapErrorPx <= 0.0f) {
    return Error{fmt::format("clipmap: error {} px must be > 0", config.clipmapErrorPx)};
  }
  if (!std::isfinite(config.ringProjectionScale_px) || config.ringProjectionScale_px <= 0.0f)
    return Error{fmt::format("clipmap: projection scale {} px must be > 0", config.ringProjectionScale_px)};
  field_ = &field;
  const int extent = std::max(field.width(), field.height()) - 1;
  const int first_size = config.clipmapRingSize != 0 ? config.clipmapRingSize : kClipmapMinRingSize;
  // The most levels any candidate needs (the smallest ring size): the profile covers them all.
  const int max_levels = makeClipmapLayout(first_size, extent)->levels;
  profile_ = analyseRingErrors(field, max_levels - 1);
  ring_size_given_ = config.clipmapRingSize != 0;
  for (int n = first_size;; n = 2 * n + 1) {
    layout_ = *makeClipmapLayout(n, extent);
    if (ring_size_given_ || n == kClipmapMaxRingSize ||
        clipmapErrorBoundPx(layout_, profile_, field.spacing(), config.ringProjectionScale_px) <=
            config.clipmapErrorPx)
      break;
  }
  mesh_ = buildClipmapMesh(layout_.ringSize);
  static_mesh_ = {};
  static_mesh_.positions.reserve(mesh_.local.size());
  for (const glm::ivec2 v : mesh_.local) static_mesh_.positions.emplace_back(float(v.x), 0.0f, float(v.y));
  static_mesh_.indices = mesh_.indices;
  heights_.reset(layout_, field);
  stats_ = {};
  stats_.vertices = mesh_.local.size();
  stats_.triangles = mesh_.indices.size() / 3;
  stats_.meshBytes = static_mesh_.bytes() + heights_.bytes() + mesh_.sections.size() * sizeof(ClipmapSection);
  stats_.buildMs = msSince(t0);
  return Ok{};
}

float ClipmapLod::errorBoundPx(const View& view) const {
  return field_ ? clipmapErrorBoundPx(layout_, profile_, field_->spacing(), projectionScalePx(view)) : 0.0f;
}

void ClipmapLod::select(const View& view, float /*error_px: the ring size was fixed at build*/,
                        DrawList& out) {
  const auto t0 = std::chrono::steady_clock::now();
  out.clear();
  if (!field_) return;
  const Heightfield& f = *field_;
  const float spacing = f.spacing();
  const ClipmapOrigins o =
      clipmapOrigins(layout_, glm::dvec2(view.position_m.x / spacing, view.position_m.z / spacing));
  const auto tu = std::chrono::steady_clock::now();
  heights_.update(o.corner);
  last_update_ms_ = msSince(tu);
  const int h = layout_.half(), w = layout_.transitionWidth, last = layout_.levels - 1;
  for (int l = 0; l <= last; ++l) {
    GridInstance g;
    const double step = std::ldexp(double(spacing), l);
    g.origin_m = glm::vec2(float(double(o.corner[std::size_t(l)].x) * step),
                           float(double(o.corner[std::size_t(l)].y) * step));
    g.size_m = float(step);
    g.level = std::uint32_t(l);
    g.morphStart_m = l < last ? float(double(h - 1 - w) * step) : 0.0f;
    g.morphEnd_m = l < last ? float(double(h - 1) * step) : 0.0f;
    g.quadrantMask = 0;  // a table entry, not a draw
    g.variant = std::uint32_t(o.trim[std::size_t(l)].x + 2 * o.trim[std::size_t(l)].y);
    out.instances.push_back(g);
  }
  const int max_x = f.width() - 1, max_z = f.height() - 1;
  const glm::vec3 eye(view.position_m);
  for (int l = 0; l <= last; ++l) {
    const glm::ivec2 corner = o.corner[std::size_t(l)];
    const int s = 1 << l;
    const int trim = int(out.instances[std::size_t(l)].variant);
    for (const ClipmapSection& sec : mesh_.sections) {
      const bool drawn =
          sec.part == ClipmapPart::Ring || (sec.part == ClipmapPart::OuterStitched && l < last) ||
          (sec.part == ClipmapPart::OuterPlain && l == last) || (sec.part == ClipmapPart::Hole && l == 0) ||
          (sec.part == ClipmapPart::Trim && l > 0 && sec.trim == trim);
      if (!drawn) continue;
      const glm::ivec2 lo = (corner + sec.lo) * s, hi = (corner + sec.hi) * s;
      // Wholly beyond the border, the clamp flattens every triangle onto it: nothing to draw.
      if (hi.x <= 0 || hi.y <= 0 || lo.x >= max_x || lo.y >= max_z) continue;
      const glm::vec3 box_lo(float(std::max(lo.x, 0)) * spacing, f.minHeight(),
                             float(std::max(lo.y, 0)) * spacing);
      const glm::vec3 box_hi(float(std::min(hi.x, max_x)) * spacing, f.maxHeight(),
                             float(std::min(hi.y, max_z)) * spacing);
      if (view.cull && !view.frustumRelative.intersectsBox(box_lo - eye, box_hi - eye)) continue;
      out.ranges.push_back({sec.firstIndex, sec.indexCount, 0, std::uint32_t(l), 0.0f});
      out.triangles += sec.indexCount / 3;
      out.vertices += sec.vertexCount;
    }
  }
  stats_.lastSelectMs = msSince(t0);
}

void ClipmapLod::drawnTriangles(const View& view, const DrawList& list, TriangleMesh& out) const {
  if (!field_ || list.instances.empty()) return;
  const Heightfield& f = *field_;
  const float spacing = f.spacing();
  const int max_x = f.width() - 1, max_z = f.height() - 1, n = layout_.ringSize;
  const float cx = float(view.position_m.x), cz = float(view.position_m.z);
  std::vector<std::uint32_t> slot(std::size_t(n) * n);
  std::vector<glm::vec3> at(std::size_t(n) * n);
  std::vector<std::uint8_t> done(std::size_t(n) * n);
  int current = -1;
  glm::ivec2 corner{0};
  bool stored = false;
  const GridInstance* g = nullptr;
  // The vertex shader, vertex by vertex (clipmap.h).
  auto world = [&](std::uint32_t v, int l) {
    const glm::ivec2 lattice = corner + mesh_.local[v];
    const glm::ivec2 p = lattice * (1 << l);
    const glm::ivec2 q(std::clamp(p.x, 0, max_x), std::clamp(p.y, 0, max_z));
    const glm::vec2 t = stored ? heights_.at(l, lattice) : heights_.compute(l, lattice);
    float y = t.x;
    if (g->morphEnd_m > g->morphStart_m) {
      const float d = std::max(std::abs(float(p.x) * spacing - cx), std::abs(float(p.y) * spacing - cz));
      const float alpha = std::clamp((d - g->morphStart_m) / (g->morphEnd_m - g->morphStart_m), 0.0f, 1.0f);
      y += alpha * (t.y - t.x);
    }
    return glm::vec3(float(q.x) * spacing, y, float(q.y) * spacing);
  };
  for (const DrawRange& r : list.ranges) {
    const int l = int(r.level);
    if (l != current) {
      current = l;
      g = &list.instances[std::size_t(l)];
      corner = glm::ivec2(int(std::lround(g->origin_m.x / g->size_m)),
                          int(std::lround(g->origin_m.y / g->size_m)));
      // The store holds this level's window when the list came from the last select() (it always does in
      // the commands); otherwise the texels are computed as the update would.
      stored = heights_.valid() && heights_.corners()[std::size_t(l)] == corner;
      std::fill(done.begin(), done.end(), std::uint8_t(0));
      std::fill(slot.begin(), slot.end(), ~0u);
    }
    for (std::uint32_t k = r.firstIndex; k + 2 < r.firstIndex + r.indexCount; k += 3) {
      std::uint32_t v[3];
      for (int c = 0; c < 3; ++c) {
        v[c] = mesh_.indices[k + std::uint32_t(c)];
        if (!done[v[c]]) at[v[c]] = world(v[c], l), done[v[c]] = 1;
      }
      const glm::vec3 &a = at[v[0]], &b = at[v[1]], &c = at[v[2]];
      // Flattened onto the border by the clamp: the GPU rasterises nothing there.
      if ((b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x) == 0.0f) continue;
      for (std::uint32_t u : v) {
        if (slot[u] == ~0u) slot[u] = std::uint32_t(out.positions.size()), out.positions.push_back(at[u]);
        out.indices.push_back(slot[u]);
      }
    }
  }
}

std::unique_ptr<LodMethod> makeClipmapLod() {
  return std::make_unique<ClipmapLod>();
}

}  // namespace krajina
