// CDLOD: Continuous Distance-Dependent Level of Detail for Rendering Heightmaps (F. Strugar, JGT 2009).
//
// A min/max quadtree over the heightfield; each frame the nodes within their LOD range (ranges double per
// level, measured as true 3-D distance) are selected with frustum culling, and every selected node is drawn
// with ONE shared N×N grid mesh (N = LodConfig::cdlodGridQuads), displaced from the height texture in the
// vertex shader. A node whose children are only partly within their finer range draws only the quadrants the
// children leave (GridInstance::quadrantMask). Vertices morph continuously to the next coarser level over the
// last cdlodMorphFraction of each range, so nothing pops and no stitching is needed.
//
// ## The shared grid (LodMethod::staticMesh)
// positions[v] = (i/N, 0, j/N) for v = j·(N+1) + i, i, j = 0..N (i east, j south).
// Quad (i, j) has corners a = (i,j), b = (i+1,j), c = (i,j+1), d = (i+1,j+1) and the triangles (a, c, b) and
// (b, c, d): counter-clockwise seen from above, every diagonal from north-east (b) to south-west (c). The
// same diagonal everywhere is what makes a fully morphed grid coincide with the next coarser one. The index
// buffer is 4 contiguous quadrant ranges of 6·(N/2)² indices each:
//   quadrant k (0 NW: i, j < N/2; 1 NE: i ≥ N/2, j < N/2; 2 SW: i < N/2, j ≥ N/2; 3 SE: i, j ≥ N/2)
//   = indices [k·6·(N/2)², (k+1)·6·(N/2)²), quads in rows (j) then columns (i).
// A full node (quadrantMask 0xF) is one draw of all 6·N² indices; a partial node draws the ranges of the bits
// set in its mask (adjacent set bits in NW, NE, SW, SE order are contiguous and may be merged).
//
// ## The vertex position — what the vertex shader computes (and cdlodGridVertex, the CPU twin)
// Per instance (GridInstance): o = origin_m, s = size_m, m0 = morphStart_m, m1 = morphEnd_m.
// Uniforms: N, E = (extentX, extentZ) of the heightfield, C = camera position (world, float),
// H(x, z) = Heightfield::sampleBilinear = the bilinear R32F height texture with texel centres on the samples,
// clamped to the edge.
// Attribute: g = position.xz of the shared grid vertex, in [0, 1]². Vector steps act per component (x, z).
//   1. ij = g·N                                 the grid indices, exact integers 0..N
//   2. q  = s / N                               the node's quad size
//   3. p  = o + ij·q                            the unmorphed vertex (may lie beyond the terrain's edge)
//   4. f  = ij − 2·floor(ij / 2)                1 on odd grid lines, else 0 (Strugar: fract(g·N/2)·2/N)
//   5. t  = p ≥ E ? E : o + (ij − f)·q          the even vertex it slides onto (its "target")
//   6. d  = length(vec3(t.x, H(t), t.y) − C)    true 3-D distance of the target
//   7. k  = clamp((d − m0) / (m1 − m0), 0, 1);  k = k ≥ 0.995 ? 1 : k   (cdlodMorphK)
//   8. xz = p ≥ E ? E : o + (ij − f·k)·q        odd vertices slide onto their even neighbour (to −x / −z)
//   9. world = (xz.x, H(xz), xz.y)
// Differences from Strugar's shader, and why:
//  - k comes from the target's distance, not the vertex's own: the (up to three) vertices that collapse onto
//    one target then share k, so each 2×2 block of quads shrinks uniformly and no triangle collapses onto a
//    line or folds before its morph completes (with the vertex's own k, a vertex at k = 1 beside one at
//    k = 0.996 makes zero-area slivers and T-junctions). Across a node edge the targets of edge vertices lie
//    on the edge, so both sides still agree.
//  - k snaps to 1 from 0.995: a collapse completes exactly instead of leaving sub-centimetre slivers (the
//    jump is 0.5 % of a quad side, at the far end of the band; with 0.999 the T-junction check already finds
//    vertices within 1 mm of an edge).
//  - The edge rule (p ≥ E) folds the part of a border node beyond the terrain onto the terrain's edge
//    (terrains whose size is not a multiple of the node size): such vertices neither leave the edge nor morph
//    along it, and the fully morphed grid is still the coarser level's grid clamped the same way.
// Evaluate step 8 in exactly this form: at k = 1, (ij − f·k) is the even neighbour's integer index, so the
// morphed vertex is bit-identical to it; grid positions o + ij·q are exact in float whenever the spacing is
// (e.g. an integer or dyadic number of metres), so vertices shared by neighbouring nodes are bit-identical.
// Camera-relative output is world − C. Triangles with two identical vertices (a completed collapse) cover no
// pixel, and the CPU twin drops them. The top level never morphs (m0 = 1e30, m1 = 2e30).
//
// ## LOD ranges from the screen-space error τ (cdlodRanges)
// A vertical error δ at distance d covers at most δ·K/d pixels, K = (viewportHeight/2)/tan(fovY/2)·A, where
// A = sqrt(1 + t²)·sqrt(1 + t²(1 + aspect²)), t = tan(fovY/2), is the worst growth of a vertical segment's
// projection away from the view axis (1 at the centre, ~1.8 in the corners of a 16:9 view at 60°): the
// contract's δ·height/(2·d·tan(fovY/2)) holds on the view axis, and A makes it hold everywhere on the screen.
// δ_L = the largest vertical distance between a heightfield sample and the level-L grid (step 2^L samples)
// over the whole terrain (cdlodLevelErrors). Selection draws level L only where d > R_{L−1}, and level L
// morphs towards L+1 from morphStart_L = R_L − f·(R_L − R_{L−1}) (R_{−1} = 0) to morphEnd_L = 0.99·R_L. The
// ranges need
//   (error)     δ_{L+1}·K / morphEnd_L ≤ τ: exact for the unmorphed mesh (level L, error δ_L, at
//               d > R_{L−1}, which level L−1's bound covers) and for the fully morphed one (level L+1,
//               δ_{L+1}, at d ≥ morphEnd_L); in between, the error is taken to move from δ_L to δ_{L+1} with
//               k, i.e. linearly in d like the allowance τ·d/K, and the morph tolerance covers the rest;
//   (no cracks) R_L + D_L ≤ morphStart_{L+1}, i.e. R_L ≥ D_L / (1 − f), D_L = the 3-D diagonal of the largest
//               level-L node box: then where a level-L node meets a level-(L+1) one, the finer node's
//               vertices are at d > R_L (fully morphed) and the coarser one's at d < morphStart_{L+1} (not
//               morphing), and no level-L node touches a level-(L+2) one;
//   (no folds)  morphEnd_L − morphStart_L ≥ 2.1·hypot(2·q_L, g_{L+1}), g = the largest height step
//               between neighbouring level-(L+1) vertices (cdlodLevelRises): neighbouring targets then
//               differ in k by < 0.5, which keeps every triangle of a morphing 2×2 block facing up;
// and R_L = R_0·2^L, so R_0 is the largest of those bounds divided by 2^L (plus 1 % margin on D_L). The
// morph ends at 0.99·R_L so that float rounding cannot leave a vertex on a level boundary short of k = 1.
// The morph tolerance: while it morphs, a vertex lies between its level-L and level-(L+1) places, and the
// mesh's error there is neither level's exactly; cdlod_test.cpp allows 25 % of τ (measured: see the test).
//
// ## Memory
// Min/max quadtree: 4 B per node (uint16 min and max, quantised conservatively over the terrain's height
// range), (4/3)·(samples/N²) nodes: 16385² at N = 32: 349 525 nodes, 1.4 MB = 0.0052 B per sample (Strugar:
// ~3.5 MiB for 32k²). Plus the shared grid: 12 B·(N+1)² + 24 B·N² (N = 32: 37.6 kB) and 16 B per level.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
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

// g_L: the largest height difference between two neighbouring (along x or z) vertices of the level-L grid,
// for L >= 1 (g_0 = 0: the ranges use g_{L+1} only).
std::vector<float> cdlodLevelRises(const Heightfield& field, int level_count);

// K: pixels covered by 1 m of vertical error at 1 m distance, worst case over the viewport (see above).
float cdlodPixelsPerMetre(const View& view);

// What the ranges depend on, per level.
struct CdlodLevel {
  float error_m = 0.0f;         // δ_L
  float nodeDiagonal_m = 0.0f;  // D_L
  float quad_m = 0.0f;          // q_L = spacing·2^L
  float rise_m = 0.0f;          // g_L
};

struct CdlodRanges {
  std::vector<float> range_m;       // R_L, doubling per level; the top level's is infinite
  std::vector<float> morphStart_m;  // where vertices of a level-L node start to morph towards level L+1
  std::vector<float> morphEnd_m;    // ... and where the morph is complete (0.99·R_L)
};

// pixels_per_metre = cdlodPixelsPerMetre, error_px = τ > 0, morph_fraction f in [0.05, 0.95].
CdlodRanges cdlodRanges(std::span<const CdlodLevel> levels, float pixels_per_metre, float error_px,
                        float morph_fraction);

// morphK = clamp((distance − start)/(end − start), 0, 1), snapped to 1 from 0.995.
float cdlodMorphK(float distance_m, float morph_start_m, float morph_end_m);

// The CPU twin of the vertex shader: world position of grid vertex (i, j), 0 ≤ i, j ≤ grid_quads, of `node`,
// seen from `camera_m` (steps 1–9 above). `morph_k`, when given, receives k.
glm::vec3 cdlodGridVertex(const Heightfield& field, const GridInstance& node, int grid_quads, int i, int j,
                          const glm::vec3& camera_m, float* morph_k = nullptr);

// The method ("cdlod"). Public so tests and tools can reach its quadtree and ranges.
class CdlodLod final : public LodMethod {
 public:
  std::string_view name() const override { return "cdlod"; }
  // Errors: cdlodGridQuads not a power of two in [4, 256], cdlodMorphFraction outside [0.05, 0.95].
  Status build(const Heightfield& field, const LodConfig& config) override;
  void select(const View& view, float error_px, DrawList& out) override;
  const StaticMesh* staticMesh() const override { return &mesh_; }
  LodStats stats() const override { return stats_; }
  DrawKind drawKind() const override { return DrawKind::GridInstances; }
  void drawnTriangles(const View& view, const DrawList& list, TriangleMesh& out) const override;

  const CdlodQuadtree& quadtree() const { return tree_; }
  const std::vector<float>& levelErrors() const { return level_error_m_; }
  const std::vector<CdlodLevel>& levels() const { return levels_; }
  int gridQuads() const { return grid_quads_; }
  CdlodRanges ranges(const View& view, float error_px) const;
  // Distinct grid vertices referenced by the quadrants of `mask` (what DrawList::vertices counts).
  std::uint32_t verticesFor(std::uint32_t mask) const { return mask_vertices_[mask & 0xF]; }

 private:
  struct Frame;
  bool selectNode(const Frame& frame, int level, int x, int z, bool inside, DrawList& out) const;

  const Heightfield* field_ = nullptr;
  int grid_quads_ = 32;
  float morph_fraction_ = 0.3f;
  CdlodQuadtree tree_;
  std::vector<float> level_error_m_;
  std::vector<CdlodLevel> levels_;
  std::uint32_t mask_vertices_[16] = {};
  StaticMesh mesh_;
  LodStats stats_;
  CdlodRanges ranges_;  // of the last select()
};

}  // namespace krajina
