// ROAM: M. Duchaineau et al., "ROAMing Terrain: Real-time Optimally Adapting Meshes" (1997), the LOD method
// the thesis built and measured (§2.1.1; §3.2.2 wLoaderTerrainC: RecurseCalculateError, CalculatePriority,
// AdaptModel, Split with its force split, RecurseCreateGrid; §4.2 Graphs 1–2), with what it described and did
// not build: the split and merge queues, frustum culling, and a geomorph of split vertices.
//
// ## The bintree as diamonds
// The map is (2^n + 1)² samples, N = 2^n quads a side. Every bintree triangle is right isosceles; splitting
// it adds the midpoint of its hypotenuse. The two triangles that share a hypotenuse form a diamond, named by
// that midpoint, a heightmap sample: every sample but the four corners is the centre of exactly one diamond,
// so per-diamond data is per-sample data (Lindstrom & Pascucci's 4-8 view of the same bintree). With k =
// min(ctz i, ctz j), h = 2^k:
//   - ctz i = ctz j: a "square" diamond, the square of side 2h around (i, j) cut by one diagonal (the main
//   one,
//     (i−h, j−h)–(i+h, j+h), where (i >> (k+1)) + (j >> (k+1)) is even; the other one elsewhere: the
//     diagonals alternate like a checkerboard at every level);
//   - otherwise an "edge" diamond: its hypotenuse of length 2h runs along the axis whose coordinate is an odd
//     multiple of h.
// A diamond's parents are its triangles' apexes (the diamonds whose split made them), its children the
// midpoints of its triangles' legs (up to four). A set of split diamonds is a conforming mesh — no holes, no
// T-junctions — exactly when it holds every split diamond's parents; splitting a diamond whose parent is not
// split first splits that parent, recursively: the thesis's force split through the base neighbour
// (Fig. 2.2–2.3), stated per diamond.
//
// Segments (the thesis's 8, 16 or 32 per side): the thesis cut the map into square segments of two base
// triangles linked to their neighbours; here they are the diamonds of depth < 2·log2(segments), always split,
// which gives the same base triangles (their diagonals alternate) linked the same way.
//
// ## The error map (buildRoamErrorMap): nested, conservative, one bottom-up pass
// δ(c) = h(c) − (h(e0) + h(e1))/2, e0, e1 the ends of c's hypotenuse. The bound e(c) = |δ(c)| + max over c's
// children of e(child) (0 for the finest diamonds, whose children are half cells): the surface with c split
// differs from c's two triangles by a hat of height |δ(c)|, and each child's bound covers its triangles, so
// e(c) bounds |true − triangle| over both triangles (Duchaineau's wedgie thickness, nested by construction:
// e(parent) ≥ e(child)). Each diamond also keeps the height interval of its descendants (the hull of its
// children's intervals; at the finest level its corners). Computed in one sweep down the rows, O(samples):
// each level works on whole rows (unit strides at the finest level, which is 3/4 of the diamonds, so the
// compiler vectorises them; SSE2 for the height range and the quantisation, with a scalar twin), a coarser
// level's rows as soon as the rows below them are done, so that they are still in the cache; while it is
// built each entry holds its bound in float beside its interval (the bound's quantum waits for the largest
// bound, the root's), quantised in place at the end; stored as three 16-bit quanta per sample (bound
// rounded up, interval rounded out): 6 B per sample, with the method's 2 B of state per diamond beside
// them, 8 B.
//
// ## Priority: the same τ projection as the other methods
// p(c) = K·e(c)/d(c), K = cdlodPixelsPerMetre(view) (viewport height / (2·tan(fovY/2)) with the off-axis
// factor, so a vertical error e at distance ≥ d covers at most p pixels anywhere on screen) and d(c) the
// distance from the eye to c's volume: a vertical cylinder over a disc of radius (2+√2)·h (square) or
// (1+√2)·h (edge) samples around c, between its interval's bounds. The radii make every child's disc lie
// inside each parent's, the intervals nest too, so p(parent) ≥ p(child) for both parents: {p > τ} is closed
// under parents. So the rebuild and the queues reach the same mesh, and a walk that comes back gives the mesh
// it left. d is computed in float against the eye rounded to float, with the disc widened by a margin
// (2^-21 of the map's width plus the eye's distance from the origin) that covers the rounding of those
// differences, so d is never more than the exact distance and p never less.
//
// ## Geomorph (no pops) and the τ guarantee
// A diamond splits when p > μτ, μ = 1 − roamMorphFraction; its vertex is drawn at y = m + t·(h(c) − m),
// m = (h(e0) + h(e1))/2 the mean of the *true* heights of its hypotenuse's ends, t = clamp((p − μτ)/((1 −
// μ)τ), 0, 1) (exactly h(c) at t = 1): a band of the error, which for a moving camera is a band of distance
// (not of frames: the mesh is a function of the view). Each vertex's height depends on its own diamond
// only, so t is a function of the vertex's own attributes and the frame's eye, K, τ and μτ: the queues'
// stream (below) hands the GPU per vertex its diamond's bound, cylinder (radius, low, high), m and h(c)
// (StreamVertex, 32 B), and terrain_dynamic.vert computes t and y with the operations of the CPU's
// distance_m, priorityPx, morphOf and morphedHeight in their order (`precise`: nothing fused); the CPU twin,
// roamStreamHeight, is those functions' floats bit for bit (RoamTest.TheStreamsGeomorphTwinGivesTheCpuMorphs
// Heights), so `krajina mesh` and the tests see what the CPU morph (the rebuild, the fallback) gives.
// The τ bound: at a point q of a leaf triangle T (of diamond c_T, p(c_T) ≤ μτ), the fully morphed surface
// errs ≤ e(c_T), and each corner v of T is off its height by (1 − t_v)|δ(v)|; T descends from v's split, so
// e(v) ≥ |δ(v)| + e(c_T), and the error at q is ≤ max over v of t_v·e(c_T) + (1 − t_v)·e(v). q lies in
// every one of these diamonds' cylinders, so in pixels that is ≤ t_v·μτ + (1 − t_v)·p(v) ≤ τ, as t_v < 1
// only while p(v) < τ. (An earlier version morphed from the ends' *drawn* heights: the same bound, but a
// morphing diamond moved every vertex below it.) A new vertex appears on the segment between its ends'
// true heights; when an end is itself still morphing that is off the drawn edge by at most the mean of the
// ends' offsets, a step far below the unmorphed pop (RoamTest.GeomorphTurnsPopsIntoSmallSteps measures it).
// On the GPU, GLSL lets the square roots and the division round differently from the CPU's (a few ulps): t
// then differs by a few 2^-24, the drawn height by that part of |δ(v)|, and the bound holds up to that
// (1e-6 of τ); the CPU's twin, on which the tests measure the error, holds it outright.
//
// ## The two ways to adapt (roamMode)
//   rebuild: every frame from the segments, split-only, top-down (the thesis's and Turner's "ROAM
//   Simplistic"), decided as the mesh is written: {p > μτ} is closed under parents, so splitting each
//   triangle that wants it gives the mesh the force splits would, in one walk with no split flags (and a
//   diamond with K·e ≤ μτ·d(parent) is told it stays whole without its own distance: d(c) ≥ d(parent);
//   and one with K·e > μτ·D, D = d(parent) + the parent's cylinder's width and height + the rounding, an
//   upper bound on d(c), is told it splits, with t = 1 where K·e ≥ τ·D, without its own distance either);
//   queues:  Duchaineau's split queue (unsplit diamonds with a triangle in the mesh) and merge
//   queue (split
//            diamonds with no split child), frame to frame. p crosses μτ only after the eye has moved
//            |d(c) − K·e(c)/(μτ)|, so each queued diamond waits in a wheel of buckets keyed by the eye's
//            travel and is looked at again only then: the cost per frame follows the diamonds that change
//            (plus those near the threshold). A change of K or τ re-adapts from scratch.
//            The mesh is a stream kept from frame to frame: a split replaces its diamond's one or two
//            triangles by their four (two) children, a merge puts them back (a table of the mesh's
//            triangles finds them); its vertices are written once, when their diamond splits, and morphed
//            by the vertex shader. Its triangles lie in pages of 32 owned by the buckets (below), packed
//            from each page's start (a removed triangle's place takes its bucket's last one; the rest of
//            a page is degenerate), so the frame's list is the visible buckets' pages as runs, and the
//            pages and vertex slots written this frame (MeshStream, lod.h), which the drawer copies into
//            the region of its ring that it writes (StreamMirrors, mesh_stream.h: the union of the pages
//            changed since that region was last written, from the stream's current contents). So a frame
//            costs the changes and the checks, and the visible buckets' culling and runs. A jump (more
//            changes in a frame than a sixteenth of the stream's triangles) stops patching: until eight
//            calm frames write the stream again (a new generation, which the drawer uploads whole), the
//            frame's mesh is written from the split flags with the CPU morph, as the rebuild's is (the
//            fallback).
// Frustum culling marks each triangle's volume IN, OUT or partial while the mesh is written (an IN triangle's
// descendants are IN without a test; OUT subtrees are skipped); the rebuild skips OUT subtrees when
// splitting. The queues' stream keeps its triangles in buckets and culls whole buckets: a coarse bucket per
// triangle of the segments' depth D (at most 12), always there, and a fine bucket per triangle of depth D + 6
// (at most 2n − 1) while it exists (made when its parent splits, dropped when it merges), inside its coarse
// bucket's; a bucket holds its triangle and what lies under it. The fine buckets of an OUT coarse bucket are
// skipped, those of an IN one taken without a test. It draws ~1.2× the triangles of the rebuild's
// per-triangle culling on the benchmark's flight (1.4× on the tests' flight with 4 segments). The
// triangle-target mode (roamTriangleTarget, the thesis's AdaptModel) scales τ each frame by (triangles /
// target)^½, in steps of 2^(1/32), between 0.05 and 1000 px.
//
// ## Memory per sample
// error map 6 B + queue stamp 1 B + a byte the method does not use (one 8 B entry) + the split flags 1 bit (a
// bitset, so that the queues' looks at parents and children stay in the cache) + the frame's vertex table
// 4 B (grid sample → index in the frame's vertex list, so vertices are shared without a search: the thesis's
// index passing) = 12.125 B (RUSTiC without the vertex table: 8.125 B); the rebuild reads, instead of the
// vertex table, a record per sample with the bounds, the height and the frame's vertex (16 B: one cache
// line a look where three tables took three; in 2 MB pages where the system gives them, the table rounded
// up to whole pages) = 24.125 B; the queues add the stream's vertex table (4 B:
// sample → slot) = 16.125 B, and
// per mesh vertex 36 B (its StreamVertex and its sample; 44 B with a CPU position and a band place before),
// per triangle 12 B of indices + 8 B of key in its page (a page's unused places too: 1.4–1.6× the
// triangles on the benchmark's flight) + 16 B or more of table, per fine bucket 32 B (its volume in its
// coarse bucket, culled four at a time, and its interval); the frame's list is 20 B per run of pages and 4 B
// per page written (it was 12 B per vertex + 12 B per drawn triangle, copied each frame); the drawer keeps
// three mirrors of the stream on the GPU (32 B per vertex slot + 12 B per page place, each). The rebuild's
// and the fallback's lists stay 12 B per drawn vertex + 12 B per triangle.
#pragma once

#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"
#include "krajina/core/result.h"

namespace krajina {

// One diamond's geometry in samples (roamDiamond).
struct RoamDiamond {
  bool valid = false;   // false for the four corners and anything outside the grid
  bool square = false;  // hypotenuse a diagonal of a 2h square; else axis-aligned, length 2h
  int half = 0;         // h = 2^k
  int depth = 0;        // 0: the root diamond (the map's centre); finest: 2n − 1
  glm::ivec2 centre{0}, end[2]{}, apex[2]{};
  int apexes = 0;  // apexes inside the grid (2, or 1 on the map's edge); apex[0..apexes)
  glm::ivec2 child[4]{};
  int children = 0;  // inside the grid; 0 at the finest level
};
// Precondition: n ≥ 1, 0 ≤ i, j ≤ 2^n.
RoamDiamond roamDiamond(int i, int j, int n);

struct RoamErrorMap {
  int levels = 0;  // n
  int size = 0;    // 2^n + 1
  float errorQuantum_m = 1.0f, heightQuantum_m = 1.0f, heightBase_m = 0.0f;
  struct Entry {
    // (No member initialisers: buildRoamErrorMap writes every byte of every entry once.)
    std::uint16_t error, low, high;  // quanta: bound rounded up, interval rounded out
    // RoamLod's state of the diamond, beside its bounds so that a look at a diamond is one memory access.
    std::uint8_t split;  // 0 (RoamLod keeps its split flags in a bitset)
    std::uint8_t stamp;  // its current entry on the queues' wheel
  };
  // Default-initialising: a new table is not zeroed first.
  template <class T>
  struct NoInit : std::allocator<T> {
    template <class U>
    struct rebind {
      using other = NoInit<U>;
    };
    NoInit() = default;
    template <class U>
    NoInit(const NoInit<U>&) {}
    template <class U>
    void construct(U* p) {
      ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... A>
    void construct(U* p, A&&... a) {
      ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
  };
  std::vector<Entry, NoInit<Entry>> entries;  // per sample, index(i, j) = j·size + i

  std::size_t index(int i, int j) const { return std::size_t(j) * std::size_t(size) + std::size_t(i); }
  glm::ivec2 sampleOf(std::size_t index) const {  // the inverse of index()
    return {int(index % std::size_t(size)), int(index / std::size_t(size))};
  }
  const Entry& at(int i, int j) const { return entries[index(i, j)]; }
  float bound_m(int i, int j) const { return float(at(i, j).error) * errorQuantum_m; }
  float low_m(int i, int j) const { return heightBase_m + float(at(i, j).low) * heightQuantum_m; }
  float high_m(int i, int j) const { return heightBase_m + float(at(i, j).high) * heightQuantum_m; }
  std::size_t bytes() const { return entries.size() * sizeof(Entry); }
};

// Error: the field is not (2^n + 1)² with n ≥ 1 (the message names its size).
Result<RoamErrorMap> buildRoamErrorMap(const Heightfield& field);
// The same map without SSE2 (the portable path that other targets compile; tests compare the two).
Result<RoamErrorMap> buildRoamErrorMapScalar(const Heightfield& field);

// The drawn height of a vertex of the queues' stream (MeshStream, lod.h) with the frame's uniforms: its
// geomorph (above), the CPU twin of terrain_dynamic.vert; the same floats as the rebuild's CPU morph.
float roamStreamHeight(const StreamVertex& v, const StreamMorph& u);

// The method ("roam"; with clusters, "rustic": rustic.h). Public so that tests and benchmarks reach its
// diamonds and its timings.
class RoamLod final : public LodMethod {
 public:
  // clusters: RUSTiC's leaves, pre-built clusters of rusticClusterDepth bintree levels (rustic.h).
  explicit RoamLod(bool clusters = false);
  ~RoamLod() override;
  std::string_view name() const override { return clusters_ ? "rustic" : "roam"; }
  // Errors: the field's size (buildRoamErrorMap), roamSegments not a power of two in [1, 2^n],
  // roamMorphFraction outside [0, 0.9], roamTriangleTarget < 0; RUSTiC: rusticClusterDepth not even in
  // [2, 10] or deeper than the segments leave (2n − 2·log2(segments)).
  Status build(const Heightfield& field, const LodConfig& config) override;
  void select(const View& view, float error_px, DrawList& out) override;
  // RUSTiC: the library's cluster shape; ROAM: none.
  const StaticMesh* staticMesh() const override;
  LodStats stats() const override;
  DrawKind drawKind() const override { return clusters_ ? DrawKind::Clusters : DrawKind::DynamicMesh; }
  std::uint32_t drawParameter() const override;  // RUSTiC: the cluster lattice's side S
  void drawnTriangles(const View& view, const DrawList& list, TriangleMesh& out) const override;

  const RoamErrorMap& errorMap() const;
  // The threshold the last select() used (τ, or AdaptModel's).
  float lastThresholdPx() const;
  double lastAdaptMs() const;  // splits and merges (and priorities); the rebuild: ~0, its adaptation is
                               // timed with the mesh
  double lastEmitMs() const;   // writing the mesh: culling, vertices, indices (the rebuild: and splitting)
  // Diamonds split or merged by the last select() (the rebuild: triangles split, a diamond once per
  // triangle of it that is reached; splitDiamonds() is then the same count).
  std::uint64_t lastChanges() const;
  std::uint64_t lastChecks() const;  // priorities computed by the last select()
  std::uint64_t splitDiamonds() const;

  // Direct access to the bintree, for tests: whether a diamond is split, a split with its force splits, a
  // merge (only of a split diamond with no split child; returns whether it merged), the mesh as it stands
  // without morphs or culling.
  bool isSplit(int i, int j) const;
  void forceSplit(int i, int j);
  bool merge(int i, int j);
  void writeMesh(TriangleMesh& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool clusters_ = false;
};

}  // namespace krajina
