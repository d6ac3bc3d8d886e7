// One interface for every terrain level-of-detail method (DESIGN.md):
//   build(heightfield, config)           once: the method's own structure and any static mesh
//   select(view, errorPx, drawList)      every frame: what to draw, as plain data
//   stats()                              vertices, triangles, bytes, time
// The same DrawList feeds the GL layer and `krajina mesh`, so what is tested is what is drawn.
//
// The reference method (reference_lod.cpp) is the ground truth: every heightmap sample is a vertex.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "krajina/core/camera.h"
#include "krajina/core/heightfield.h"
#include "krajina/core/result.h"

namespace krajina {

// What a method needs to know about the camera for one frame.
struct View {
  glm::dvec3 position_m{0.0};
  glm::mat4 viewProjectionRelative{1.0f};  // of (world − position_m)
  Frustum frustumRelative;                 // in the same camera-relative space
  float fovY_rad = 1.0f;
  int viewportWidth_px = 1;
  int viewportHeight_px = 1;
  bool cull = true;  // false: select as if everything were visible (`--no-cull`)

  static View fromCamera(const Camera& camera, int viewport_width_px, int viewport_height_px,
                         bool cull = true);
};

// Build parameters of every method, each in its own section (settings and CLI options fill them).
struct LodConfig {
  // reference
  int tileQuads = 64;  // quads per culling tile side

  // Geo-MipMapping
  int blockSize = 33;  // vertices per block side, 2^n + 1: 17, 33, 65 or 129

  // CDLOD
  // Quads per side of the shared node grid: 4..256, a power of two, or 0 for cdlodAutoGridQuads (8 up to
  // 4097², then the map's size / 256). Smaller nodes adapt better: on the rough 4097² map 8 quads draw 0.75×
  // the triangles of 16 and 16 2.3–2.5× fewer than 64 at the same τ (README, 4097² table); larger nodes
  // select faster on large maps (64 quads ~10× faster than 16 on 16385²: 0.09 against 0.97 ms at τ = 1).
  int cdlodGridQuads = 0;
  float cdlodMorphFraction = 0.3f;  // part of each LOD range over which vertices morph to the coarser level

  // nested rings (the thesis's method)
  int ringDuplicateVariant = 3;  // duplicate-vertex elimination: 0 none, 1, 2, 3, 12 (= 1+2), 13 (= 1+3)
  // Ring extents (rings.h): from τ = ringErrorPx when > 0, else the smallest τ whose layout fits
  // ringTriangles, and ringTriangles = 0 takes the thesis's own layout (6 levels of 32 steps, 39 552
  // triangles).
  float ringErrorPx = 0.0f;
  int ringTriangles = 262144;
  float ringProjectionScale_px = 935.3f;  // viewport height / (2·tan(fovY/2)) they assume: 1080 px at 60°
  // With ringErrorPx > 0: the extents follow each view from per-region error bounds (rings.h), the mesh
  // rebuilt when the view needs another layout (a frame that rebuilds pays for it: 59 ms median at τ = 2 on
  // 1025² along the flight); false: one layout from the whole map's bounds, no rebuilds. The CLI's
  // --ring-layout error is false, region true.
  bool ringRegionBounds = true;

  // ROAM (roam.h)
  int roamSegments = 8;  // segments per side (the thesis's 8, 16, 32): the coarsest mesh, always split
  enum class RoamMode { Queues, Rebuild };
  RoamMode roamMode = RoamMode::Queues;  // queues: Duchaineau's split/merge queues; rebuild: split-only
  int roamTriangleTarget = 0;       // > 0: the thesis's AdaptModel, τ adapted towards this many triangles
  float roamMorphFraction = 0.25f;  // part of τ over which a split vertex geomorphs (0: no geomorph)

  // geometry clipmaps (clipmap.h): n = 2^k − 1 vertices per level side, 15..1023; 0: the smallest n whose
  // error bound meets clipmapErrorPx for ringProjectionScale_px
  int clipmapRingSize = 0;
  float clipmapErrorPx = 2.0f;
  // RUSTiC (rustic.h; also reads the ROAM section)
  int rusticClusterDepth = 4;  // bintree levels inside a pre-built cluster: even, 2..10 (2^depth triangles)
};

// A contiguous run of the method's static index buffer, drawn with a base vertex (glDrawElementsBaseVertex:
// the indices are relative to it) and, for methods that geomorph, the level and morph factor of that draw.
struct DrawRange {
  std::uint32_t firstIndex = 0;
  std::uint32_t indexCount = 0;
  std::int32_t baseVertex = 0;
  std::uint32_t level = 0;
  float morph = 0.0f;  // 0..1 (thesis eq. 5); 0 = no morph
};

// One node drawn with a method's shared grid mesh, displaced from the height texture in the vertex shader
// (CDLOD; Geo-MipMapping blocks). The method's CPU twin (drawnTriangles) computes the same positions.
struct GridInstance {
  glm::vec2 origin_m{0.0f};          // world x, z of the node's north-west corner
  float size_m = 0.0f;               // side of the node
  std::uint32_t level = 0;           // 0 = finest
  float morphStart_m = 0.0f;         // rings: camera distance where morphing towards the next level starts
  float morphEnd_m = 0.0f;           // ... and where it is complete
  glm::vec4 morphRange_m{0.0f};      // CDLOD: the morph range R at the NW, NE, SW, SE corners (cdlod.h)
  float morphStartFraction = 0.0f;   // CDLOD: σ, the morph band is [σ·R, 0.99·R]
  std::uint32_t quadrantMask = 0xF;  // bit k: draw quadrant k (0 NW, 1 NE, 2 SW, 3 SE); partial nodes
  // CDLOD: bit s of the 16 sub-blocks (s = 4·quadrant + sub-quadrant, within quadrantMask's quadrants): that
  // sub-block is wholly fully morphed, so it is drawn with the mesh's coarse run of it (the next level's
  // grid: the same surface, a quarter of the triangles; cdlod.h, "Coarse sub-blocks").
  std::uint32_t coarseMask = 0;
  std::uint32_t variant = 0;  // method-specific (e.g. which edge-stitching index buffer)
};

// One pre-built cluster of bintree triangles (DrawKind::Clusters, RUSTiC, rustic.h): the method's static
// mesh, a shape on a lattice of (u, v) in positions' x and z, mapped onto the bintree triangle with apex
// `apex` and hypotenuse `end0`–`end1` (heightmap samples): sample = apex + (u·(end0 − apex) + v·(end1 −
// apex)) / drawParameter().
struct ClusterInstance {
  glm::ivec2 apex{0}, end0{0}, end1{0};
  std::uint32_t depth = 0;  // the bintree triangle's depth (0: a half of the map)
};

// DrawKind::DynamicMesh's stream (ROAM's queues, roam.h): a mesh the method keeps from frame to frame and a
// drawer mirrors on the GPU, patched where it changed. Each vertex slot holds the attributes of its geomorph,
// which the vertex shader (terrain_dynamic.vert) and its CPU twin (roamStreamHeight, roam.h) evaluate with
// the frame's StreamMorph; the attributes change only when the slot is given to another vertex.
struct StreamVertex {
  glm::vec4 a{
      0.0f};  // world x, its sample's height, world z, the height it morphs from (mid; = height: none)
  glm::vec4 b{0.0f};  // its diamond's error bound, its cylinder's radius, low and high (metres; 0: a corner)
};
struct StreamMorph {                 // the frame's geomorph uniforms (roam.h)
  glm::vec3 eye{0.0f};               // the eye rounded to float
  float pixelsPerMetre = 1.0f;       // K
  float tau = 1.0f, splitAt = 1.0f;  // τ, μτ (= τ: no geomorph)
  float margin_m = 0.0f;             // the disc's widening for the distances' rounding
};
// Triangles live in pages of kTrianglePage owned by the method's buckets, packed from each page's start;
// the rest of a page holds degenerate triangles (0, 0, 0), which draw nothing. The spans point into the
// method's state and are valid until its next select().
struct MeshStream {
  static constexpr std::uint32_t kVertexPage = 64;    // vertex slots per page (2 KB)
  static constexpr std::uint32_t kTrianglePage = 32;  // triangles per page (384 B of indices)
  // 0: no stream this frame (list.positions and list.indices instead). Another value than the last frame's:
  // the stream was written whole (a drawer uploads all of it).
  std::uint64_t generation = 0;
  std::uint64_t frame = 0;  // select()s since the generation began, 1 for the one that began it
  std::span<const StreamVertex> vertices;  // every slot (a free slot is used by no triangle)
  std::span<const std::uint32_t> indices;  // every page, 3·kTrianglePage indices each
  // The pages written by this select() (none for the one that began the generation: all of it is new).
  std::span<const std::uint32_t> vertexPages, indexPages;
  StreamMorph morph;
};

// Plain data, rebuilt each frame by select().
struct DrawList {
  std::vector<DrawRange> ranges;        // into LodMethod::staticMesh()->indices, triangles
  std::vector<GridInstance> instances;  // instances of the method's shared grid mesh
  // This frame's own mesh (DrawKind::DynamicMesh): world positions after morphing, each shared by the
  // triangles that use it, and the triangles as indices into them.
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;
  std::vector<ClusterInstance> clusters;  // DrawKind::Clusters
  // DrawKind::DynamicMesh when stream.generation ≠ 0 (then positions and indices are empty): list.ranges
  // are runs of whole pages of stream.indices to draw (baseVertex 0).
  MeshStream stream;
  std::uint64_t triangles = 0;
  std::uint64_t vertices = 0;  // vertices the GPU processes (shared within a range or an instance)
  void clear() {
    ranges.clear();
    instances.clear();
    positions.clear();
    indices.clear();
    clusters.clear();
    stream = MeshStream();
    triangles = vertices = 0;
  }
};

// Triangles in world space; indices into positions.
struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;
};
// Merges vertices with bit-identical positions (so a mesh drawn as separate instances becomes one surface);
// keeps first-use order.
void weldByPosition(TriangleMesh& mesh);

// Geometry uploaded to the GPU once. Positions in world metres (x, height, z); triangles wind
// counter-clockwise seen from above (+y).
struct StaticMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;
  // Optional, one per position: the height offset δv a geomorphing vertex sheds as its draw's morph goes
  // 0 -> 1 (thesis eq. 6: v' = v − t·δv). Empty when the method does not geomorph this way.
  std::vector<float> morphDelta_m;
  // Bumped by a method that replaces the mesh after build (the rings' per-view layouts): a drawer that
  // uploaded another revision uploads it again.
  std::uint64_t revision = 0;
  std::size_t bytes() const {
    return positions.size() * sizeof(glm::vec3) + indices.size() * sizeof(std::uint32_t) +
           morphDelta_m.size() * sizeof(float);
  }
};

struct LodStats {
  std::uint64_t vertices = 0;  // in the built structure
  std::uint64_t triangles = 0;
  std::uint64_t normals = 0;    // per-vertex normals stored (0 when normals come from the height texture)
  std::uint64_t texcoords = 0;  // per-vertex texture coordinates stored
  std::uint64_t meshBytes = 0;  // vertex + index + per-method structure bytes
  double buildMs = 0.0;
  double lastSelectMs = 0.0;
};

// How the GPU turns a DrawList into vertices (each kind has its vertex shader in gl/shaders/):
//  StaticRanges   — list.ranges over staticMesh(): y = position.y − range.morph · morphDelta_m[vertex];
//  GridInstances  — list.instances of staticMesh()'s unit grid, displaced and morphed per Strugar (cdlod.h);
//  GeoMipBlocks   — list.ranges over staticMesh() with the geomorph rule of geomipmap.h (per-edge morphs
//  packed
//                   into DrawRange::level; drawParameter() = the block side in quads);
//  Rings          — list.ranges over staticMesh() in camera-snapped local metres, list.instances a per-level
//                   table (not draws), heights from the texture with the ring morph of rings.h;
//  DynamicMesh    — ROAM: list.stream (the queues' mesh kept from frame to frame: per-vertex geomorph
//                   attributes morphed in the vertex shader, list.ranges its pages to draw; the drawer keeps
//                   a mirror and copies only the pages that changed), or, when stream.generation = 0 (the
//                   rebuild, the queues after a jump), list.positions and list.indices, morphed on the
//                   CPU and streamed as they are;
//  Clipmap        — list.ranges over staticMesh()'s local grid, list.instances a per-level table (not draws),
//                   heights from the per-level toroidal texture array (clipmap.h).
//  Clusters       — list.clusters, each the whole staticMesh() (a cluster shape) mapped onto a bintree
//                   triangle, heights from the texture (RUSTiC; drawParameter() = the lattice's side).
enum class DrawKind { StaticRanges, GridInstances, GeoMipBlocks, Rings, DynamicMesh, Clipmap, Clusters };

class LodMethod {
 public:
  virtual ~LodMethod() = default;
  virtual std::string_view name() const = 0;
  // Builds for `field`, which must outlive the method.
  virtual Status build(const Heightfield& field, const LodConfig& config) = 0;
  virtual void select(const View& view, float error_px, DrawList& out) = 0;
  virtual const StaticMesh* staticMesh() const = 0;
  virtual LodStats stats() const = 0;
  virtual DrawKind drawKind() const { return DrawKind::StaticRanges; }
  // A method-wide constant its vertex shader needs (see DrawKind); 0 when none.
  virtual std::uint32_t drawParameter() const { return 0; }
  // What `list` draws, in world space after morphing, exactly as the GPU would: the CPU twin of the method's
  // vertex shader, used by `krajina mesh` and the watertightness / error tests. The default handles
  // list.ranges over staticMesh(); methods that draw instances override it.
  virtual void drawnTriangles(const View& view, const DrawList& list, TriangleMesh& out) const;
};

// "reference" (more methods arrive with the LOD issue). Unknown name -> Error listing the known ones.
Result<std::unique_ptr<LodMethod>> makeLodMethod(std::string_view name);
std::vector<std::string> lodMethodNames();

// Writes the mesh as Wavefront OBJ after weldByPosition: world-space positions, one shared vertex per
// position, faces 1-based.
Status writeObj(const std::string& path, TriangleMesh mesh);

}  // namespace krajina
