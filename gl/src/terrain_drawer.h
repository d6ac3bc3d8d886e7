// Private: terrain drawers. A drawer turns one DrawKind's DrawList (core/lod.h) into GPU draws over the LOD
// method's static mesh: its own vertex shader (with terrain.frag), vertex layout and per-draw packing, each
// in its own file (drawer_*.cpp). The registry below maps a DrawKind to its drawer, so a new LOD method is
// its core files plus one drawer and one vertex shader.
//
// Every drawer draws with one glMultiDrawElementsIndirect: one command per draw, and a per-draw record
// (DrawData) read as instanced attributes (divisor 1, selected by the command's baseInstance). The command
// and record buffers are rewritten whole each frame and grow geometrically.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include <glm/common.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "krajina/core/lod.h"
#include "krajina/core/result.h"
#include "krajina/core/slope_bounds.h"
#include "krajina/gl/objects.h"
#include "krajina/gl/pass.h"
#include "terrain_shading.h"

namespace krajina::gl {

// The x, z bounding rectangles of index ranges of a static mesh, each computed once (a scan of its indices)
// and kept: a method draws the same ranges frame after frame. Forgets all when it holds over 65 536.
class RangeFootprints {
 public:
  struct Rect {
    glm::vec2 lo, hi;
  };
  explicit RangeFootprints(const StaticMesh* mesh) : mesh_(mesh) {}
  const Rect& of(GLuint first, GLuint count, GLint base_vertex);

 private:
  const StaticMesh* mesh_;  // the method's; it outlives the drawer
  std::map<std::tuple<GLuint, GLuint, GLint>, Rect> rects_;
};

// Where TerrainDrawer::prepare splits a frame's draws.
struct DrawSplit {
  float distance_m = std::numeric_limits<float>::infinity();  // infinite: no split, every draw is Near
  glm::vec2 terrainExtent_m{0.0f};  // the terrain's x, z extent, which vertex shaders clamp vertices into
  // The terrain's lowest and highest heights: every vertex lies between them (an empty range: no bound).
  float minHeight_m = 0.0f, maxHeight_m = -1.0f;
  float spacing_m = 0.0f;  // metres per sample, for draws placed in samples (0: unknown, no footprint)
  // With bounds on the field's slopes (and a finite distance): the Near draws whose every shading normal
  // has y ≥ flatNormalY form the NearFlat set, which splat draws without the side plane.
  const SlopeBounds* slopes = nullptr;
  float flatNormalY = 2.0f;
};

// What a frame's split knows of a draw: a lower bound on the distance from the eye to everything it
// rasterises, and whether every shading normal it shows is flat by the split's slope bounds. The default
// keeps the draw in the NearSteep set of every split.
struct DrawFootprint {
  float nearest_m = 0.0f;
  bool flat = false;
};

class TerrainDrawer {
 public:
  virtual ~TerrainDrawer() = default;
  TerrainDrawer(const TerrainDrawer&) = delete;
  TerrainDrawer& operator=(const TerrainDrawer&) = delete;

  // Which of this frame's draws to issue: all, or a part of prepare's split (Near = NearSteep + NearFlat).
  enum class DrawSet { All, Near, NearSteep, NearFlat, Far };

  // This frame's draws from `list`, nearest to `eye` first (world metres). With a finite split distance,
  // the draws that may come within it of the eye (by each draw's conservative footprint) form the Near set
  // and the rest the Far set; with slope bounds, the Near draws whose footprint is flat by them form
  // NearFlat and the others NearSteep. Every set keeps the nearest-first order; the order of the sets is
  // NearSteep, NearFlat, Far.
  void prepare(const DrawList& list, const glm::vec3& eye, const DrawSplit& split = DrawSplit());
  // The buffers the vertex shader reads beyond the terrain's (TerrainLighting::addInputs).
  virtual void addInputs(Pass&) const {}
  // Issues the draws of `set`; the pass has bound the program and inputs.
  void draw(DrawSet set = DrawSet::All) const;
  // Draws in the Far set and the NearFlat set this frame (0 without a split, or without slope bounds).
  std::size_t farDraws() const { return std::size_t(draw_count_ - near_count_); }
  std::size_t flatDraws() const { return std::size_t(near_count_ - steep_count_); }

  // The generic program: terrain.frag reading every shading choice from the uniform blocks (and
  // KRAJINA_HOLES where the terrain has holes). Built with the drawer; the reference of the variants.
  GLuint program() const { return program_.id(); }
  // The program for `shading` (terrain_shading.h): this drawer's vertex shader with terrain.frag built with
  // its defines, on first use and kept; the generic program if that variant does not build
  // (variantError() says why).
  GLuint program(const TerrainShading& shading);
  const std::string& variantError() const { return variant_error_; }
  std::size_t variantsBuilt() const { return variants_.size(); }
  // The debug overlay's: this drawer's vertex shader with terrain_overlay.frag.
  GLuint overlayProgram() const { return overlay_program_.id(); }
  DrawKind kind() const { return kind_; }
  virtual std::size_t gpuBytes() const { return mesh_bytes_; }

 protected:
  struct DrawCommand {  // GL's DrawElementsIndirectCommand
    GLuint count, instanceCount, firstIndex;
    GLint baseVertex;
    GLuint baseInstance;
  };
  struct DrawData {  // per draw: KRAJINA_ATTR_DRAW_A, _B (vec4) and _I (uvec4)
    glm::vec4 a, b;
    glm::uvec4 i;
  };

  // Uploads the method's static mesh (positions, indices, morph deltas when it has them) and builds the
  // vertex array: positions at KRAJINA_ATTR_POSITION, morph deltas at KRAJINA_ATTR_MORPH_DELTA, the per-draw
  // record. Without a mesh (DrawKind::DynamicMesh) the drawer binds its own positions and indices.
  TerrainDrawer(DrawKind kind, Program program, const StaticMesh* mesh);
  TerrainDrawer(DrawKind kind, Program program, const StaticMesh& mesh)
      : TerrainDrawer(kind, std::move(program), &mesh) {}
  GLuint vertexArray() const { return vao_.id(); }
  // Uploads a replacement of the static mesh's positions and indices (a method that changes its mesh after
  // build: StaticMesh::revision) and binds them; morph deltas are not replaced.
  void replaceMesh(const StaticMesh& mesh);
  friend Result<std::unique_ptr<TerrainDrawer>> createTerrainDrawer(const LodMethod& method, bool holes);

  using Footprint = DrawFootprint;
  // Appends one draw of `count` indices from `first`, with its footprint (footprint(), rangeFootprint()).
  void add(GLuint first, GLuint count, GLint base_vertex, const DrawData& data, Footprint fp = {}) {
    commands_.push_back({count, 1, first, base_vertex, GLuint(records_.size())});
    records_.push_back(data);
    draw_footprints_.push_back(fp);
  }
  // The footprint of a draw within the rectangle [lo, hi] (world x, z), clamped into the terrain as a
  // vertex shader clamps its vertices: the distance from the eye to the box over it between the terrain's
  // lowest and highest heights (0 inside it), and, for a draw within the split distance, its slope bound.
  Footprint footprint(glm::vec2 lo, glm::vec2 hi) const {
    if (!splitting()) return {};
    if (extent_.x > 0.0f && extent_.y > 0.0f) {
      lo = glm::clamp(lo, glm::vec2(0.0f), extent_);
      hi = glm::clamp(hi, glm::vec2(0.0f), extent_);
    }
    const float dx = std::max({lo.x - eye_.x, 0.0f, eye_.x - hi.x});
    const float dz = std::max({lo.y - eye_.z, 0.0f, eye_.z - hi.y});
    const float dy =
        heights_.y >= heights_.x ? std::max({heights_.x - eye_.y, 0.0f, eye_.y - heights_.y}) : 0.0f;
    Footprint fp{std::sqrt(dx * dx + dy * dy + dz * dz), false};
    fp.flat = slopes_ && fp.nearest_m < split_m_ && slopes_->minNormalY(lo, hi) >= flat_normal_y_;
    return fp;
  }
  // The kind's packing: list → add() calls.
  virtual void pack(const DrawList& list) = 0;
  // The order to draw `count` draws in, nearest first by the horizontal distance of each draw's point(k)
  // (world metres) from the eye: the terrain pass's fragment shading dominates the frame, and a rasteriser's
  // early depth test skips what nearer terrain already covers (front to back: 20 % less frame time for
  // Geo-MipMapping along the flight at 1280×720 on llvmpipe).
  template <class Point>
  const std::vector<std::uint32_t>& nearestFirst(std::size_t count, Point&& point) {
    order_keys_.resize(count);
    for (std::size_t k = 0; k < count; ++k) {
      const glm::vec3 d = point(k) - eye_;
      order_keys_[k] = {d.x * d.x + d.z * d.z, std::uint32_t(k)};
    }
    std::sort(order_keys_.begin(), order_keys_.end());
    order_.resize(count);
    for (std::size_t k = 0; k < count; ++k) order_[k] = order_keys_[k].second;
    return order_;
  }
  // Whether this frame's prepare splits (footprints matter only then).
  bool splitting() const { return std::isfinite(split_m_); }
  // The footprint of a static-mesh range's rectangle moved by `offset`; the rectangle is looked up (and on
  // first use scanned) only while splitting.
  Footprint rangeFootprint(RangeFootprints& footprints, const DrawRange& r,
                           glm::vec2 offset = glm::vec2(0.0f)) const {
    if (!splitting()) return {};
    const RangeFootprints::Rect& rect = footprints.of(r.firstIndex, r.indexCount, r.baseVertex);
    return footprint(rect.lo + offset, rect.hi + offset);
  }
  // Grows `buffer` to hold `bytes` (geometrically) and writes them.
  static void upload(Buffer& buffer, std::size_t& capacity, const void* data, std::size_t bytes);

  std::uint32_t mesh_index_count_ = 0;

 private:
  glm::vec3 eye_{0.0f};
  glm::vec2 extent_{0.0f};
  glm::vec2 heights_{0.0f, -1.0f};  // the split's min and max height
  float split_m_ = std::numeric_limits<float>::infinity();
  const SlopeBounds* slopes_ = nullptr;
  float flat_normal_y_ = 2.0f;
  std::string_view vertex_shader_;  // the registry's, for the variants
  // Every program's defines beside the shading's: KRAJINA_HOLES (terrain.frag's variant for a terrain with
  // holes) and the draw kind's own (its vertex shader's constants shared with core, drawerDefines).
  std::vector<std::string> base_defines_;
  std::map<TerrainShading, Program> variants_;  // a failed build keeps an empty Program
  std::string variant_error_;

 protected:
  float spacing_m_ = 0.0f;  // the split's
  std::vector<std::pair<float, std::uint32_t>> order_keys_;
  std::vector<std::uint32_t> order_;
  DrawKind kind_;
  Program program_, overlay_program_;
  Buffer vertices_, indices_, morph_deltas_;
  VertexArray vao_;
  std::size_t mesh_bytes_ = 0;
  std::vector<DrawCommand> commands_, flat_commands_, far_commands_;
  std::vector<DrawData> records_;
  std::vector<Footprint> draw_footprints_;
  Buffer command_buffer_, record_buffer_;
  std::size_t command_capacity_ = 0, record_capacity_ = 0;
  GLsizei draw_count_ = 0, near_count_ = 0, steep_count_ = 0;
  // draw() issues a set in this many chunks with a glFlush between them on a software rasteriser (1 on a
  // GPU): llvmpipe bins a whole submission before its rasteriser threads start on it, so a flush after the
  // nearest draws lets them shade those pixels while the render thread still runs the vertex shader and
  // bins the rest (1280×720 CDLOD flight, the same CPU; wall 66 → 57–59 ms in one idle run, README).
  int flush_chunks_ = 1;
};

// The registry: each kind's vertex shader and factory.
struct TerrainDrawerEntry {
  DrawKind kind;
  std::string_view vertexShader;
  std::unique_ptr<TerrainDrawer> (*create)(const LodMethod& method, Program program);
};
std::span<const TerrainDrawerEntry> terrainDrawers();
// The defines a draw kind's vertex shader needs ("NAME VALUE"): constants it shares with its CPU twin in
// core.
std::vector<std::string> drawerDefines(DrawKind kind);

// The drawer for the method's DrawKind, its program built from the entry's vertex shader and terrain.frag.
// holes: a terrain with holes (TerrainMaterialsOptions::holes): terrain.frag's KRAJINA_HOLES variant, which
// discards the pixels over a hole; only then, since a discard costs a software rasteriser its early depth
// test.
Result<std::unique_ptr<TerrainDrawer>> createTerrainDrawer(const LodMethod& method, bool holes = false);

// The factories, one per drawer_*.cpp.
std::unique_ptr<TerrainDrawer> createStaticRangesDrawer(const LodMethod& method, Program program);
std::unique_ptr<TerrainDrawer> createGeoMipDrawer(const LodMethod& method, Program program);
std::unique_ptr<TerrainDrawer> createGridDrawer(const LodMethod& method, Program program);
std::unique_ptr<TerrainDrawer> createRingsDrawer(const LodMethod& method, Program program);
std::unique_ptr<TerrainDrawer> createDynamicMeshDrawer(const LodMethod& method, Program program);
std::unique_ptr<TerrainDrawer> createClipmapDrawer(const LodMethod& method, Program program);
std::unique_ptr<TerrainDrawer> createClusterDrawer(const LodMethod& method, Program program);

}  // namespace krajina::gl
