// The reference terrain: the full-resolution grid, every heightmap sample one vertex, indexed. It is the
// ground truth the LOD methods are compared with, so it never simplifies; it only culls whole tiles against
// the frustum.
//
// Memory: 12 B per vertex + 24 B of indices per quad ≈ 36 B per sample (1025²: 37.8 MB, 4097²: 604 MB); it is
// refused above kMaxSamples.
#include <algorithm>
#include <chrono>

#include <fmt/format.h>

#include "lod_methods.h"

namespace krajina {
namespace {

constexpr std::size_t kMaxSamples = std::size_t(4097) * 4097;

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

class ReferenceLod final : public LodMethod {
 public:
  std::string_view name() const override { return "reference"; }

  Status build(const Heightfield& field, const LodConfig& config) override {
    const auto t0 = std::chrono::steady_clock::now();
    if (field.sampleCount() > kMaxSamples)
      return Error{
          fmt::format("reference method: {}x{} samples exceed its limit of 4097x4097 (the full grid would "
                      "need {:.0f} MB); use a LOD method",
                      field.width(), field.height(), double(field.sampleCount()) * 36.0 / 1e6)};
    const int w = field.width(), h = field.height();
    const float s = field.spacing();
    mesh_.positions.resize(field.sampleCount());
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        mesh_.positions[std::size_t(j) * w + i] = glm::vec3(float(i) * s, field.at(i, j), float(j) * s);

    // Tiles of tileQuads² quads, each one contiguous index range, with its bounding box for culling.
    const int tq = std::max(1, config.tileQuads);
    tiles_.clear();
    mesh_.indices.clear();
    mesh_.indices.reserve(std::size_t(w - 1) * (h - 1) * 6);
    for (int tj = 0; tj < h - 1; tj += tq) {
      for (int ti = 0; ti < w - 1; ti += tq) {
        Tile tile;
        tile.range.firstIndex = std::uint32_t(mesh_.indices.size());
        const int i1 = std::min(ti + tq, w - 1), j1 = std::min(tj + tq, h - 1);
        float lo = field.at(ti, tj), hi = lo;
        for (int j = tj; j <= j1; ++j)
          for (int i = ti; i <= i1; ++i) lo = std::min(lo, field.at(i, j)), hi = std::max(hi, field.at(i, j));
        for (int j = tj; j < j1; ++j) {
          for (int i = ti; i < i1; ++i) {
            const auto a = std::uint32_t(j * w + i), b = a + 1, c = a + std::uint32_t(w), d = c + 1;
            // Counter-clockwise seen from above: (i,j) -> (i,j+1) -> (i+1,j).
            mesh_.indices.insert(mesh_.indices.end(), {a, c, b, b, c, d});
          }
        }
        tile.range.indexCount = std::uint32_t(mesh_.indices.size()) - tile.range.firstIndex;
        tile.vertices = std::uint64_t(i1 - ti + 1) * std::uint64_t(j1 - tj + 1);
        tile.lo = glm::vec3(float(ti) * s, lo, float(tj) * s);
        tile.hi = glm::vec3(float(i1) * s, hi, float(j1) * s);
        tiles_.push_back(tile);
      }
    }
    stats_ = {};
    stats_.vertices = mesh_.positions.size();
    stats_.triangles = mesh_.indices.size() / 3;
    stats_.meshBytes = mesh_.bytes() + tiles_.size() * sizeof(Tile);
    stats_.buildMs = msSince(t0);
    return Ok{};
  }

  void select(const View& view, float /*error_px: the reference never simplifies*/, DrawList& out) override {
    const auto t0 = std::chrono::steady_clock::now();
    out.clear();
    const glm::vec3 eye(view.position_m);
    for (const Tile& tile : tiles_) {
      if (view.cull && !view.frustumRelative.intersectsBox(tile.lo - eye, tile.hi - eye)) continue;
      // One range per tile (not merged with its neighbours in the index buffer), so the renderer can draw
      // them nearest first.
      out.ranges.push_back(tile.range);
      out.triangles += tile.range.indexCount / 3;
      out.vertices += tile.vertices;
    }
    stats_.lastSelectMs = msSince(t0);
  }

  const StaticMesh* staticMesh() const override { return &mesh_; }
  LodStats stats() const override { return stats_; }

 private:
  struct Tile {
    DrawRange range;
    std::uint64_t vertices = 0;
    glm::vec3 lo{0.0f}, hi{0.0f};
  };
  StaticMesh mesh_;
  std::vector<Tile> tiles_;
  LodStats stats_;
};

}  // namespace

std::unique_ptr<LodMethod> makeReferenceLod() {
  return std::make_unique<ReferenceLod>();
}

}  // namespace krajina
