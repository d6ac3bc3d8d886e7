// DrawKind::Clipmap (geometry clipmaps, clipmap.h): the static local grid, one draw per block of each level;
// the list's instances are the per-level table. Heights live in an RG32F texture array, one N × N layer per
// level, kept in step with the method's toroidal store: each frame only the texel rows and columns that
// changed since this drawer's last upload are sent (glTextureSubImage3D), a whole layer only after a jump.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "bindings.h"
#include "krajina/core/clipmap.h"
#include "terrain_drawer.h"

namespace krajina::gl {
namespace {

class ClipmapDrawer final : public TerrainDrawer {
 public:
  ClipmapDrawer(const ClipmapLod& method, Program program)
      : TerrainDrawer(DrawKind::Clipmap, std::move(program), *method.staticMesh()), method_(method) {
    const ClipmapLayout& l = method.layout();
    size_ = l.textureSize();
    levels_ = l.levels;
    texture_ = createTexture(GL_TEXTURE_2D_ARRAY);
    glTextureStorage3D(texture_.id(), 1, GL_RG32F, size_, size_, levels_);
    glTextureParameteri(texture_.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(texture_.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    for (const ClipmapSection& sec : method.mesh().sections)
      sections_[sec.firstIndex] = {sec.lo, sec.hi, sec.indexCount};
  }

  void addInputs(Pass& pass) const override { pass.read(KRAJINA_TEX_CLIPMAP, texture_.id()); }
  std::size_t gpuBytes() const override {
    return TerrainDrawer::gpuBytes() + std::size_t(size_) * size_ * levels_ * 8;
  }

 private:
  // Blocks nearest first (the other drawers' order, for the rasteriser's early depth test): each range's
  // block centre from its section (found by its first index) and its level's corner; its footprint, for
  // the far-field split, the section's rectangle there (the band blends heights only).
  void pack(const DrawList& list) override {
    sync();
    const auto mask = GLuint(size_ - 1);
    corners_.clear();
    for (const GridInstance& g : list.instances)
      corners_.emplace_back(int(std::lround(g.origin_m.x / g.size_m)),
                            int(std::lround(g.origin_m.y / g.size_m)));
    for (std::uint32_t k : nearestFirst(list.ranges.size(), [&](std::size_t n) {
           const DrawRange& r = list.ranges[n];
           const GridInstance& g = list.instances[r.level];
           const auto it = sections_.find(r.firstIndex);
           const glm::vec2 local = it != sections_.end() ? 0.5f * glm::vec2(it->second.lo + it->second.hi)
                                                         : glm::vec2(0.5f * float(size_));
           const glm::vec2 c = (glm::vec2(corners_[r.level]) + local) * g.size_m;
           return glm::vec3(c.x, 0.0f, c.y);
         })) {
      const DrawRange& r = list.ranges[k];
      const GridInstance& g = list.instances[r.level];
      const glm::ivec2 corner = corners_[r.level];
      const auto it = sections_.find(r.firstIndex);
      // A range merged over several sections (or none known): no footprint, always in the near set.
      const bool one_section = it != sections_.end() && r.indexCount == it->second.indexCount;
      const Footprint fp = one_section ? footprint(glm::vec2(corner + it->second.lo) * g.size_m,
                                                   glm::vec2(corner + it->second.hi) * g.size_m)
                                       : Footprint{};
      add(r.firstIndex, r.indexCount, r.baseVertex,
          {glm::vec4(g.morphStart_m, g.morphEnd_m, 0, 0), glm::vec4(0),
           glm::uvec4(GLuint(corner.x), GLuint(corner.y), r.level, mask)},
          fp);
    }
  }

  // Uploads what the store changed since the last sync: per level, the lines between the windows.
  void sync() {
    const ClipmapHeights& h = method_.heights();
    if (!h.valid()) return;
    const auto corners = h.corners();
    if (uploaded_.size() != corners.size()) uploaded_.clear();
    lines_.clear();
    for (int l = 0; l < levels_; ++l) {
      if (uploaded_.empty()) {
        upload_layer(l);
        continue;
      }
      const std::size_t first = lines_.size();
      clipmapChangedLines(l, uploaded_[std::size_t(l)], corners[std::size_t(l)], size_, lines_);
      if (lines_.size() - first >= std::size_t(size_)) {
        lines_.resize(first);
        upload_layer(l);
      }
    }
    if (!lines_.empty()) {
      glPixelStorei(GL_UNPACK_ROW_LENGTH, size_);
      for (const ClipmapLine& line : lines_) {
        const glm::vec2* texels = h.level(line.level).data();
        if (line.row)
          glTextureSubImage3D(texture_.id(), 0, 0, line.index, line.level, size_, 1, 1, GL_RG, GL_FLOAT,
                              texels + std::size_t(line.index) * size_);
        else
          glTextureSubImage3D(texture_.id(), 0, line.index, 0, line.level, 1, size_, 1, GL_RG, GL_FLOAT,
                              texels + line.index);
      }
      glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    }
    uploaded_.assign(corners.begin(), corners.end());
  }
  void upload_layer(int l) {
    glTextureSubImage3D(texture_.id(), 0, 0, 0, l, size_, size_, 1, GL_RG, GL_FLOAT,
                        method_.heights().level(l).data());
  }

  const ClipmapLod& method_;
  int size_ = 0, levels_ = 0;
  Texture texture_;
  std::vector<glm::ivec2> uploaded_;
  std::vector<ClipmapLine> lines_;
  struct SectionRect {
    glm::ivec2 lo, hi;  // in the level's grid steps from its corner
    GLuint indexCount = 0;
  };
  std::unordered_map<std::uint32_t, SectionRect> sections_;  // by the section's first index
  std::vector<glm::ivec2> corners_;
};

}  // namespace

std::unique_ptr<TerrainDrawer> createClipmapDrawer(const LodMethod& method, Program program) {
  const auto* clipmap = dynamic_cast<const ClipmapLod*>(&method);
  if (!clipmap) return nullptr;
  return std::make_unique<ClipmapDrawer>(*clipmap, std::move(program));
}

}  // namespace krajina::gl
