// CDLOD: Continuous Distance-Dependent Level of Detail for Rendering Heightmaps (F. Strugar, JGT 2009).
//
// A min/max quadtree over the heightfield; each frame the nodes within their LOD range (measured as true 3-D
// distance) are selected with frustum culling, and every selected node is drawn with ONE shared N×N grid mesh
// (N = LodConfig::cdlodGridQuads), displaced from the height texture in the vertex shader. A node whose
// children are only partly within their finer range draws only the quadrants the children leave
// (GridInstance::quadrantMask). Vertices morph continuously to the next coarser level over the last part of
// each range, so nothing pops and no stitching is needed; a sixteenth of a node that is wholly past its morph
// is drawn with the next level's grid (GridInstance::coarseMask), the same surface in a quarter of the
// triangles. Unlike Strugar's, the ranges are per node, from
// each node's own bound on its error (below): where the terrain is smooth, coarse levels come close.
//
// ## The shared grid (LodMethod::staticMesh)
// positions[v] = (i/N, 0, j/N) for v = j·(N+1) + i, i, j = 0..N (i east, j south).
// Quad (i, j) has corners a = (i,j), b = (i+1,j), c = (i,j+1), d = (i+1,j+1) and the triangles (a, c, b) and
// (b, c, d): counter-clockwise seen from above, every diagonal from north-east (b) to south-west (c). The
// same diagonal everywhere is what makes a fully morphed grid coincide with the next coarser one.
// The node is cut into 16 sub-blocks of m = N/4 quads a side: sub-block s = 4·quadrant + sub-quadrant (both
// NW, NE, SW, SE: quadrant k covers i >= N/2 iff k is odd, j >= N/2 iff k >= 2; the sub-quadrant likewise
// within it; cdlodSubBlockI/J). The index buffer is
//   16 fine runs of 6·m² indices, run s = [s·6m², (s+1)·6m²), its quads in rows (j) then columns (i): so
//   quadrant k's four runs are contiguous, [k·6·(N/2)², (k+1)·6·(N/2)²);
//   then (N >= 8) 16 coarse runs of 6·(m/2)² indices, run s from 16·6m² + s·6(m/2)²: the same sub-block's
//   quads two a side, on the even vertices only, triangulated the same way (a = (i, j), b = (i+2, j),
//   c = (i, j+2), d = (i+2, j+2); (a, c, b), (b, c, d)) — the next level's grid over it (cdlodSubBlockRun).
// A full node (quadrantMask 0xF, coarseMask 0) is one draw of the 6·N² fine indices; otherwise each drawn
// sub-block (its quadrant's bit set) draws its coarse run if its bit in coarseMask is set, else its fine run
// (runs that follow each other in the buffer are merged into one draw).
//
// Coarse sub-blocks: the selection sets bit s of coarseMask only where the sub-block's box (its square, cut
// at the terrain's edge, with the node's height bounds) is at least 0.99·R_max from the camera, R_max the
// largest R over the (cut) square, which is at one of its corners as R is bilinear. Then every vertex of the
// sub-block's closed square has its target in the box, d >= 0.99·R(t) and k = 1 (with 0.5 % of the band to
// spare for float rounding, the snap below), so every odd vertex sits bit-exactly on an even one and the fine
// run's triangles are either collapsed (two equal corners: they cover nothing) or exactly the coarse run's —
// the drawn surface, and so every bound below, is the same with or without coarse runs
// (CdlodTest.CoarseSubBlocksAreFullyMorphedAndDrawTheSameTriangles compares the two). A fine sub-block beside
// a coarse one shares the edge, whose vertices are in the coarse one's box, so they are at k = 1 on both
// sides too: no T-junction. Across a node's edge the neighbour computes the same k there (the section below).
// A coarse sub-block costs a quarter of the fine run's triangles and vertex-shader work.
//
// ## The vertex position — what the vertex shader computes (and cdlodGridVertex, the CPU twin)
// Per instance (GridInstance): o = origin_m, s = size_m, C = morphRange_m (the morph range R at the node's
// NW, NE, SW, SE corners), σ = morphStartFraction.
// Uniforms: N, E = (extentX, extentZ) of the heightfield, P = camera position (world, float),
// H(x, z) = Heightfield::sampleBilinear = the bilinear R32F height texture with texel centres on the samples,
// clamped to the edge.
// Attribute: g = position.xz of the shared grid vertex, in [0, 1]². Vector steps act per component (x, z).
//   1. ij = g·N                                 the grid indices, exact integers 0..N
//   2. q  = s / N                               the node's quad size
//   3. p  = o + ij·q                            the unmorphed vertex (may lie beyond the terrain's edge)
//   4. f  = ij − 2·floor(ij / 2)                1 on odd grid lines, else 0 (Strugar: fract(g·N/2)·2/N)
//   5. t  = p ≥ E ? E : o + (ij − f)·q          the even vertex it slides onto (its "target")
//   6. d  = length(vec3(t.x, H(t), t.y) − P)    true 3-D distance of the target
//   7. uv = p ≥ E ? (E − o)/s : (ij − f)/N     the target's place in the node (beyond the edge: the edge's)
//      R = mix(mix(C.NW, C.NE, u), mix(C.SW, C.SE, u), v)   (mix(a, b, w) = a(1−w) + bw)
//      m0 = σ·R, m1 = 0.99·R                    the target's morph band
//   8. k  = clamp((d − m0) / (m1 − m0), 0, 1);  k = k ≥ 0.995 ? 1 : k   (cdlodMorphK)
//  8b. a block centre (i and j odd, p < E): k = k + (1 − k)·(k_e·k_s)/4, k_e and k_s the k of steps 3–8 for
//      vertices (i + 1, j) and (i, j + 1), the block's east and south edge midpoints (cdlodCentreK; "Folds")
//   9. xz = p ≥ E ? E : o + (ij − f·k)·q        odd vertices slide onto their even neighbour (to −x / −z)
//  10. world = (xz.x, H(xz), xz.y)
// Differences from Strugar's shader, and why:
//  - k comes from the target's distance, not the vertex's own: the vertices that collapse onto one target
//    then (but for the block's centre, step 8b) share k, so each 2×2 block of quads shrinks uniformly and no
//    triangle collapses onto a line or folds before its morph completes (with the vertex's own k, a vertex at
//    k = 1 beside one at k = 0.996 makes zero-area slivers and T-junctions). Across a node edge the targets
//    of edge vertices lie on the edge, so both sides still agree.
//  - The block centre leads (step 8b): without it one triangle of a 2×2 block is a sliver when its targets'
//    k differ by the whole band ("Folds", below); the centre is inside one block of one node, so no other
//    block or node needs to agree on its k.
//  - The morph range is per node, not per level (the nodes' own error bounds, below), and interpolated
//    bilinearly from the corners: each corner's R is the largest of the (up to four) same-level nodes
//    meeting there, so along a shared edge both nodes compute the same R from the same two corners
//    (mix with weight 0 or 1 is exact) and the same k.
//  - k snaps to 1 from 0.995: a collapse completes exactly instead of leaving sub-centimetre slivers (the
//    jump is 0.5 % of a quad side, at the far end of the band; with 0.999 the T-junction check already finds
//    vertices within 1 mm of an edge).
//  - The edge rule (p ≥ E) folds the part of a border node beyond the terrain onto the terrain's edge
//    (terrains whose size is not a multiple of the node size): such vertices neither leave the edge nor morph
//    along it, and the fully morphed grid is still the coarser level's grid clamped the same way.
// Evaluate step 9 in exactly this form: at k = 1, (ij − f·k) is the even neighbour's integer index, so the
// morphed vertex is bit-identical to it; grid positions o + ij·q are exact in float whenever the spacing is
// (e.g. an integer or dyadic number of metres), so vertices shared by neighbouring nodes are bit-identical.
// Camera-relative output is world − P. Triangles with two identical vertices (a completed collapse) cover no
// pixel, and the CPU twin drops them. The top level never morphs (its corners' R = 1e30).
//
// ## Per-node error bounds and ranges (CdlodNodeRanges)
// A vertical error δ at distance d covers at most δ·K/d pixels, K = (viewportHeight/2)/tan(fovY/2)·A, where
// A = sqrt(1 + t²)·sqrt(1 + t²(1 + aspect²)), t = tan(fovY/2), is the worst growth of a vertical segment's
// projection away from the view axis (1 at the centre, ~1.8 in the corners of a 16:9 view at 60°): the
// contract's δ·height/(2·d·tan(fovY/2)) holds on the view axis, and A makes it hold everywhere on the screen.
// With λ = K/τ, an error ε is within τ from distance ε·λ on.
//
// ε(n), for a level-L node n: the largest |h(sample) − level-(L+1) grid at the sample| over the samples of
// n's closed footprint (the level-(L+1) grid over n is what n draws fully morphed), then nested:
// ε(n) = max(ε(n), ε(children)). Both surfaces are linear on every full-resolution triangle (the diagonals
// nest), so the largest difference is at a sample: the bound is exact before nesting. cdlodNodeErrors.
//
// Each node has a morph range R(n) = a(n)·λ + b(n): its targets finish morphing at 0.99·R(t) ≥ 0.99·R(n),
// and the selection keeps n (does not leave it to its parent) while the camera is within
// R̂(n) = â(n)·λ + b̂(n) of n's box, â and b̂ the largest a and b over n and its 8 neighbours (so
// R̂(n) ≥ every corner R over n); its children are visited only while the camera is within σ_L·R(n) of the
// box (no child's R̂ reaches further, by the nesting bound below). σ_L = 1 − f at level 0, else 1 − f/2
// (f = cdlodMorphFraction); the band width is w_L = 0.99 − σ_L. Built level by level from the finest, a(n)
// and b(n) are the smallest values with
//   (error)     a ≥ ε(n)/0.99: where n's targets are fully morphed (d ≥ 0.99·R(t) ≥ 0.99·R(n)) the
//               level-(L+1) grid is within τ; and where a parent draws a quadrant c unmorphed, the camera is
//               beyond R̂(c) ≥ ε(c)·λ/0.99, which bounds that level-L grid;
//   (nesting)   σ_{L+1}·a(X) ≥ â(y) and σ_{L+1}·b(X) ≥ b̂(y) + 1.01·D(y) for every level-L node y that
//               shares a stretch of edge with X — X's 4 children and the 8 children of its 4 edge
//               neighbours that lie along its sides (D(y) = the 3-D diagonal of y's box): where a selected
//               level-L node y shares an edge with the coarser X, every point of X there is within
//               R̂(y) + D(y) of the camera, short of X's morph start σ·R(t) ≥ σ·R(X) — so X is not morphing
//               there; and no level-L node shares an edge with a level-(L+2) one Z, since the level-(L+1)
//               quadrant X of Z next to y would have been kept (d ≤ R̂(y) + D(y) ≤ σ·R(X) < R̂(X)); the finer
//               side is fully morphed there, because the same-level node it borders was not kept
//               (d > R̂ ≥ the corner R's of that edge). Nodes that touch only at a point need no bound: two
//               node footprints of levels L and L' ≥ L that meet at a single point meet at a corner of both
//               (the level-L' grid of node corners contains the level-L one), and node corners are even at
//               every level: both draw that vertex at the sample, unmoved, whatever their levels and k — no
//               edge is shared, so there is nothing to crack (CdlodTest.NodesAtALevelBoundaryMeetWith-
//               FullyMorphedVertices checks every shared edge over 50 views; point contacts two or more
//               levels apart did not occur in them, nor over 60 views of a plain with one rough block);
//   (band)      w_L·b ≥ q_L: the morph band spans at least one quad of the level, so a camera move of m
//               metres changes a target's k by at most m/q_L and slides a vertex by at most √2·m (a block
//               centre 1.5·√2·m) — ε alone can make R, and the band, as short as one likes where the terrain
//               is smooth (CdlodTest.NoPoppingWhenTheCameraTakesASmallStep bounds the slide by it);
//   (smooth)    only for the nodes the terrain's edge cuts (the last column and row of a level when the
//               terrain's size is not a multiple of the node size): a(n) ≥ a(m)/κ_L and b(n) ≥ b(m)/κ_L for
//               the 8 neighbours m, κ_L = 1 + w_L·N/4: every corner R of n is in [R(n), κ_L·R(n)], so R
//               changes by at most w_L·R(n)/2 between targets two quads apart;
//   (folds)     only for those nodes too: w_L·b ≥ 1.1·s/(0.995 − σ_L/2), s = hypot(2·q_L, g(n)), g(n) = the
//               largest height step between neighbouring level-(L+1) vertices over n (s bounds
//               |d(t) − d(t')| for targets t, t' two quads apart), so that targets two quads apart are never
//               at k = 0 and k = 1 (with R ≥ b and the smoothness above, with 10 % to spare).
// Folds: take a 2×2 block of quads with NW target t0, t1 two quads east of it and t2 two quads south; the
// vertices sliding onto t0 share k0 — (1,0) west, (0,1) north, and the centre (1,1) diagonally with k_c —,
// vertex (2,1) slides north onto t1 with k1, vertex (1,2) west onto t2 with k2. Of the block's 8 triangles
// 7 keep their orientation (or collapse onto coinciding vertices) for every k0, k1, k2 in [0, 1] as long as
// k0 ≤ k_c < (1 + k0)/2 (the one of them that constrains k_c, (1,0)–(0,1)–(1,1), has doubled area
// (1 − k0)(1 + k0 − 2·k_c) in quads²); the 8th, (1,1)–(1,2)–(2,1), has doubled area
// (1 + k_c)² − (k_c − k1)(k_c − k2). With k_c = k0 (before step 8b) that is zero at k0 = 0 with k1 = k2 = 1:
// a sliver, and a T-junction, wherever a band is crossed within two quads — which, with per-node ranges, a
// rough node beside a smooth one does (CdlodTest.NoBlockTriangleTurnsOverOrBecomesASliver finds such blocks
// on a plain with rough patches; without the lead, CdlodTest.OnAPlainWithRoughPatchesWatertightAndWithinTau
// finds T-junctions in 17 of its 50 views). Before #14's fifth CDLOD pass the ranges ruled it out everywhere
// by the (smooth) and (folds) terms above, at 1.5–1.7× the triangles on the rough 4097² map. Step 8b's k_c =
// k0 + (1 − k0)·k1·k2/4 instead keeps the 8th triangle's doubled area ≥ 0.926 quads² for every k0, k1, k2 (≥
// 1 at k0 = 0, k1 = k2 = 1), and k_c − k0 = (1 − k0)·k1·k2/4 < (1 − k0)/2; k_c = 0 where the block is
// unmorphed (k0 = 0 and k1·k2 = 0: the level's own grid), k_c = 1 where it is fully morphed (k0 = 1). A
// centre lies inside one block of one node, never on a node's edge, so the nesting argument above is
// unchanged. Where the terrain's edge cuts a node, vertices beyond it fold onto the edge and the blocks there
// are not square, so those nodes keep the (smooth) and (folds) terms (and the centres on or beyond the edge
// do not lead: they collapse with their neighbours there). The top level never morphs. The morph tolerance:
// while it morphs, a vertex lies between its level-L and level-(L+1) places, and the mesh's error there is
// neither level's exactly; cdlod_test.cpp allows 25 % of τ.
//
// ## Memory
// Min/max quadtree: 4 B per node (uint16 min and max, quantised conservatively over the terrain's height
// range). The per-node ranges add 20 B per node (ε, a, b, â, b̂ as float). (4/3)·(samples/N²) nodes:
// 16385² at N = 16: 1.4 M nodes, 5.6 MB + 28 MB = 0.021 + 0.104 B per sample; at N = 64 (the automatic grid
// there): 87 381 nodes, 0.35 MB + 1.75 MB = 0.0013 + 0.0065 B per sample; 4097² at N = 8 (the automatic
// grid): 349 525 nodes, 1.4 MB + 7.0 MB = 0.083 + 0.42 B per sample. Plus the shared grid: 12 B·(N+1)² + 30
// B·N² with the coarse runs (N = 16: 11 kB; N = 64: 172 kB), and the table of distinct vertices per quadrant
// states that DrawList::vertices is counted from (17^4 entries, 334 kB).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"

namespace krajina {

// Implicit min/max quadtree (no pointers): level L has nodesX(L)·nodesZ(L) nodes, node (x, z) covering the
// samples [x·Q, (x+1)·Q] × [z·Q, (z+1)·Q] (Q = leafQuads·2^L, inclusive, cut at the terrain's border); its
// children are (2x + a, 2z + b) at level L − 1. The top level has a single node.
class CdlodQuadtree {
 public:
  // Precondition: leaf_quads >= 1, field not empty.
  void build(const Heightfield& field, int leaf_quads);

  int levelCount() const { return int(levels_.size()); }
  int leafQuads() const { return leaf_quads_; }
  int nodeQuads(int level) const { return leaf_quads_ << level; }  // sample steps per node side
  int nodesX(int level) const { return levels_[std::size_t(level)].nx; }
  int nodesZ(int level) const { return levels_[std::size_t(level)].nz; }

  // Conservative bounds (m) of the heights of the node's samples, hence of the bilinear surface over it.
  float minHeight(int level, int x, int z) const { return dequantise(node(level, x, z).lo); }
  float maxHeight(int level, int x, int z) const { return dequantise(node(level, x, z).hi); }
  float maxHeightRange(int level) const { return levels_[std::size_t(level)].maxRange_m; }

  std::size_t nodeCount() const;
  std::size_t bytes() const { return nodeCount() * sizeof(MinMax); }
  // The bytes build() would allocate for a width × height terrain (no need to build it).
  static std::size_t bytesFor(int width, int height, int leaf_quads);

 private:
  struct MinMax {
    std::uint16_t lo, hi;
  };
  struct Level {
    int nx = 0, nz = 0;
    float maxRange_m = 0.0f;
    std::vector<MinMax> nodes;  // row-major, z then x
  };
  const MinMax& node(int level, int x, int z) const {
    const Level& l = levels_[std::size_t(level)];
    return l.nodes[std::size_t(z) * std::size_t(l.nx) + std::size_t(x)];
  }
  float dequantise(std::uint16_t v) const { return base_m_ + float(v) * step_m_; }

  int leaf_quads_ = 1;
  float base_m_ = 0.0f, step_m_ = 1.0f;
  std::vector<Level> levels_;
};

// δ_L for L = 0 .. level_count − 1: the largest |h(sample) − level-L grid surface at the sample| over the
// terrain, the level-L grid having a vertex every 2^L samples (and on the last sample) and triangulated like
// the shared grid. δ_0 = 0. Cost: one pass over the samples per level.
std::vector<float> cdlodLevelErrors(const Heightfield& field, int level_count);

// K: pixels covered by 1 m of vertical error at 1 m distance, worst case over the viewport (see above).
float cdlodPixelsPerMetre(const View& view);

// ε per node, per level (row-major like the quadtree): the largest |h(sample) − level-(L+1) grid| over the
// node's closed footprint, before nesting (see above). Cost: one pass over the samples per level.
std::vector<std::vector<float>> cdlodNodeErrors(const Heightfield& field, const CdlodQuadtree& tree);

// The per-node error bounds and morph ranges of the section above.
class CdlodNodeRanges {
 public:
  // `tree` built over `field`; morph_fraction f in [0.05, 0.95].
  void build(const Heightfield& field, const CdlodQuadtree& tree, float morph_fraction);

  // ε(n), nested.
  float error(int level, int x, int z) const { return node(level, x, z).error_m; }
  // R(n) and R̂(n) for λ = K/τ (m).
  float range(int level, int x, int z, float lambda) const {
    const Node& n = node(level, x, z);
    return n.a * lambda + n.b;
  }
  float keepRange(int level, int x, int z, float lambda) const {
    const Node& n = node(level, x, z);
    return n.aHat * lambda + n.bHat;
  }
  // σ_L, and the level's largest node diagonal D_L (a bound on every D(y) of the level).
  float morphStartFraction(int level) const { return level == 0 ? 1.0f - f_ : 1.0f - 0.5f * f_; }
  float nodeDiagonal(int level) const { return diagonal_m_[std::size_t(level)]; }
  std::size_t bytes() const;

 private:
  struct Node {
    float error_m = 0.0f, a = 0.0f, b = 0.0f, aHat = 0.0f, bHat = 0.0f;
  };
  struct Level {
    int nx = 0, nz = 0;
    std::vector<Node> nodes;
  };
  const Node& node(int level, int x, int z) const {
    const Level& l = levels_[std::size_t(level)];
    return l.nodes[std::size_t(z) * std::size_t(l.nx) + std::size_t(x)];
  }
  float f_ = 0.3f;
  std::vector<float> diagonal_m_;
  std::vector<Level> levels_;
};

// The shared mesh's index runs (see "The shared grid"): sub-block s = 4·quadrant + sub-quadrant, both in
// NW, NE, SW, SE order; its place in the grid, and its fine or coarse run of indices. Coarse runs exist for
// N >= 8 (a sub-block of N/4 >= 2 quads a side).
inline bool cdlodHasCoarseRuns(int grid_quads) {
  return grid_quads >= 8;
}
inline int cdlodSubBlockI(int grid_quads, int sub) {
  return (sub >> 2 & 1) * (grid_quads / 2) + (sub & 1) * (grid_quads / 4);
}
inline int cdlodSubBlockJ(int grid_quads, int sub) {
  return (sub >> 3) * (grid_quads / 2) + (sub >> 1 & 1) * (grid_quads / 4);
}
struct CdlodRun {
  std::uint32_t first = 0, count = 0;
};
inline CdlodRun cdlodSubBlockRun(int grid_quads, int sub, bool coarse) {
  const auto m = std::uint32_t(grid_quads / 4), fine = 6 * m * m, s = std::uint32_t(sub);
  return coarse ? CdlodRun{16 * fine + s * (fine / 4), fine / 4} : CdlodRun{s * fine, fine};
}

// morphK = clamp((distance − start)/(end − start), 0, 1), snapped to 1 from 0.995.
float cdlodMorphK(float distance_m, float morph_start_m, float morph_end_m);

// Step 8b: the k of a block centre (odd i and j) from its own k0 (that of its NW corner's vertices) and the k
// of the block's east and south edge midpoints, vertices (i + 1, j) and (i, j + 1):
// k0 + (1 − k0)·c·k_east·k_south, c = kCdlodCentreLead (see "Folds"; the vertex shader is built with the
// same value, gl/src/terrain_drawer.cpp).
inline constexpr float kCdlodCentreLead = 0.25f;
float cdlodCentreK(float k0, float k_east, float k_south);

// The CPU twin of the vertex shader: world position of grid vertex (i, j), 0 ≤ i, j ≤ grid_quads, of `node`,
// seen from `camera_m` (steps 1–10 above). `morph_k`, when given, receives k.
glm::vec3 cdlodGridVertex(const Heightfield& field, const GridInstance& node, int grid_quads, int i, int j,
                          const glm::vec3& camera_m, float* morph_k = nullptr);

// LodConfig::cdlodGridQuads = 0: the grid for a map of this size: 8 quads up to 4097² samples (the fewest
// triangles: within 1.5× Geo-MipMapping's on the rough 4097² map, selection < 1 ms there), above that the
// power of two at or above the longer side / 256 (32 at 8193², 64 at 16385²), so that the finest level has at
// most 256² nodes and the selection on 16385² stays within 0.1 ms per frame (README, "LOD").
int cdlodAutoGridQuads(int width_samples, int height_samples);

// The method ("cdlod"). Public so tests and tools can reach its quadtree and ranges.
class CdlodLod final : public LodMethod {
 public:
  std::string_view name() const override { return "cdlod"; }
  // Errors: cdlodGridQuads neither 0 (cdlodAutoGridQuads) nor a power of two in [4, 256],
  // cdlodMorphFraction outside [0.05, 0.95].
  Status build(const Heightfield& field, const LodConfig& config) override;
  void select(const View& view, float error_px, DrawList& out) override;
  const StaticMesh* staticMesh() const override { return &mesh_; }
  LodStats stats() const override { return stats_; }
  DrawKind drawKind() const override { return DrawKind::GridInstances; }
  void drawnTriangles(const View& view, const DrawList& list, TriangleMesh& out) const override;

  const CdlodQuadtree& quadtree() const { return tree_; }
  const CdlodNodeRanges& nodeRanges() const { return ranges_; }
  // δ_L: the largest (nested) ε over the level-(L−1) nodes (δ_0 = 0): the running maximum of
  // cdlodLevelErrors.
  const std::vector<float>& levelErrors() const { return level_error_m_; }
  int gridQuads() const { return grid_quads_; }
  // λ = K/τ for a view and τ.
  static float lambda(const View& view, float error_px);
  // Distinct grid vertices referenced by the quadrants of `mask`, those of `coarse` (a subset of `mask`) by
  // their coarse runs (what DrawList::vertices counts).
  std::uint32_t verticesFor(std::uint32_t mask, std::uint32_t coarse = 0) const {
    if ((coarse & 0xFFFF) == 0) return mask_vertices_[mask & 0xF];
    std::uint32_t key = 0;
    for (int q = 3; q >= 0; --q) key = key * 17 + (mask >> q & 1 ? 1 + (coarse >> (4 * q) & 0xF) : 0);
    return vertex_table_[key];
  }
  // DrawList::triangles and ::vertices counted again from list.instances, as select counts them: for a caller
  // that dropped instances or quadrants (far_field.h's cullInsideHole).
  void recount(DrawList& list) const;

 private:
  struct Frame;
  bool selectNode(const Frame& frame, int level, int x, int z, bool inside, DrawList& out) const;
  std::uint32_t coarseSubBlocks(const glm::vec3& lo, const glm::vec3& hi, const glm::vec4& corner_ranges,
                                float size, std::uint32_t mask) const;
  std::uint32_t countVertices(std::uint32_t mask, std::uint32_t coarse) const;
  std::uint64_t instanceTriangles(const GridInstance& node) const;  // what select counts for the node

  const Heightfield* field_ = nullptr;
  int grid_quads_ = 32;
  float morph_fraction_ = 0.3f;
  CdlodQuadtree tree_;
  CdlodNodeRanges ranges_;
  std::vector<float> level_error_m_;
  std::vector<std::uint32_t> vertex_table_;  // countVertices by quadrant states (verticesFor's key)
  std::uint32_t mask_vertices_[16] = {};     // countVertices(mask, 0), the common case, kept in cache
  StaticMesh mesh_;
  LodStats stats_;
};

}  // namespace krajina
