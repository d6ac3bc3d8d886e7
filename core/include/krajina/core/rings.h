// clang-format off
// The thesis's own LOD method ("Model – vlastní metoda", thesis ch. 3; measured in ch. 4, Table 2): nested
// square rings of decreasing detail around the camera, built once as a quarter, stitched where two levels
// meet, mirrored twice to the whole mesh. The topology never changes: as the camera moves the mesh follows
// it and only the heights are re-read. krajina adds what the thesis lacked: the centre snaps to the coarsest
// step (no vertex swims), vertices morph toward the coarser level near a ring's outer edge (nothing pops),
// rings are culled per quadrant against the frustum, and the ring extents follow from a screen-space error.
//
// Layout (in heightmap samples; Δ metres per sample). Level k = 0..L−1 has step s_k = 2^k and an outer
// half-side a_k (a multiple of s_{k+1}); it covers the square ring a_{k−1} < max(|x|, |z|) ≤ a_k around the
// centre (level 0 the whole square). Cells are split in the "union jack" pattern — a cell whose world lattice
// index (I, J) has I + J even along (0,0)–(1,1), odd along (1,0)–(0,1) — which the mirroring keeps and which
// nests: every level-k triangle lies inside one level-(k+1) triangle, whichever diagonal that one takes. The
// row of coarse cells along a ring's inner edge splits its triangle on that edge at the fine midpoint (the
// thesis's "special triangles", Figure 3.3): no holes, no T-junctions.
//
// What the GPU computes (drawKind() is Rings: gl/shaders/terrain_rings.vert)
// -----------------------------------------------------------------------------------------------------
// staticMesh()->positions[v] = (lx, k, lz): the offset from the mesh centre in metres (x, z; multiples of
// s_k·Δ) and, in y, the vertex's level k (a small integer stored as float). The DrawList carries
//   ranges        the sections to draw: indices into staticMesh()->indices, baseVertex 0, level = the
//                 section's level, morph 0;
//   instances[k]  NOT draws (quadrantMask 0) but the table of level k's parameters, indexed by level:
//                 origin_m = the snapped centre O (world x, z; the same in every entry), size_m = s_k·Δ,
//                 morphStart_m / morphEnd_m = the band of d (below) over which level k morphs to level k+1
//                 (morphEnd_m <= morphStart_m: it never morphs), variant = the coarsest level's parity.
// For a vertex (lx, k, lz), the camera at world C (x, z), the terrain extent X = (W−1)·Δ, Z = (H−1)·Δ:
//   p  = O + (lx, lz)                     world x, z of the vertex's lattice point
//   q  = clamp(p, (0, 0), (X, Z))         the drawn x, z
//   d  = max(|p.x − C.x|, |p.z − C.z|)    Chebyshev distance to the camera (not to O)
//   α  = clamp((d − morphStart_m) / (morphEnd_m − morphStart_m), 0, 1), or 0 if morphEnd_m <= morphStart_m
//   g  = round(p / size_m)                integer lattice coordinates on level k
//   e  = size_m · (1, σ)                  if g.x and g.z are both odd (the centre of a level-(k+1) cell),
//                                         σ = +1 if floor(g.x/2) + floor(g.z/2) is even, else −1 (its diagonal)
//   e  = size_m · (g.x odd, g.z odd)      otherwise (an edge midpoint: along the edge; a coarse vertex: 0)
//   α  = 0 unless p, p − e and p + e all lie on the terrain (0 ≤ x ≤ X, 0 ≤ z ≤ Z)   (the border rule)
//   h0 = H(q),  h1 = ½·(H(p − e) + H(p + e)),  H = Heightfield::sampleBilinear (= the R32F texture)
//   world = (q.x, h0 + α·(h1 − h0), q.z), minus the camera for camera-relative rendering.
// h1 is level k+1's surface at p, so a vertex with α = 1 lies on the coarser level. At a ring's outer edge
// α = 1, so the surface is continuous across it, while the camera moves and across every snap jump (below).
// Triangles the clamp collapses to zero area (outside the terrain) rasterise nothing; drawnTriangles() omits
// them. Watertight at the border: the clamp acts per vertex, shared vertices stay shared, a cell across the
// border is squeezed, not torn. Two vertices can clamp onto one border point; the border rule gives both the
// plain height H(q), so they still weld. When W−1 and H−1 are multiples of S, every border is a lattice line
// of every level, no drawn vertex is clamped and the rule changes nothing; otherwise the squeezed cells along
// the border may pop slightly at snap jumps.
//
// Snapping: O = S·round(C/S) per axis, S = s_{L−1} the coarsest step, so every vertex sits on its own level's
// lattice of samples and a jump maps the mesh onto the same world positions (nothing swims). A jump moves the
// level boundaries by S; the bands are placed so that every point a jump hands from level k to k+1 is fully
// morphed already (α_k = 1 for d ≥ a_k − S/2) and not yet morphing in level k+1 (α_{k+1} = 0 for d ≤ a_k + S/2):
// the drawn surface is the same just before and after a jump. O/S alternates in parity, and with it the
// coarsest level's world pattern, so the mesh holds that level in both patterns ("parity" sections) and
// select() draws the matching one.
//
// Memory: 12 B per vertex (StaticMesh) + 9 B on the CPU (lattice offset, level; for the height update) + 4 B
// per index. It does not grow with the heightmap, only with the layout.
// clang-format on
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"

namespace krajina {

// ---- Duplicate-vertex elimination while building (thesis Table 2) ----
// Values are those of LodConfig::ringDuplicateVariant. The builder makes each triangle's corners through a
// search whose scope these name; what a search misses becomes a duplicate vertex.
enum class RingDuplicateSearch : int {
  kNone = 0,                    // every triangle gets three new vertices
  kNeighbourBlock = 1,          // search the vertices of the neighbouring (previously built, finer) block
  kThisBlock = 2,               // search the vertices already made in this block
  kRecent = 3,                  // search only the recently made vertices of this block (one row's worth)
  kNeighbourAndThisBlock = 12,  // 1 + 2
  kNeighbourAndRecent = 13,     // 1 + 3
  // Not the thesis's, not selectable: every corner looks its position up in a hash map, so no position of
  // the quarter is made twice, in time linear in the triangles (the per-view layouts rebuild with it).
  kExact = 100,
};
inline constexpr std::array<RingDuplicateSearch, 6> kRingDuplicateSearches{
    RingDuplicateSearch::kNone,
    RingDuplicateSearch::kNeighbourBlock,
    RingDuplicateSearch::kThisBlock,
    RingDuplicateSearch::kRecent,
    RingDuplicateSearch::kNeighbourAndThisBlock,
    RingDuplicateSearch::kNeighbourAndRecent};
// "none", "1", "2", "3", "1+2", "1+3" (the thesis's names).
std::string_view ringDuplicateSearchName(RingDuplicateSearch search);
bool isRingDuplicateSearch(int value);

// ---- Layout ----
struct RingLevel {
  int step_samples = 1;    // s_k = 2^k
  int extent_samples = 0;  // a_k, the outer half-side (a multiple of s_{k+1})
  // Level k morphs to level k+1 as the Chebyshev camera distance d goes from morphStart to morphEnd
  // (samples); morphEnd <= morphStart: never (the coarsest level).
  float morphStart_samples = 0.0f;
  float morphEnd_samples = 0.0f;
};

struct RingLayout {
  std::vector<RingLevel> levels;  // finest first, steps doubling
  // True when every band fits between the zones a snap jump can touch (see the top), i.e. nothing pops.
  // The thesis's layout has no room in ring 1: its band is one step wide there, and ring 1 pops at jumps.
  bool popFree = false;
  int snapStep_samples() const { return levels.empty() ? 1 : levels.back().step_samples; }
  int extent_samples() const { return levels.empty() ? 0 : levels.back().extent_samples; }
  // Quarter-mesh triangles of one diagonal pattern, times four.
  std::uint64_t triangles() const;
};

// The thesis's layout: `levels` levels of `steps` steps each (a_k = steps·s_k). With 6 levels of 32 steps
// it has 39 552 triangles ("about 40 000") and reproduces the vertex counts of Table 2.
// Precondition: levels >= 1, steps even and >= 2.
RingLayout thesisRingLayout(int levels = 6, int steps = 32);

// How far each level strays from the heightmap, over the whole map (the mesh goes everywhere).
struct RingErrorProfile {
  // levelError_m[k] = δ_k: a bound on |heightmap − level-k surface| at every sample (δ_0 = 0: level 0 has a
  // vertex on every sample). Computed bottom-up: within a level-(k−1) cell the difference between the two
  // surfaces is linear on its triangles, so δ_k ≤ the finer cell's signed error bounds plus the morph deltas
  // at its corners; exact for level 1, slightly conservative above.
  std::vector<float> levelError_m;
  // morphDelta_m[k] = ε_k: the largest |H(v) − h1(v)| over level-(k−1) lattice points v, how far a
  // level-(k−1) vertex moves when it morphs to level k (ε_0 = 0).
  std::vector<float> morphDelta_m;
  // The same two bounds per region: the map cut into square blocks of blockSamples² samples (a power of two,
  // aligned to sample 0), blockError_m[k][b] ≥ |heightmap − level-k surface| at every sample of block b,
  // blockMorph_m[k][b] ≥ |H(v) − h1(v)| over the level-(k−1) lattice points v of every level-k cell that
  // meets block b (so a level-(k−1) triangle in b morphs by at most that). Max over the blocks = the whole
  // map's value. blockMinH/MaxH: the block's height range. Block b = bz·blocksX + bx.
  int blockSamples = 0, blocksX = 0, blocksZ = 0;
  std::vector<std::vector<float>> blockError_m, blockMorph_m;
  std::vector<float> blockMinH_m, blockMaxH_m;
  double ms = 0.0;
};
// Levels 0..max_level (max_level >= 0). Cost: 9 height reads per cell of every level, ~(3/4)·samples·9 in
// all (1025²: ~10 ms, 16385²: ~5 s here); memory: the cell bounds of two levels, at most samples/4 × 8 B.
// block_samples: the region size (a power of two; 0 picks the smallest ≥ 64 with at most 64 × 64 blocks);
// the region bounds add 8 B per block and level.
RingErrorProfile analyseRingErrors(const Heightfield& field, int max_level, int block_samples = 0);

// Screen-space error in pixels of a vertical error δ at distance d: δ·projectionScale_px / d, with
// projectionScale_px = viewportHeight_px / (2·tan(fovY/2)).
float projectionScalePx(const View& view);

// Extents from τ (K = projection_scale_px): level k >= 1 first appears at a Chebyshev distance from the
// camera d ≥ a_{k−1} − S/2 (whatever the snap), where δ_k·K/d ≤ τ; a band starts where (δ_k + ε_{k+1})·K/d
// ≤ τ (a morphing level strays at most δ_k + ε_{k+1}); a band is at least two coarser steps wide and lies
// between the zones a snap jump can touch. The horizontal Chebyshev distance never exceeds the true one, so
// the error at every sample is ≤ τ but for the projection's off-axis stretch (depth < distance off the view
// axis: at most ~1.8× in the corners of a 60°, 16:9 view), which the whole-map worst-case δ covers in
// practice (RingsTest measures it). The coarsest level reaches the far side of the terrain from anywhere on
// it. Of the level counts, the one with fewest triangles. Always pop-free.
RingLayout ringLayoutForError(const RingErrorProfile& profile, const Heightfield& field, float error_px,
                              float projection_scale_px);

// The layout from τ for the smallest τ (found by bisection) whose layout has at most `triangles` triangles;
// *error_px gets that τ. When even the coarsest pop-free layout is larger, that one.
RingLayout ringLayoutForTriangles(const RingErrorProfile& profile, const Heightfield& field,
                                  std::uint64_t triangles, float projection_scale_px,
                                  float* error_px = nullptr);

// ---- Per-view layouts from the region bounds (LodConfig::ringRegionBounds) ----
// The screen error of a vertical error δ at a visible point of depth w (the clip w) is at most δ·G/w, G =
// ½·viewport height·(|VP₁₁| + |VP₁₃|) (the projection's y row; 1.15·K at most for 60°); and a visible point
// has w ≥ cos θ·(its Chebyshev distance), θ the angle of the view's corner rays. So the points of block b
// at Chebyshev distance ≥ r from the camera show at most δ_b·G / max(w_min(b, r), cos θ·max(r, d_b)), with
// w_min(b, r) the smallest w over the block's box (its height range) minus the square of half-side r. Blocks
// outside the frustum show nothing.
struct RingViewReach {
  // appear_samples[k] (k ≥ 1): the smallest Chebyshev distance r from the camera such that every visible
  // point at ≥ r drawn at level k shows ≤ τ; morph_samples[k]: the same for level k while it morphs to k+1
  // (δ_k + ε_{k+1}). Index 0 of appear is 0.
  std::vector<double> appear_samples, morph_samples;
};
RingViewReach ringViewReach(const RingErrorProfile& profile, const Heightfield& field, const View& view,
                            float error_px);
// Extents and bands from such distances (the rules of ringLayoutForError, with the per-view distances in
// place of the whole map's).
RingLayout ringLayoutForReach(const RingViewReach& reach, const Heightfield& field);
// The largest error (pixels) `layout` can show for `view` by the region bounds.
float ringViewErrorBoundPx(const RingLayout& layout, const RingErrorProfile& profile,
                           const Heightfield& field, const View& view);

// The largest screen-space error (pixels) the layout can show for `view`'s projection, by the same distances.
float ringErrorBoundPx(const RingLayout& layout, const RingErrorProfile& profile, float spacing_m,
                       float projection_scale_px);

// ---- The mesh ----
// A contiguous run of the index buffer: one level's cells of one quadrant, in one of the two rectangles of
// its ring (the "side" rows next to the finer level, then the full-width "top" rows).
struct RingSection {
  std::uint32_t firstIndex = 0;
  std::uint32_t indexCount = 0;
  std::uint32_t vertexCount = 0;  // distinct vertices its triangles use
  int quadrant = 0;               // 0 (+x,+z), 1 (−x,+z), 2 (+x,−z), 3 (−x,−z)
  int level = 0;
  int parity = -1;  // −1: always drawn; 0/1: the coarsest level, drawn when (O.x + O.z)/S has this parity
  glm::ivec2 lo{0}, hi{0};  // local bounds in samples
};

struct RingMesh {
  std::vector<glm::ivec2> local_samples;  // per vertex: offset from the centre in samples
  std::vector<std::uint8_t> level;        // per vertex: its level (the finest ring whose square holds it)
  std::vector<std::uint32_t> indices;     // counter-clockwise seen from above
  std::vector<RingSection> sections;
  std::uint64_t drawnTriangles = 0;  // one diagonal pattern: what a full draw shows
  double buildMs = 0.0;
  std::uint64_t vertices() const { return local_samples.size(); }
  std::uint64_t triangles() const { return indices.size() / 3; }
  // Bytes as krajina stores them: 12 B GPU position + 9 B CPU lattice data per vertex, 4 B per index.
  std::uint64_t bytes() const { return vertices() * 21 + indices.size() * 4; }
  // Bytes as the thesis stored them: position, normal, texture coordinate (32 B) per vertex, 12 B per
  // triangle. Its Table 2 memory column is exactly this (e.g. none: 118 656·32 + 39 552·12 B = 4 171 kB).
  std::uint64_t thesisBytes() const { return vertices() * 32 + triangles() * 12; }
};

// Builds the quarter with `search`, then mirrors it twice. both_parities adds the coarsest level's cells in
// the other diagonal pattern (runtime meshes); without it (the thesis's mesh) every section has parity −1.
// Precondition: a layout from thesisRingLayout or ringLayoutFor… (extents multiples of the next step).
RingMesh buildRingMesh(const RingLayout& layout, RingDuplicateSearch search, bool both_parities);

// The thesis's model update: the drawn height of every vertex (the formula above, with heights read at the
// lattice samples) for centre `origin_samples` (a multiple of the snap step) and camera x, z in samples.
// Precondition: heights.size() == mesh.vertices().
void updateRingHeights(const RingMesh& mesh, const RingLayout& layout, const Heightfield& field,
                       glm::ivec2 origin_samples, glm::vec2 camera_samples, std::span<float> heights);

// The snapped centre for a camera at world x, z (metres).
glm::ivec2 ringOrigin(const RingLayout& layout, float spacing_m, double camera_x_m, double camera_z_m);

// ---- Thesis Table 2 ----
struct ThesisTable2Row {
  RingDuplicateSearch search;
  int vertices;
  int memory_kB;
  int build_ms;   // machine 3: Pentium Dual-Core E5200
  int update_ms;  // machine 3
};
std::span<const ThesisTable2Row> thesisTable2();

struct RingTable2Row {
  RingDuplicateSearch search = RingDuplicateSearch::kNone;
  std::uint64_t vertices = 0;
  std::uint64_t triangles = 0;
  double thesisMemory_kB = 0.0;  // thesisBytes() / 1024, comparable with the thesis's column
  double memory_kB = 0.0;        // bytes() / 1024, as krajina stores it
  double buildMs = 0.0;          // median
  double updateMs = 0.0;         // median of updateRingHeights over the whole mesh
};
// Builds the thesis's mesh (thesisRingLayout()) with each variant `repetitions` times and times it and its
// height update on `field` (the thesis used a 1025² heightmap). Precondition: repetitions >= 1.
std::vector<RingTable2Row> measureRingTable2(const Heightfield& field, int repetitions);
// The rows beside the thesis's, as a Markdown table (what `krajina bench rings` prints).
std::string ringTable2Markdown(std::span<const RingTable2Row> rows);

// ---- The LOD method ("rings") ----
// build(): the error analysis, then the layout: from τ = LodConfig::ringErrorPx when that is > 0 — with
// ringRegionBounds (the default) per view: select() finds the distances the view's visible blocks need
// (ringViewReach), keeps the layout while ringViewErrorBoundPx ≤ τ and it is at most kRingShrink × the
// needed layout's triangles, else makes a layout for the distances × (1 + kRingMargin) and rebuilds the
// mesh (a new topology: StaticMesh::revision; the surface can change at that frame); build() starts with
// the coarsest layout. Without region bounds, one layout for ringProjectionScale_px from the whole map's
// bounds (a guarantee, which on a rough map costs many triangles: the worst cell sets every distance). Else
// the smallest τ that fits LodConfig::ringTriangles, or with ringTriangles = 0 the thesis's layout.
// select() ignores its τ (the layout's τ is the build's; errorBoundPx() states what a view gets) and culls
// the sections against the frustum with the heightfield's min/max heights.
// Memory: see the top; build needs the error analysis's cell bounds for a moment (8 B per 4 samples).
class RingsLod final : public LodMethod {
 public:
  std::string_view name() const override { return "rings"; }
  Status build(const Heightfield& field, const LodConfig& config) override;
  void select(const View& view, float error_px, DrawList& out) override;
  const StaticMesh* staticMesh() const override { return &static_mesh_; }
  LodStats stats() const override { return stats_; }
  void drawnTriangles(const View& view, const DrawList& list, TriangleMesh& out) const override;
  DrawKind drawKind() const override { return DrawKind::Rings; }

  const RingLayout& layout() const { return layout_; }
  const RingMesh& ringMesh() const { return mesh_; }
  const RingErrorProfile& errorProfile() const { return profile_; }
  // The τ the layout was made for (ringErrorPx, or the bound the triangle budget achieved, for
  // ringProjectionScale_px); 0 for the thesis's layout.
  float layoutErrorPx() const { return layout_error_px_; }
  // The whole map's bound for the view's projection; with region bounds the current layout's for the view.
  float errorBoundPx(const View& view) const;
  // With region bounds: how often select() has rebuilt the mesh for a new layout.
  std::uint64_t meshRebuilds() const { return mesh_rebuilds_; }
  bool regionBounds() const { return region_bounds_; }
  // The largest change of any drawn height when the camera moves `step_m` horizontally (the morph's slope).
  float popBound_m(float step_m) const;
  // The thesis's update for the camera of `view`: every vertex's drawn height (updateRingHeights).
  void updateHeights(const View& view, std::vector<float>& heights) const;

 private:
  void rebuildMesh();
  const Heightfield* field_ = nullptr;
  bool region_bounds_ = false;
  RingDuplicateSearch search_ = RingDuplicateSearch::kRecent;
  std::uint64_t mesh_rebuilds_ = 0;
  RingLayout layout_;
  float layout_error_px_ = 0.0f;
  RingErrorProfile profile_;
  RingMesh mesh_;
  StaticMesh static_mesh_;
  LodStats stats_;
};

}  // namespace krajina
