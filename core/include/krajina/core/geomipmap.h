// Geo-MipMapping: W. de Boer, "Fast Terrain Rendering Using Geometrical MipMapping" (2000); the thesis's
// section on it, equations 1–6.
//
// Blocks. The terrain is cut into square blocks of (2^n + 1)² samples (LodConfig::blockSize 17, 33, 65, 129;
// side S = 2^n quads), neighbours sharing their edge samples. Level L of a block keeps the samples whose
// block-local coordinates are multiples of 2^L (level 0 = every sample, level n = the four corners). A
// terrain whose size is not k·S + 1 is not refused: its last column / row of blocks is narrower (r < S quads)
// — real blocks with their own index patterns, limited to the levels whose step divides r (a 1000² map has a
// last column and row 7 quads wide that stay at level 0; 1201² with S = 32 gets 16 quads, levels 0..4).
//
// Triangulation. Every level-L cell (2^L quads square) is split by one diagonal, "union jack": cell (cx, cz)
// of its block uses NW–SE when cx + cz is even and NE–SW when odd (pointing at its parent cell's centre),
// except that a block's four corner cells point at the block's centre. So level L refines the triangles of
// level L + 1, which geomorphing needs.
//
// Error and distances (eq. 1–4). δ_L of a block = the largest |h − S_L| over its samples, S_L the level-L
// surface. For a sample dropped exactly at level L that is de Boer's difference between the vertex and the
// average of the two vertices it lay between; the samples dropped at finer levels are measured against the
// same surface, so δ_L bounds the drawn error (de Boer's per-level maximum alone does not: the errors of
// successive levels add). δ is made monotonic (running maximum over levels ≤ L). Then
//     D_L = |δ_L| · C,  C = A / T,  A = n / |t|,  T = 2·τ / v_res                        (eq. 1–4)
// with n the near-plane distance, t the top of the near plane (t = n·tan(fovY/2), so A = 1 / tan(fovY/2))
// and v_res the viewport height in pixels: where an error δ covers τ pixels on the view axis of a level
// camera (the thesis's assumption). Anywhere on the screen and at any pitch it can cover up to
// geoMipOffAxisFactor (1.78 for 60° at 16:9) times more, so a level L is used from the switch distance
// D'_L = max(k·D_L, 1.1·D'_{L−1}) on (the 1.1 keeps a morph range where δ does not grow; the same factor as
// CDLOD's, so τ means the same for both). The D'_L are recomputed when τ or the viewport (size, field of
// view) change, not per frame, and compared squared: level = the number of L ≥ 1 with d² ≥ D'_L².
// d is the 3-D distance from the camera to the nearest point of the block's bounding box (min/max height):
// no sample of the block is nearer, which the error bound needs.
//
// Continuous level and neighbours. Each block gets λ = L + t, t = (d − D'_L) / (D'_{L+1} − D'_L) (eq. 5; the
// one square root per block is for t), capped at its coarsest level. A pass then lowers coarser blocks until
// edge neighbours differ by |λ_a − λ_b| ≤ 0.5 (λ_b = min over blocks c of λ_c + 0.5·grid distance: the two
// sweeps of an L1 distance transform). So neighbours are at most one level apart, and λ stays continuous in
// the camera position. Why 0.5 and not 1: see the edges below. Only blocks within reach of the pass (2n
// blocks) of a visible 8 × 8 group are computed; the levels do not depend on culling.
//
// Crack fixing. The FINER block adapts its edge to a coarser neighbour: per block shape, level and
// combination of edges that border a coarser block (16), one index pattern is precomputed; on such an edge
// the block leaves out its level-L edge vertices, and the cells along it become fans onto every second edge
// vertex (each inside one level-(L+1) triangle). Patterns are in block-local vertex numbering with row stride
// = the heightfield width, so one static vertex buffer of ALL samples serves every block through
// DrawRange::baseVertex.
//
// Geomorphing (eq. 5–6). A vertex that the next coarser level drops moves, as t goes 0 → 1, from its height
// to the level-(L+1) surface: v' = v − t·δv, δv = its height minus the average of its two neighbours at that
// level (along the coarse cell edge it halves, or the coarse cell's diagonal for a cell centre). A sample is
// dropped at exactly one level (1 + min(ctz(i), ctz(j)) of its block-local coordinates (i, j), the same in
// both blocks of a shared edge), so δv is one float per sample: StaticMesh::morphDelta_m. At t = 1 a level-L
// block is exactly its level-(L+1) surface.
// Edges. A vertex on a block edge is drawn by both blocks, so both move it alike, with an edge morph both
// compute the same way: 0 between blocks of different levels (the stitched edge is frozen), and
// min(max(t_a, t_b), 2·min(t_a, t_b)) between blocks of the same level. Frozen stitched edges keep the finer
// block's morph targets (static heights of its coarse neighbours) true; and with |λ_a − λ_b| ≤ 0.5 a block
// that switches level always finds its same-level edges at morph 1 (the other block is at least half-way, so
// 2·min ≥ 1 = max) and its new stitched edges at 0 (min = 0), so nothing pops. An edge vertex lies in both
// blocks, so it is at least as far as the nearer point of either box, and its error is bounded by either
// block's δ: a morph ≤ max(t_a, t_b) is within τ there. (Until #14's last session the edge morph was
// min(1, 2·min(t_a, t_b)), up to half a level ahead of both blocks: `bench lod` measured 4.12 px at τ = 4 on
// a rough 4097² map; now 3.02.) Edge morphs are quantized to 1/63, rounded down (never ahead of the exact
// morph): steps of δv/63, a few % of τ on screen.
//
// ---- The DrawList contract (what the GPU draws) ----
// StaticMesh: positions[j·W + i] = (i·spacing, h(i, j), j·spacing) for every sample (W = heightfield width);
// morphDelta_m[j·W + i] = δv (0 for block corners and samples no level drops); indices = all patterns.
// One DrawRange per selected block: glDrawElementsBaseVertex(GL_TRIANGLES, indexCount, GL_UNSIGNED_INT,
// firstIndex·4, baseVertex), baseVertex = the block's north-west sample z0·W + x0; morph = t (exact);
// level = a GeoMipDrawCode packed by encodeGeoMipDrawCode: bits 0–3 the level L, bits 4–7 the coarser-edge
// mask (bit k: edge k = 0 N, 1 E, 2 S, 3 W is stitched to level L + 1), bits 8 + 6k .. 13 + 6k the edge-k
// morph q_k in 0..63. Colour by LOD with (level & 15). The vertex shader, with S = blockSize − 1:
//     uint local = uint(gl_VertexID - baseVertex);      // = the pattern's index value = j·W + i
//     int i = int(local % W), j = int(local / W);
//     uint L = code & 15u, coarser = (code >> 4) & 15u;
//     int k = j == 0 ? 0 : i == S ? 1 : j == S ? 2 : i == 0 ? 3 : -1;   // block edge of the vertex, or none
//     float m = k < 0 ? morph : float((code >> (8 + 6 * k)) & 63u) / 63.0;
//     uint levelHere = k < 0 ? L : L + ((coarser >> k) & 1u);
//     if (findLSB(uint(i | j)) != int(levelHere)) m = 0.0;               // only what level + 1 drops morphs
//     vec3 world = vec3(position.x, position.y - m * morphDelta, position.z);   // then − camera position
// (gl_VertexID includes the base vertex; baseVertex reaches the shader as gl_BaseVertex
// (ARB_shader_draw_parameters / GL 4.6) or a per-draw uniform. A narrower last block's own outer edge,
// i < S or j < S, counts as inside: only that block draws it.) Heights come from the vertex buffer, not a
// texture. geoMipVertexMorph below is this formula in C++; drawnTriangles uses it.
//
// Memory: 16 B per sample (12 B position + 4 B δv) + ~200 B per block (0.2 B per sample at S = 32) + the
// patterns, whatever the terrain size: 0.12, 0.51, 2.1, 8.3 MB for S = 16, 32, 64, 128 (up to 4 times that
// with narrower last blocks). 4097² at S = 32: 16.2 B per sample, 272 MB; 16385²: 4.3 GB.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "krajina/core/lod.h"

namespace krajina {

inline constexpr int kGeoMipMaxLevel = 7;  // 129-sample blocks: levels 0..7

// Eq. 2–4: C = A / T, A = n / |t|, T = 2·τ / v_res. Multiply a block's δ by it for D (eq. 1).
double geoMipDistanceFactor(double near_m, double nearTop_m, double errorPx, int viewportHeightPx);
// How much more than on the view axis of a level camera a vertical error can cover anywhere on the screen:
// sqrt(1 + t²)·sqrt(1 + t²(1 + aspect²)), t = tan(fovY/2) (the camera's pitch; the distance to a screen
// corner against its depth). 1.78 for 60° at 16:9. The switch distances are D_L times it.
double geoMipOffAxisFactor(double tan_half_fov_y, double aspect);

// DrawRange::level of a geomipmap draw.
struct GeoMipDrawCode {
  std::uint32_t level = 0;                   // 0..7, 0 = finest
  std::uint32_t coarserEdges = 0;            // bit k: edge k (0 N, 1 E, 2 S, 3 W) stitched to level + 1
  std::array<std::uint32_t, 4> edgeMorph{};  // 0..63: the morph of edge k's vertices, × 63
};
std::uint32_t encodeGeoMipDrawCode(const GeoMipDrawCode& code);
GeoMipDrawCode decodeGeoMipDrawCode(std::uint32_t level_field);

// The morph factor of one vertex in one draw: the header's shader formula. local_index = the pattern's index
// value (j·width + i), width = the heightfield width, side = blockSize − 1.
float geoMipVertexMorph(std::uint32_t level_field, float morph, std::uint32_t local_index,
                        std::uint32_t width, std::uint32_t side);

struct GeoMipBlock {
  int x0 = 0, z0 = 0;                            // north-west sample
  int quadsX = 0, quadsZ = 0;                    // blockSize − 1, less in the terrain's last column / row
  int maxLevel = 0;                              // coarsest level: n, or what divides a narrower block
  int shape = 0;                                 // pattern set: bit 0 narrower in x, bit 1 narrower in z
  glm::vec3 lo{0.0f}, hi{0.0f};                  // bounding box, world metres
  std::array<int, 4> neighbour{-1, -1, -1, -1};  // block index across edge N, E, S, W; −1 at the border
  std::array<float, kGeoMipMaxLevel + 1> delta_m{};  // δ_L (monotonic), δ_0 = 0
};

class GeoMipMapLod final : public LodMethod {
 public:
  std::string_view name() const override { return "geomipmap"; }
  // Errors: blockSize not 17, 33, 65 or 129; more than 16385² samples.
  Status build(const Heightfield& field, const LodConfig& config) override;
  void select(const View& view, float error_px, DrawList& out) override;
  const StaticMesh* staticMesh() const override { return &mesh_; }
  LodStats stats() const override { return stats_; }
  void drawnTriangles(const View& view, const DrawList& list, TriangleMesh& out) const override;
  DrawKind drawKind() const override { return DrawKind::GeoMipBlocks; }
  std::uint32_t drawParameter() const override { return std::uint32_t(side_); }

  // Introspection (tests, tools). Valid after build().
  int blockQuads() const { return side_; }
  int blocksX() const { return blocks_x_; }
  int blocksZ() const { return blocks_z_; }
  const std::vector<GeoMipBlock>& blocks() const { return blocks_; }
  // For the τ and viewport of the last select(): D_L of eq. 1, and the switch distance D'_L used.
  float minDistance_m(int block, int level) const { return dist_[std::size_t(block) * stride_ + level]; }
  float switchDistance_m(int block, int level) const { return switch_[std::size_t(block) * stride_ + level]; }
  // The continuous level λ = L + t of each block after the last selection (block index z·blocksX() + x); with
  // culling, blocks beyond reach of every visible one hold their coarsest level instead.
  std::span<const float> lambdas() const { return lambda_; }
  // Draws every visible block at the given λ (capped at its coarsest level), after the neighbour pass: what
  // select() does after computing λ from the distances. For tests of crack fixing and morphing.
  void selectLevels(const View& view, std::span<const float> lambda, DrawList& out);

 private:
  static constexpr int kGroupBlocks = 8;  // culling groups of 8 x 8 blocks
  struct Rect {
    int x0, z0, x1, z1;  // blocks [x0, x1) x [z0, z1)
  };
  struct Pattern {
    std::uint32_t firstIndex = 0, indexCount = 0, vertexCount = 0;  // indexCount 0: not a valid combination
  };
  struct Group {
    int x0, z0, x1, z1;  // blocks [x0, x1) x [z0, z1)
    glm::vec3 lo, hi;
  };
  void updateDistances(const View& view, float error_px);
  void limitNeighbourLevels();            // then (L, t) of every block from λ
  void classifyGroups(const View& view);  // group_side_, group_active_, active_
  void emit(const View& view, DrawList& out) const;
  void emitBlock(std::size_t block, DrawList& out) const;

  int width_ = 0, side_ = 32, levels_ = 5, blocks_x_ = 0, blocks_z_ = 0;
  std::size_t stride_ = 6;  // levels_ + 1: per-block entries of the distance tables
  StaticMesh mesh_;
  std::vector<GeoMipBlock> blocks_;
  std::vector<float> boxes_;  // lo, hi per block
  std::vector<Group> groups_;
  int groups_x_ = 0, group_margin_ = 2;  // groups around the visible ones whose levels are computed
  std::vector<std::uint8_t> group_side_, group_active_;        // per frame
  Rect active_{0, 0, 0, 0};                                    // blocks whose λ this frame computed
  std::array<std::vector<Pattern>, 4> patterns_;               // [shape][level·16 + coarser-edge mask]
  std::vector<float> dist_, switch_, switch_sq_;               // stride_ per block, for dist_key_
  std::array<float, 4> dist_key_{-1.0f, -1.0f, -1.0f, -1.0f};  // τ, viewport height and width, fovY
  std::vector<float> lambda_, morph_;
  std::vector<std::uint8_t> level_;
  LodStats stats_;
};

}  // namespace krajina
