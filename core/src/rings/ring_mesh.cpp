// The nested-rings mesh (thesis ch. 3, "Model – vlastní metoda"; Table 2): the quarter is generated level by
// level ("blocks", the thesis's wLOD: a step size and a step count), cell by cell, each triangle's corners
// made by MakeFace-style searches for an existing vertex — the six variants of Table 2 differ only in where
// they look — then mirrored in x and the half mirrored in z ("převrácením hotové části").
//
// Sections:
//   [names and layout]   ringDuplicateSearchName, thesisRingLayout, RingLayout::triangles
//   [quarter builder]    the searches, cells with stitching, the coarsest level's second diagonal pattern
//   [mirroring]          quarter -> half -> whole, sections and their vertex counts
#include <algorithm>
#include <cassert>
#include <chrono>
#include <unordered_map>

#include "krajina/core/rings.h"

namespace krajina {

// ---- [names and layout] ----

std::string_view ringDuplicateSearchName(RingDuplicateSearch search) {
  switch (search) {
    case RingDuplicateSearch::kNone:
      return "none";
    case RingDuplicateSearch::kNeighbourBlock:
      return "1";
    case RingDuplicateSearch::kThisBlock:
      return "2";
    case RingDuplicateSearch::kRecent:
      return "3";
    case RingDuplicateSearch::kNeighbourAndThisBlock:
      return "1+2";
    case RingDuplicateSearch::kNeighbourAndRecent:
      return "1+3";
    case RingDuplicateSearch::kExact:
      return "exact";
  }
  return "?";
}

bool isRingDuplicateSearch(int value) {
  return std::any_of(kRingDuplicateSearches.begin(), kRingDuplicateSearches.end(),
                     [&](RingDuplicateSearch s) { return int(s) == value; });
}

RingLayout thesisRingLayout(int levels, int steps) {
  assert(levels >= 1 && steps >= 2 && steps % 2 == 0);
  RingLayout layout;
  const int snap = 1 << (levels - 1);
  const float half = 0.5f * float(snap);
  layout.popFree = true;
  for (int k = 0; k < levels; ++k) {
    RingLevel level;
    level.step_samples = 1 << k;
    level.extent_samples = steps << k;
    if (k + 1 < levels) {
      // The widest band the snap allows: from where a jump can no longer reach the inner edge to where it can
      // reach the outer one.
      const float end = float(level.extent_samples) - half;
      float start = k == 0 ? 0.5f * end : float(steps << (k - 1)) + half;
      if (start >= end) {  // no room: a one-step band, which pops at snap jumps
        start = end - float(level.step_samples);
        layout.popFree = false;
      }
      level.morphStart_samples = start;
      level.morphEnd_samples = end;
    }
    layout.levels.push_back(level);
  }
  return layout;
}

std::uint64_t RingLayout::triangles() const {
  std::uint64_t quarter = 0;
  int inner = 0;
  for (const RingLevel& l : levels) {
    const std::uint64_t n = std::uint64_t(l.extent_samples / l.step_samples);
    const std::uint64_t n_in = std::uint64_t(inner / l.step_samples);
    quarter += 2 * (n * n - n_in * n_in) + 2 * n_in;  // two per cell, one more per stitched cell
    inner = l.extent_samples;
  }
  return 4 * quarter;
}

// ---- [quarter builder] ----

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

class QuarterBuilder {
 public:
  QuarterBuilder(const RingLayout& layout, RingDuplicateSearch search) : layout_(layout), search_(search) {
    // "Recently made": the triangle corners this block emitted last. A cell shares its bottom corners with
    // the row below, made about one row ago (6 corners per cell), so the window holds a row of the widest
    // level and a bit: 7 per cell + 4. The first full-width row above a ring's side rows reaches further back
    // (its stitched cells emit 9 corners each), and some of its corners are missed: duplicates, as in the
    // thesis, whose variant 3 made 85 more vertices per quarter than variant 2 beside its 325 seam
    // duplicates. The thesis does not give its window; this one lands within 20 vertices (0.1 %) of its
    // counts for 3 and 1+3.
    int widest = 0;
    for (const RingLevel& l : layout.levels) widest = std::max(widest, l.extent_samples / l.step_samples);
    window_ = 7 * std::size_t(widest) + 4;
  }

  RingMesh& mesh() { return mesh_; }

  // Level k, cells (i, j) in its own steps, diagonal pattern parity_shift (0: world parity for O/s_k even).
  void level(int k, int parity_shift, bool alternate) {
    const RingLevel& l = layout_.levels[std::size_t(k)];
    const int s = l.step_samples;
    const int n = l.extent_samples / s;
    const int inner = k == 0 ? 0 : layout_.levels[std::size_t(k) - 1].extent_samples;
    const int n_in = inner / s;
    alternate_ = alternate;
    if (!alternate_) {
      neighbour_.swap(block_);
      block_.clear();
      block_first_ = mesh_.indices.size();
      if (k == 0) neighbour_.clear();
    }
    // Side rows (next to the finer level), then the full-width top rows: two sections.
    for (int part = 0; part < (n_in > 0 ? 2 : 1); ++part) {
      RingSection sec;
      sec.firstIndex = std::uint32_t(mesh_.indices.size());
      sec.level = k;
      sec.parity = k + 1 == int(layout_.levels.size()) ? parity_shift : -1;
      const bool side = n_in > 0 && part == 0;
      const int j0 = side ? 0 : n_in, j1 = side ? n_in : n;
      sec.lo = {side ? inner : 0, j0 * s};
      sec.hi = {l.extent_samples, j1 * s};
      for (int j = j0; j < j1; ++j)
        for (int i = (j < n_in ? n_in : 0); i < n; ++i) {
          Stitch stitch = Stitch::kNone;
          if (j < n_in && i == n_in) stitch = Stitch::kLeft;
          if (j == n_in && i < n_in) stitch = Stitch::kBottom;
          cell(i * s, j * s, s, (i + j + parity_shift) % 2 == 0, stitch);
        }
      sec.indexCount = std::uint32_t(mesh_.indices.size()) - sec.firstIndex;
      mesh_.sections.push_back(sec);
    }
  }

 private:
  enum class Stitch { kNone, kBottom, kLeft };  // the cell edge (z = z0 or x = x0) on the finer level

  void cell(int x0, int z0, int s, bool even, Stitch stitch) {
    const glm::ivec2 p00{x0, z0}, p10{x0 + s, z0}, p11{x0 + s, z0 + s}, p01{x0, z0 + s};
    const int h = s / 2;
    // Even cells split along p00–p11: T1 = (p00, p10, p11) holds the bottom edge, T2 = (p00, p11, p01) the
    // left. Odd cells along p10–p01: T1 = (p00, p10, p01) holds both, T2 = (p10, p11, p01) neither.
    if (even) {
      if (stitch == Stitch::kBottom) {
        const glm::ivec2 m{x0 + h, z0};
        triangle(p00, m, p11), triangle(m, p10, p11);
      } else {
        triangle(p00, p10, p11);
      }
      if (stitch == Stitch::kLeft) {
        const glm::ivec2 m{x0, z0 + h};
        triangle(p00, p11, m), triangle(m, p11, p01);
      } else {
        triangle(p00, p11, p01);
      }
    } else {
      if (stitch == Stitch::kBottom) {
        const glm::ivec2 m{x0 + h, z0};
        triangle(p00, m, p01), triangle(m, p10, p01);
      } else if (stitch == Stitch::kLeft) {
        const glm::ivec2 m{x0, z0 + h};
        triangle(p00, p10, m), triangle(m, p10, p01);
      } else {
        triangle(p00, p10, p01);
      }
      triangle(p10, p11, p01);
    }
  }

  // Counter-clockwise seen from above (+y): with x east and z south that is a negative x/z cross product.
  void triangle(glm::ivec2 a, glm::ivec2 b, glm::ivec2 c) {
    const std::int64_t cross = std::int64_t(b.x - a.x) * (c.y - a.y) - std::int64_t(b.y - a.y) * (c.x - a.x);
    assert(cross != 0);
    if (cross > 0) std::swap(b, c);
    // The corners go to `pending_` first so a later corner's search sees the earlier ones of its triangle.
    pending_.clear();
    for (const glm::ivec2 p : {a, b, c}) pending_.push_back(vertex(p));
    mesh_.indices.insert(mesh_.indices.end(), pending_.begin(), pending_.end());
  }

  // The thesis's MakeFace: reuse an existing vertex where the variant's search finds one.
  std::uint32_t vertex(glm::ivec2 p) {
    if (alternate_) return alternateVertex(p);
    using S = RingDuplicateSearch;
    if (search_ == S::kExact) {
      const auto [it, made] = first_of_.try_emplace(key(p), 0u);
      if (made) it->second = add(p);
      return it->second;
    }
    if (search_ == S::kNeighbourBlock || search_ == S::kNeighbourAndThisBlock ||
        search_ == S::kNeighbourAndRecent)
      if (const std::uint32_t v = scanForward(neighbour_, 0, p); v != kNotFound) return v;
    if (search_ == S::kThisBlock || search_ == S::kNeighbourAndThisBlock)
      if (const std::uint32_t v = scanForward(block_, 0, p); v != kNotFound) return v;
    if (search_ == S::kRecent || search_ == S::kNeighbourAndRecent)
      if (const std::uint32_t v = scanRecent(p); v != kNotFound) return v;
    return add(p);
  }

  static constexpr std::uint32_t kNotFound = ~0u;

  std::uint32_t scanForward(const std::vector<std::uint32_t>& list, std::size_t from, glm::ivec2 p) const {
    for (std::size_t k = from; k < list.size(); ++k)
      if (mesh_.local_samples[list[k]] == p) return list[k];
    return kNotFound;
  }

  std::uint32_t scanRecent(glm::ivec2 p) const {
    const std::size_t end = mesh_.indices.size() + pending_.size();
    const std::size_t stop = end - block_first_ > window_ ? end - window_ : block_first_;
    for (std::size_t k = end; k-- > stop;) {
      const std::uint32_t v =
          k >= mesh_.indices.size() ? pending_[k - mesh_.indices.size()] : mesh_.indices[k];
      if (mesh_.local_samples[v] == p) return v;
    }
    return kNotFound;
  }

  std::uint32_t add(glm::ivec2 p) {
    const auto v = std::uint32_t(mesh_.local_samples.size());
    mesh_.local_samples.push_back(p);
    mesh_.level.push_back(std::uint8_t(levelOf(p)));
    block_.push_back(v);
    return v;
  }

  // The second diagonal pattern of the coarsest level has the same corners as the first: it takes their
  // vertices (without a search; "none" gives each of its triangles new ones, like every other triangle).
  std::uint32_t alternateVertex(glm::ivec2 p) {
    if (search_ == RingDuplicateSearch::kNone) return add(p);
    if (first_of_.empty())
      for (std::uint32_t v = 0; v < mesh_.local_samples.size(); ++v)
        first_of_.try_emplace(key(mesh_.local_samples[v]), v);
    const auto it = first_of_.find(key(p));
    assert(it != first_of_.end());
    return it->second;
  }

  static std::uint64_t key(glm::ivec2 p) {
    return (std::uint64_t(std::uint32_t(p.x)) << 32) | std::uint32_t(p.y);
  }

  // The finest level whose square holds p: so every copy of a position gets the same level (and height).
  int levelOf(glm::ivec2 p) const {
    const int r = std::max(std::abs(p.x), std::abs(p.y));
    for (std::size_t k = 0; k < layout_.levels.size(); ++k)
      if (r <= layout_.levels[k].extent_samples) return int(k);
    return int(layout_.levels.size()) - 1;
  }

  const RingLayout& layout_;
  RingDuplicateSearch search_;
  std::size_t window_ = 0;
  bool alternate_ = false;
  RingMesh mesh_;
  std::vector<std::uint32_t> block_, neighbour_;  // vertices made by the current / previous level
  std::vector<std::uint32_t> pending_;            // the corners of the triangle being made
  std::size_t block_first_ = 0;                   // the current level's first index
  std::unordered_map<std::uint64_t, std::uint32_t> first_of_;
};

}  // namespace

// ---- [mirroring] ----

RingMesh buildRingMesh(const RingLayout& layout, RingDuplicateSearch search, bool both_parities) {
  assert(!layout.levels.empty());
  const auto t0 = std::chrono::steady_clock::now();
  QuarterBuilder builder(layout, search);
  const int levels = int(layout.levels.size());
  for (int k = 0; k < levels; ++k) builder.level(k, 0, false);
  // The coarsest level's world parity follows O/S; its other pattern is only needed when S is that level's
  // step (always) and there is more than one level (a single level's O/S is still its own parity: keep both
  // then too).
  if (both_parities) builder.level(levels - 1, 1, true);
  RingMesh mesh = std::move(builder.mesh());
  if (!both_parities)
    for (RingSection& s : mesh.sections) s.parity = -1;  // one pattern, always drawn

  // Quarter -> half (x -> −x) -> whole (z -> −z). A mirror reverses the winding.
  auto mirror = [&](bool in_x) {
    const auto nv = std::uint32_t(mesh.local_samples.size());
    const std::size_t ni = mesh.indices.size(), ns = mesh.sections.size();
    mesh.local_samples.reserve(2 * nv), mesh.level.reserve(2 * nv), mesh.indices.reserve(2 * ni);
    for (std::uint32_t v = 0; v < nv; ++v) {
      const glm::ivec2 p = mesh.local_samples[v];
      mesh.local_samples.push_back(in_x ? glm::ivec2(-p.x, p.y) : glm::ivec2(p.x, -p.y));
      mesh.level.push_back(mesh.level[v]);
    }
    for (std::size_t k = 0; k < ni; k += 3)
      mesh.indices.insert(mesh.indices.end(),
                          {mesh.indices[k] + nv, mesh.indices[k + 2] + nv, mesh.indices[k + 1] + nv});
    for (std::size_t k = 0; k < ns; ++k) {
      RingSection s = mesh.sections[k];
      s.firstIndex += std::uint32_t(ni);
      s.quadrant += in_x ? 1 : 2;
      if (in_x)
        s.lo.x = -mesh.sections[k].hi.x, s.hi.x = -mesh.sections[k].lo.x;
      else
        s.lo.y = -mesh.sections[k].hi.y, s.hi.y = -mesh.sections[k].lo.y;
      mesh.sections.push_back(s);
    }
  };
  mirror(true);
  mirror(false);

  std::vector<std::uint32_t> stamp(mesh.local_samples.size(), ~0u);
  for (std::uint32_t s = 0; s < mesh.sections.size(); ++s) {
    RingSection& sec = mesh.sections[s];
    for (std::uint32_t k = sec.firstIndex; k < sec.firstIndex + sec.indexCount; ++k)
      if (stamp[mesh.indices[k]] != s) stamp[mesh.indices[k]] = s, ++sec.vertexCount;
    if (sec.parity <= 0) mesh.drawnTriangles += sec.indexCount / 3;
  }
  mesh.buildMs = msSince(t0);
  return mesh;
}

}  // namespace krajina
