// clang-format off
// Geometry clipmaps (Losasso & Hoppe 2004; Asirvatham & Hoppe, GPU Gems 2 ch. 2): L nested square grids of
// n × n vertices (n = 2^k − 1), level l with a step of 2^l samples, centred on the viewer and snapped to the
// next coarser level's lattice. Each level is drawn as a ring around the finer one from one static vertex grid
// and a few static index sections; its heights come from a per-level texture updated toroidally (only the
// rows and columns the viewer's movement brings in). Not terrain-adaptive: the ring size n is chosen so that
// the whole map's worst level error stays within τ at the distances where each level is drawn.
//
// Layout, in level-l lattice units (one unit = 2^l samples), h = (n − 1)/2, m = (n + 1)/4:
//   level l's vertices: the lattice points o_l + (i, j), 0 ≤ i, j < n; o_l is the level's corner, always even
//     (on level l+1's lattice), so its outline is made of level-(l+1) edges.
//   o_0 = 2·round((c − h)/2) for the camera at c (samples); o_{l+1} = the even one of A − m and A − m + 1,
//     A = o_l/2: the finer level then lies in level l+1's hole [m−1, 3m−1)² with a gap of one cell on one
//     side of each axis (trim bit t_x = 1 when the gap is on the high side, i.e. o_{l+1} = A − m + 1).
//   Every level's centre is within 2^l samples of the camera (Chebyshev).
// Sections of the static index buffer (cells of the level's [0, n−1)² local grid; every cell is split in the
// world-lattice "union jack" pattern of rings.h, so every level-l triangle lies inside one level-(l+1) one):
//   outer row, stitched   the outermost cells, triangulated without the outline's odd vertices (a fan per
//                         pair of cells): the outline consists of level-(l+1) edges only, so it meets the
//                         coarser level's inner edge vertex to vertex (no T-junction, no degenerate triangle);
//   outer row, plain      the same cells split normally: the coarsest level's outline;
//   ring                  the cells between the outer row and the hole [m−1, 3m−1)²;
//   hole                  the hole's cells (level 0 only: the finest level is a full square);
//   trim (t_x, t_z)       the hole's cells the finer level does not cover: the L-shaped interior trim;
//   each split into blocks for frustum culling (ClipmapSection: its cell bounds).
// Level 0 draws outer(stitched) + ring + hole; a middle level outer(stitched) + ring + trim; the coarsest
// outer(plain) + ring + trim.
//
// Heights: level l's texture holds, for lattice point g (world samples p = 2^l·g), the pair
//   h0 = H(clamp(p)) and h1 = level (l+1)'s surface at p by the rule of rings.h (the mean of the two ends of
//   the coarse edge or diagonal through p; h0 where p, p − e or p + e is off the terrain, and on the coarsest
//   level), at texel g & (N − 1), N = n + 1 — toroidal: the window [o_l, o_l + N)² of lattice points maps onto
//   the N × N texels one to one, so a viewer step rewrites only the lattice rows and columns it brings in.
//
// What the GPU computes (drawKind() Clipmap: gl/shaders/terrain_clipmap.vert), per vertex of a draw of level l:
//   staticMesh()->positions[v] = (i, 0, j); the DrawList's instances[l] is level l's table entry (not a draw):
//     origin_m = 2^l·Δ·o_l (world metres), size_m = 2^l·Δ, morphStart_m = (h − 1 − w)·size_m,
//     morphEnd_m = (h − 1)·size_m (morphEnd_m <= morphStart_m: never; the coarsest level), variant = trim bits.
//   g = o_l + (i, j);  p = 2^l·g;  q = clamp(p, 0, (W − 1, H − 1));  (h0, h1) = texel(l, g & (N − 1))
//   d = max(|p.x·Δ − C.x|, |p.z·Δ − C.z|)   Chebyshev distance to the camera C in metres
//   α = clamp((d − morphStart_m)/(morphEnd_m − morphStart_m), 0, 1)  (the transition band, width w cells)
//   world = (q.x·Δ, h0 + α·(h1 − h0), q.z·Δ)
// At level l's inner edge α = 0 (w ≤ (h − 5)/2 keeps a cell of margin), so the coarser level there is its plain
// surface, which the finer level's outline vertices (level-(l+1) lattice points: h1 = h0) share exactly. Near
// the outer edge α → 1: the finer level has become the coarser one, nothing pops at a level's edge.
// Triangles the clamp flattens onto the terrain's border rasterise nothing; drawnTriangles() omits them.
//
// Error bound (errorBoundPx; δ_l, ε_l of RingErrorProfile): level l ≥ 1 is drawn from a Chebyshev distance of
// (h − 1)·2^(l−1) samples, level l−1's band (error ≤ δ_{l−1} + ε_l) from (h − 1 − w)·2^(l−1), its stitched
// outer row (error ≤ δ_l + ε_l/w) from (h − 2)·2^(l−1); each error times K/distance (K = projection scale).
// Memory: 12 B per vertex of the n² grid + 4 B per index (GPU), and L·N²·8 B of heights (CPU and GPU).
// clang-format on
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"
#include "krajina/core/result.h"
#include "krajina/core/rings.h"

namespace krajina {

inline constexpr int kClipmapMinRingSize = 15;    // k = 4: the smallest n with a transition band
inline constexpr int kClipmapMaxRingSize = 1023;  // k = 10: 6 M indices

struct ClipmapLayout {
  int ringSize = 0;         // n = 2^k − 1 vertices per level side
  int levels = 0;           // L >= 2
  int transitionWidth = 0;  // w, cells: min((n − 1)/10, (h − 5)/2), at least 1
  int half() const { return (ringSize - 1) / 2; }
  int textureSize() const { return ringSize + 1; }  // N
};

// Checks n and builds the layout with enough levels that the coarsest reaches 1.125 × the terrain's larger
// extent from the viewer (the view from just beyond the map still sees its far edge). Errors name n.
Result<ClipmapLayout> makeClipmapLayout(int ring_size, int terrain_extent_samples);

// Each level's corner o_l (level units) and trim bits for a camera at `camera_samples` (x, z in samples).
struct ClipmapOrigins {
  std::vector<glm::ivec2> corner;  // o_l, even
  std::vector<glm::ivec2> trim;    // t_l (level l's trim: where the gap beside level l−1 is); t_0 unused
};
ClipmapOrigins clipmapOrigins(const ClipmapLayout& layout, glm::dvec2 camera_samples);

// The largest screen-space error (pixels) the layout can show by the distances above; profile levels 0..L−1.
float clipmapErrorBoundPx(const ClipmapLayout& layout, const RingErrorProfile& profile, float spacing_m,
                          float projection_scale_px);

// ---- The static mesh ----
enum class ClipmapPart : std::uint8_t { OuterStitched, OuterPlain, Ring, Hole, Trim };
struct ClipmapSection {
  std::uint32_t firstIndex = 0;
  std::uint32_t indexCount = 0;
  std::uint32_t vertexCount = 0;  // distinct vertices its triangles use
  ClipmapPart part = ClipmapPart::Ring;
  int trim = 0;             // Trim: t_x + 2·t_z
  glm::ivec2 lo{0}, hi{0};  // local vertex bounds (inclusive lo, inclusive hi)
};
struct ClipmapMesh {
  int ringSize = 0;
  std::vector<glm::ivec2> local;       // vertex v = (i, j), v = j·n + i
  std::vector<std::uint32_t> indices;  // counter-clockwise seen from above
  std::vector<ClipmapSection> sections;
};
// `blocks` per side for culling (>= 1).
ClipmapMesh buildClipmapMesh(int ring_size, int blocks = 8);

// ---- The toroidal height store ----
// One level's rows or columns of texels rewritten by an update (texel coordinates).
struct ClipmapLine {
  int level = 0;
  bool row = false;  // true: texel row `index` (all N texels), false: texel column `index`
  int index = 0;
};
// The lines that differ between windows at `from` and `to` (every line when they share none).
void clipmapChangedLines(int level, glm::ivec2 from, glm::ivec2 to, int texture_size,
                         std::vector<ClipmapLine>& out);

class ClipmapHeights {
 public:
  void reset(const ClipmapLayout& layout, const Heightfield& field);
  // Moves every level's window to `corners` (toroidally: only the lines brought in are computed).
  void update(std::span<const glm::ivec2> corners);
  // Recomputes every texel for `corners` (the reference the toroidal update is tested against).
  void rebuild(std::span<const glm::ivec2> corners);
  bool valid() const { return valid_; }
  std::span<const glm::ivec2> corners() const { return corners_; }
  // Level l's N × N texels (h0, h1), row-major by texel z.
  std::span<const glm::vec2> level(int l) const {
    return {texels_.data() + std::size_t(l) * std::size_t(n_) * std::size_t(n_), std::size_t(n_) * n_};
  }
  glm::vec2 at(int l, glm::ivec2 g) const {
    const int mask = n_ - 1;
    return texels_[(std::size_t(l) * n_ + std::size_t(g.y & mask)) * n_ + std::size_t(g.x & mask)];
  }
  // The texel value for lattice point g of level l (computed from the heightfield).
  glm::vec2 compute(int l, glm::ivec2 g) const;
  const std::vector<ClipmapLine>& lastLines() const { return lines_; }
  std::size_t bytes() const { return texels_.size() * sizeof(glm::vec2); }

 private:
  void writeLine(const ClipmapLine& line, glm::ivec2 corner);
  const Heightfield* field_ = nullptr;
  int levels_ = 0, n_ = 0;  // n_ = N, the texture size
  std::vector<glm::vec2> texels_;
  std::vector<glm::ivec2> corners_;
  std::vector<ClipmapLine> lines_;
  bool valid_ = false;
};

// ---- The LOD method ("clipmap") ----
// build(): the error analysis (rings.h's profile), then n: LodConfig::clipmapRingSize when > 0 (the bound is
// stated, not held), else the smallest n whose bound meets LodConfig::clipmapErrorPx for
// ringProjectionScale_px (n = 1023 if none does; errorBoundPx() says what it reaches). select() ignores its
// τ, updates the heights toroidally and culls blocks against the terrain and the frustum.
class ClipmapLod final : public LodMethod {
 public:
  std::string_view name() const override { return "clipmap"; }
  Status build(const Heightfield& field, const LodConfig& config) override;
  void select(const View& view, float error_px, DrawList& out) override;
  const StaticMesh* staticMesh() const override { return &static_mesh_; }
  LodStats stats() const override { return stats_; }
  void drawnTriangles(const View& view, const DrawList& list, TriangleMesh& out) const override;
  DrawKind drawKind() const override { return DrawKind::Clipmap; }

  const ClipmapLayout& layout() const { return layout_; }
  const ClipmapMesh& mesh() const { return mesh_; }
  const ClipmapHeights& heights() const { return heights_; }
  // True when n came from clipmapRingSize rather than from τ.
  bool ringSizeGiven() const { return ring_size_given_; }
  float errorBoundPx(const View& view) const;
  // The last select()'s toroidal height update alone, ms.
  double lastUpdateMs() const { return last_update_ms_; }

 private:
  const Heightfield* field_ = nullptr;
  ClipmapLayout layout_;
  RingErrorProfile profile_;
  ClipmapMesh mesh_;
  StaticMesh static_mesh_;
  ClipmapHeights heights_;
  LodStats stats_;
  bool ring_size_given_ = false;
  double last_update_ms_ = 0.0;
};

}  // namespace krajina
