// Geo-MipMapping: W. de Boer, "Fast Terrain Rendering Using Geometrical MipMapping" (2000), with the thesis's
// equations 1–6. The design (levels, δ, distances, neighbour pass, crack fixing, geomorphing, the GPU
// formula) is described in krajina/core/geomipmap.h.
//
// Sections: [codes] the DrawRange::level packing and the per-vertex morph; [build] positions, δv, blocks and
// their δ, patterns; [select] distances, λ, the neighbour pass, the draw list; [twin] drawnTriangles.
#include "krajina/core/geomipmap.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "geomipmap/patterns.h"
#include "lod_methods.h"

namespace krajina {
namespace {

// 16 B per sample: 16385² is 4.3 GB, and indices (j·W + i) stay far below 2^32.
constexpr std::size_t kMaxSamples = std::size_t(16385) * 16385;
// D'_L ≥ kMinRangeRatio · D'_{L−1}: every level keeps a morph range (de Boer's D_L may coincide when δ
// does not grow from one level to the next, which would make a level switch without a morph).
constexpr float kMinRangeRatio = 1.1f;
// Edge neighbours' continuous levels differ by at most this (see geomipmap.h: below 1 so that an edge between
// two blocks of the same level can morph continuously both when one of them has just switched and when the
// other is about to).
constexpr float kMaxLevelGap = 0.5f;

int ctz(int v) {
  return v == 0 ? 31 : std::countr_zero(unsigned(v));
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ---- [codes] ----

double geoMipDistanceFactor(double near_m, double nearTop_m, double errorPx, int viewportHeightPx) {
  const double a = near_m / std::abs(nearTop_m);              // eq. 3
  const double t = 2.0 * errorPx / double(viewportHeightPx);  // eq. 4
  return a / t;                                               // eq. 2
}

double geoMipOffAxisFactor(double tan_half_fov_y, double aspect) {
  const double t2 = tan_half_fov_y * tan_half_fov_y;
  return std::sqrt(1.0 + t2) * std::sqrt(1.0 + t2 * (1.0 + aspect * aspect));
}

std::uint32_t encodeGeoMipDrawCode(const GeoMipDrawCode& code) {
  assert(code.level < 16 && code.coarserEdges < 16);
  std::uint32_t v = code.level | (code.coarserEdges << 4);
  for (int k = 0; k < 4; ++k) {
    assert(code.edgeMorph[k] < 64);
    v |= code.edgeMorph[k] << (8 + 6 * k);
  }
  return v;
}

GeoMipDrawCode decodeGeoMipDrawCode(std::uint32_t level_field) {
  GeoMipDrawCode c;
  c.level = level_field & 15u;
  c.coarserEdges = (level_field >> 4) & 15u;
  for (int k = 0; k < 4; ++k) c.edgeMorph[k] = (level_field >> (8 + 6 * k)) & 63u;
  return c;
}

float geoMipVertexMorph(std::uint32_t code, float morph, std::uint32_t local_index, std::uint32_t width,
                        std::uint32_t side) {
  const int i = int(local_index % width), j = int(local_index / width), s = int(side);
  const std::uint32_t level = code & 15u, coarser = (code >> 4) & 15u;
  const int k = j == 0 ? 0 : i == s ? 1 : j == s ? 2 : i == 0 ? 3 : -1;
  float m = k < 0 ? morph : float((code >> (8 + 6 * k)) & 63u) / 63.0f;
  const std::uint32_t here = k < 0 ? level : level + ((coarser >> k) & 1u);
  const int lsb = (i | j) == 0 ? -1 : std::countr_zero(unsigned(i | j));  // GLSL findLSB
  if (lsb != int(here)) m = 0.0f;
  return m;
}

// ---- [build] ----

namespace {

// δ_L of a block: the largest |h − S_L| over its samples, S_L the level-L surface (cells split by their
// diagonals); made monotonic. O(samples) per level.
void computeBlockErrors(const Heightfield& f, GeoMipBlock& b) {
  b.delta_m.fill(0.0f);
  const auto heights = f.heights();
  const std::size_t w = std::size_t(f.width());
  for (int level = 1; level <= b.maxLevel; ++level) {
    const int p = 1 << level, nx = b.quadsX / p, nz = b.quadsZ / p;
    const float inv = 1.0f / float(p);
    float e = 0.0f;
    for (int cz = 0; cz < nz; ++cz) {
      for (int cx = 0; cx < nx; ++cx) {
        const int i0 = b.x0 + cx * p, j0 = b.z0 + cz * p;
        const float h00 = f.at(i0, j0), h10 = f.at(i0 + p, j0), h01 = f.at(i0, j0 + p),
                    h11 = f.at(i0 + p, j0 + p);
        const bool main = geomip::cellDiagonalIsMain(cx, cz, nx, nz);
        // A cell's east / south samples are the next cell's; the block's own outline is measured too.
        const int amax = cx == nx - 1 ? p : p - 1, bmax = cz == nz - 1 ? p : p - 1;
        for (int bb = 0; bb <= bmax; ++bb) {
          const float* row = &heights[std::size_t(j0 + bb) * w + std::size_t(i0)];
          const float v = float(bb) * inv;
          for (int a = 0; a <= amax; ++a) {
            const float u = float(a) * inv;
            float s;
            if (main)
              s = u >= v ? h00 + u * (h10 - h00) + v * (h11 - h10) : h00 + v * (h01 - h00) + u * (h11 - h01);
            else
              s = u + v <= 1.0f ? h00 + u * (h10 - h00) + v * (h01 - h00)
                                : h11 + (1.0f - u) * (h01 - h11) + (1.0f - v) * (h10 - h11);
            e = std::max(e, std::abs(row[a] - s));
          }
        }
      }
    }
    b.delta_m[level] = std::max(b.delta_m[level - 1], e);
  }
}

// δv of sample (gi, gj) (eq. 6): its height minus the average of the two vertices it lies between at the
// level that drops it (on a coarse cell's edge: the edge's ends; a coarse cell's centre: the ends of the
// cell's diagonal). 0 where no level of its block drops it or a neighbour would lie outside the terrain.
// Samples on a block edge see only that edge, so both blocks get the same δv.
float morphDelta(const Heightfield& f, int side, int levels, const std::vector<GeoMipBlock>& blocks,
                 int blocks_x, int gi, int gj) {
  const int li = gi % side, lj = gj % side;
  const int c = std::min(ctz(li), ctz(lj));
  if (c >= levels) return 0.0f;
  const bool centre = ((li >> c) & 1) && ((lj >> c) & 1);
  int qx = side, qz = side;  // a centre's block: its diagonal depends on the block's size
  if (centre) {
    const GeoMipBlock& b = blocks[std::size_t(gj / side) * std::size_t(blocks_x) + std::size_t(gi / side)];
    if (c + 1 > b.maxLevel) return 0.0f;
    qx = b.quadsX, qz = b.quadsZ;
  }
  const geomip::Neighbours nb = geomip::coarseNeighbours(li, lj, c, qx, qz);
  const int i1 = gi - li + nb.i1, j1 = gj - lj + nb.j1, i2 = gi - li + nb.i2, j2 = gj - lj + nb.j2;
  if (std::min({i1, i2, j1, j2}) < 0 || std::max(i1, i2) >= f.width() || std::max(j1, j2) >= f.height())
    return 0.0f;
  return f.at(gi, gj) - 0.5f * (f.at(i1, j1) + f.at(i2, j2));
}

}  // namespace

Status GeoMipMapLod::build(const Heightfield& field, const LodConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  const int bs = config.blockSize;
  if (bs != 17 && bs != 33 && bs != 65 && bs != 129)
    return Error{
        fmt::format("geomipmap: block size {} is not one of 17, 33, 65, 129 (2^n + 1 samples per side)", bs)};
  if (field.sampleCount() > kMaxSamples)
    return Error{fmt::format("geomipmap: {}x{} samples exceed its limit of 16385x16385 (16 B per sample)",
                             field.width(), field.height())};
  width_ = field.width();
  const int w = field.width(), h = field.height();
  const float sp = field.spacing();
  side_ = bs - 1;
  levels_ = std::countr_zero(unsigned(side_));
  blocks_x_ = (w + side_ - 2) / side_;
  blocks_z_ = (h + side_ - 2) / side_;

  // Blocks, their neighbours, bounding boxes and δ.
  blocks_.assign(std::size_t(blocks_x_) * std::size_t(blocks_z_), GeoMipBlock{});
  std::array<std::array<int, 2>, 4> shape_quads{};
  std::array<bool, 4> shape_used{};
  for (int bz = 0; bz < blocks_z_; ++bz) {
    for (int bx = 0; bx < blocks_x_; ++bx) {
      GeoMipBlock& b = blocks_[std::size_t(bz) * blocks_x_ + bx];
      b.x0 = bx * side_, b.z0 = bz * side_;
      b.quadsX = std::min(side_, w - 1 - b.x0);
      b.quadsZ = std::min(side_, h - 1 - b.z0);
      b.maxLevel = std::min({levels_, ctz(b.quadsX), ctz(b.quadsZ)});
      b.shape = (b.quadsX < side_ ? 1 : 0) | (b.quadsZ < side_ ? 2 : 0);
      shape_quads[b.shape] = {b.quadsX, b.quadsZ};
      shape_used[b.shape] = true;
      const int id = bz * blocks_x_ + bx;
      b.neighbour = {bz > 0 ? id - blocks_x_ : -1, bx + 1 < blocks_x_ ? id + 1 : -1,
                     bz + 1 < blocks_z_ ? id + blocks_x_ : -1, bx > 0 ? id - 1 : -1};
      float lo = field.at(b.x0, b.z0), hi = lo;
      for (int j = b.z0; j <= b.z0 + b.quadsZ; ++j)
        for (int i = b.x0; i <= b.x0 + b.quadsX; ++i)
          lo = std::min(lo, field.at(i, j)), hi = std::max(hi, field.at(i, j));
      b.lo = glm::vec3(float(b.x0) * sp, lo, float(b.z0) * sp);
      b.hi = glm::vec3(float(b.x0 + b.quadsX) * sp, hi, float(b.z0 + b.quadsZ) * sp);
      computeBlockErrors(field, b);
    }
  }

  // The static vertex buffer: every sample, with its δv.
  mesh_ = {};
  mesh_.positions.resize(field.sampleCount());
  mesh_.morphDelta_m.resize(field.sampleCount());
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const std::size_t v = std::size_t(j) * std::size_t(w) + std::size_t(i);
      mesh_.positions[v] = glm::vec3(float(i) * sp, field.at(i, j), float(j) * sp);
      mesh_.morphDelta_m[v] = morphDelta(field, side_, levels_, blocks_, blocks_x_, i, j);
    }
  }

  // Index patterns: per block shape, level and coarser-edge mask.
  std::vector<std::uint32_t> sorted;
  for (int shape = 0; shape < 4; ++shape) {
    patterns_[shape].assign(std::size_t(levels_ + 1) * 16, Pattern{});
    if (!shape_used[shape]) continue;
    for (int level = 0; level <= levels_; ++level) {
      for (unsigned mask = 0; mask < 16; ++mask) {
        Pattern& pat = patterns_[shape][std::size_t(level) * 16 + mask];
        pat.firstIndex = std::uint32_t(mesh_.indices.size());
        if (!geomip::appendPattern(shape_quads[shape][0], shape_quads[shape][1], level, mask, w,
                                   mesh_.indices))
          continue;
        pat.indexCount = std::uint32_t(mesh_.indices.size()) - pat.firstIndex;
        sorted.assign(mesh_.indices.begin() + pat.firstIndex, mesh_.indices.end());
        std::sort(sorted.begin(), sorted.end());
        pat.vertexCount = std::uint32_t(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
      }
    }
  }

  // Per-frame data and what selection reads per block, compactly; groups of 8 x 8 blocks for culling.
  stride_ = std::size_t(levels_) + 1;
  boxes_.resize(blocks_.size() * 6);
  for (std::size_t id = 0; id < blocks_.size(); ++id) {
    const GeoMipBlock& b = blocks_[id];
    std::copy_n(&b.lo.x, 3, &boxes_[id * 6]);
    std::copy_n(&b.hi.x, 3, &boxes_[id * 6 + 3]);
  }
  groups_.clear();
  groups_x_ = (blocks_x_ + kGroupBlocks - 1) / kGroupBlocks;
  group_margin_ = (int(std::ceil(float(levels_) / kMaxLevelGap)) + kGroupBlocks - 1) / kGroupBlocks;
  for (int gz = 0; gz < blocks_z_; gz += kGroupBlocks)
    for (int gx = 0; gx < blocks_x_; gx += kGroupBlocks) {
      Group g{gx,
              gz,
              std::min(gx + kGroupBlocks, blocks_x_),
              std::min(gz + kGroupBlocks, blocks_z_),
              glm::vec3(1e30f),
              glm::vec3(-1e30f)};
      for (int z = g.z0; z < g.z1; ++z)
        for (int x = g.x0; x < g.x1; ++x) {
          const GeoMipBlock& b = blocks_[std::size_t(z) * blocks_x_ + x];
          g.lo = glm::min(g.lo, b.lo), g.hi = glm::max(g.hi, b.hi);
        }
      groups_.push_back(g);
    }
  group_side_.assign(groups_.size(), 0);
  group_active_.assign(groups_.size(), 1);
  active_ = {0, 0, blocks_x_, blocks_z_};
  lambda_.assign(blocks_.size(), 0.0f);
  level_.assign(blocks_.size(), 0);
  morph_.assign(blocks_.size(), 0.0f);
  dist_key_ = {-1.0f, -1.0f, -1.0f, -1.0f};
  stats_ = {};
  stats_.vertices = mesh_.positions.size();
  stats_.triangles = mesh_.indices.size() / 3;  // of all the patterns
  // Vertices, δv, patterns; per block its record, box, the three distance tables and λ, t, L.
  stats_.meshBytes = mesh_.bytes() + groups_.size() * sizeof(Group) +
                     blocks_.size() * (sizeof(GeoMipBlock) + 6 * sizeof(float) + 3 * stride_ * sizeof(float) +
                                       2 * sizeof(float) + 1);
  stats_.buildMs = msSince(t0);
  return Ok{};
}

// ---- [select] ----

namespace {

enum class Side { kOutside, kInside, kPartly };

// Like Frustum::intersectsBox, and also telling a box wholly inside.
Side classify(const Frustum& frustum, const glm::vec3& lo, const glm::vec3& hi) {
  bool inside = true;
  for (const auto& p : frustum.planes) {
    const glm::vec3 n(p);
    const glm::vec3 far(n.x >= 0 ? hi.x : lo.x, n.y >= 0 ? hi.y : lo.y, n.z >= 0 ? hi.z : lo.z);
    const glm::vec3 near(n.x >= 0 ? lo.x : hi.x, n.y >= 0 ? lo.y : hi.y, n.z >= 0 ? lo.z : hi.z);
    if (glm::dot(n, far) + p.w < 0.0f) return Side::kOutside;
    if (glm::dot(n, near) + p.w < 0.0f) inside = false;
  }
  return inside ? Side::kInside : Side::kPartly;
}

}  // namespace

void GeoMipMapLod::updateDistances(const View& view, float error_px) {
  const std::array<float, 4> key{error_px, float(view.viewportHeight_px), float(view.viewportWidth_px),
                                 view.fovY_rad};
  if (key == dist_key_) return;
  dist_key_ = key;
  // A = n / |t| with t = n·tan(fovY/2), the top of the near plane.
  const double tan_half = std::tan(0.5 * double(view.fovY_rad));
  const double c = geoMipDistanceFactor(1.0, tan_half, std::max(error_px, 1e-3f), view.viewportHeight_px);
  const double k =
      geoMipOffAxisFactor(tan_half, double(view.viewportWidth_px) / double(view.viewportHeight_px));
  const std::size_t n = blocks_.size() * stride_;
  dist_.assign(n, 0.0f);
  switch_.assign(n, 0.0f);
  switch_sq_.assign(n, std::numeric_limits<float>::infinity());  // levels beyond a block's coarsest: never
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    float* d = &dist_[b * stride_];
    float* sw = &switch_[b * stride_];
    float* sq = &switch_sq_[b * stride_];
    sq[0] = 0.0f;
    for (int level = 1; level <= blocks_[b].maxLevel; ++level) {
      d[level] = float(double(blocks_[b].delta_m[level]) * c);  // eq. 1
      sw[level] = std::max(float(double(d[level]) * k), kMinRangeRatio * sw[level - 1]);
      sq[level] = sw[level] * sw[level];
    }
  }
}

void GeoMipMapLod::limitNeighbourLevels() {
  // λ_b = min over c of (λ_c + kMaxLevelGap · L1 grid distance): a forward and a backward sweep, over the
  // active rectangle (blocks outside it cannot reach the visible ones: see select()).
  const int bx = blocks_x_, x0 = active_.x0, x1 = active_.x1, z0 = active_.z0, z1 = active_.z1;
  float* l = lambda_.data();
  for (int z = z0; z < z1; ++z) {
    float* row = l + std::size_t(z) * bx;
    if (z > z0)
      for (int x = x0; x < x1; ++x) row[x] = std::min(row[x], row[x - bx] + kMaxLevelGap);
    for (int x = x0 + 1; x < x1; ++x) row[x] = std::min(row[x], row[x - 1] + kMaxLevelGap);
  }
  for (int z = z1 - 1; z >= z0; --z) {
    float* row = l + std::size_t(z) * bx;
    if (z + 1 < z1)
      for (int x = x0; x < x1; ++x) row[x] = std::min(row[x], row[x + bx] + kMaxLevelGap);
    for (int x = x1 - 2; x >= x0; --x) row[x] = std::min(row[x], row[x + 1] + kMaxLevelGap);
  }
  // (L, t) of every block.
  for (int z = z0; z < z1; ++z)
    for (int x = x0; x < x1; ++x) {
      const std::size_t id = std::size_t(z) * bx + x;
      const int top = blocks_[id].maxLevel;
      const int level = std::min(int(l[id]), top);
      level_[id] = std::uint8_t(level);
      morph_[id] = level == top ? 0.0f : l[id] - float(level);
    }
}

void GeoMipMapLod::classifyGroups(const View& view) {
  const glm::vec3 eye(view.position_m);
  for (std::size_t g = 0; g < groups_.size(); ++g)
    group_side_[g] = std::uint8_t(
        view.cull ? classify(view.frustumRelative, groups_[g].lo - eye, groups_[g].hi - eye) : Side::kInside);
  // Active: within group_margin_ groups of one not outside. The margin exceeds the reach of the neighbour
  // pass (λ ≤ levels, kMaxLevelGap per block: 2·levels blocks), so blocks beyond it cannot change the levels
  // of the visible blocks or of their neighbours.
  const int gx = groups_x_, gz = int(groups_.size()) / std::max(groups_x_, 1);
  int x0 = gx, x1 = -1, z0 = gz, z1 = -1;
  for (int z = 0; z < gz; ++z)
    for (int x = 0; x < gx; ++x)
      if (group_side_[std::size_t(z) * gx + x] != std::uint8_t(Side::kOutside))
        x0 = std::min(x0, x), x1 = std::max(x1, x), z0 = std::min(z0, z), z1 = std::max(z1, z);
  for (std::size_t g = 0; g < groups_.size(); ++g) group_active_[g] = 0;
  if (x1 < 0) {
    active_ = {0, 0, 0, 0};
    return;
  }
  for (int z = 0; z < gz; ++z)
    for (int x = 0; x < gx; ++x) {
      if (group_side_[std::size_t(z) * gx + x] == std::uint8_t(Side::kOutside)) continue;
      for (int dz = std::max(0, z - group_margin_); dz <= std::min(gz - 1, z + group_margin_); ++dz)
        for (int dx = std::max(0, x - group_margin_); dx <= std::min(gx - 1, x + group_margin_); ++dx)
          group_active_[std::size_t(dz) * gx + dx] = 1;
    }
  x0 = std::max(0, x0 - group_margin_), x1 = std::min(gx - 1, x1 + group_margin_);
  z0 = std::max(0, z0 - group_margin_), z1 = std::min(gz - 1, z1 + group_margin_);
  active_ = {x0 * kGroupBlocks, z0 * kGroupBlocks, std::min((x1 + 1) * kGroupBlocks, blocks_x_),
             std::min((z1 + 1) * kGroupBlocks, blocks_z_)};
}

void GeoMipMapLod::emitBlock(std::size_t id, DrawList& out) const {
  const GeoMipBlock& b = blocks_[id];
  const int level = level_[id];
  const float t = morph_[id];
  std::uint32_t code = std::uint32_t(level), coarser = 0;
  for (int k = 0; k < 4; ++k) {
    const int nb = b.neighbour[k];
    float edge_morph = t;  // the terrain's outline: nobody else draws it
    if (nb >= 0) {
      // Both blocks compute the same: stitched (or the coarser side of a stitch) -> 0; same level ->
      // min(max(t, t_nb), 2·min(t, t_nb)), never ahead of the block further along (see the header).
      const int nb_level = level_[std::size_t(nb)];
      assert(std::abs(nb_level - level) <= 1);
      if (nb_level > level) coarser |= 1u << k;
      const float t_nb = morph_[std::size_t(nb)];
      edge_morph = nb_level == level ? std::min(std::max(t, t_nb), 2.0f * std::min(t, t_nb)) : 0.0f;
    }
    // Rounded down: the quantized morph never runs ahead of the exact one.
    code |= std::uint32_t(std::min(edge_morph, 1.0f) * 63.0f) << (8 + 6 * k);
  }
  code |= coarser << 4;
  const Pattern& pat = patterns_[b.shape][std::size_t(level) * 16 + coarser];
  assert(pat.indexCount > 0);
  DrawRange& r = out.ranges.emplace_back();
  r.firstIndex = pat.firstIndex;
  r.indexCount = pat.indexCount;
  r.baseVertex = std::int32_t(b.z0 * width_ + b.x0);
  r.level = code;
  r.morph = t;
  out.triangles += pat.indexCount / 3;
  out.vertices += pat.vertexCount;
}

void GeoMipMapLod::emit(const View& view, DrawList& out) const {
  out.ranges.reserve(blocks_.size());
  const glm::vec3 eye(view.position_m);
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    const Side side = Side(group_side_[gi]);
    if (side == Side::kOutside) continue;
    const Group& g = groups_[gi];
    for (int z = g.z0; z < g.z1; ++z)
      for (int x = g.x0; x < g.x1; ++x) {
        const std::size_t id = std::size_t(z) * std::size_t(blocks_x_) + std::size_t(x);
        if (side == Side::kPartly &&
            !view.frustumRelative.intersectsBox(blocks_[id].lo - eye, blocks_[id].hi - eye))
          continue;
        emitBlock(id, out);
      }
  }
}

void GeoMipMapLod::select(const View& view, float error_px, DrawList& out) {
  const auto t0 = std::chrono::steady_clock::now();
  out.clear();
  updateDistances(view, error_px);
  classifyGroups(view);
  const glm::vec3 eye(view.position_m);
  const std::size_t stride = stride_;
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    const Group& g = groups_[gi];
    for (int z = g.z0; z < g.z1; ++z)
      for (int x = g.x0; x < g.x1; ++x) {
        const std::size_t id = std::size_t(z) * std::size_t(blocks_x_) + std::size_t(x);
        if (!group_active_[gi]) {
          lambda_[id] = float(blocks_[id].maxLevel);  // out of reach of every visible block
          continue;
        }
        // Squared 3-D distance to the nearest point of the bounding box, against the squared switch
        // distances.
        const float* box = &boxes_[id * 6];
        const float dx = std::max(std::max(box[0] - eye.x, eye.x - box[3]), 0.0f);
        const float dy = std::max(std::max(box[1] - eye.y, eye.y - box[4]), 0.0f);
        const float dz = std::max(std::max(box[2] - eye.z, eye.z - box[5]), 0.0f);
        const float d2 = dx * dx + dy * dy + dz * dz;
        const float* sq = &switch_sq_[id * stride];
        int level = 0;
        for (std::size_t l = 1; l < stride; ++l) level += d2 >= sq[l];
        float lam = float(level);
        if (level + 1 < int(stride) && sq[level + 1] < std::numeric_limits<float>::infinity()) {
          const float* sw = &switch_[id * stride];
          lam += std::min((std::sqrt(d2) - sw[level]) / (sw[level + 1] - sw[level]), 1.0f);  // eq. 5
        }
        lambda_[id] = lam;
      }
  }
  limitNeighbourLevels();
  emit(view, out);
  stats_.lastSelectMs = msSince(t0);
}

void GeoMipMapLod::selectLevels(const View& view, std::span<const float> lambda, DrawList& out) {
  assert(lambda.size() == blocks_.size());
  out.clear();
  classifyGroups(view);
  active_ = {0, 0, blocks_x_, blocks_z_};
  for (std::size_t id = 0; id < blocks_.size(); ++id)
    lambda_[id] = std::clamp(lambda[id], 0.0f, float(blocks_[id].maxLevel));
  limitNeighbourLevels();
  emit(view, out);
}

// ---- [twin] ----

void GeoMipMapLod::drawnTriangles(const View& /*view*/, const DrawList& list, TriangleMesh& out) const {
  const std::size_t stride = std::size_t(side_) + 1;
  std::vector<std::uint32_t> slot(stride * stride), stamp(stride * stride, 0);
  std::uint32_t generation = 0;
  const auto w = std::uint32_t(width_);
  for (const DrawRange& r : list.ranges) {
    ++generation;
    for (std::uint32_t k = r.firstIndex; k < r.firstIndex + r.indexCount; ++k) {
      const std::uint32_t local = mesh_.indices[k];
      const std::size_t key = std::size_t(local / w) * stride + local % w;
      if (stamp[key] != generation) {
        stamp[key] = generation;
        slot[key] = std::uint32_t(out.positions.size());
        const auto v = std::size_t(std::int64_t(local) + r.baseVertex);
        glm::vec3 pos = mesh_.positions[v];
        pos.y -= geoMipVertexMorph(r.level, r.morph, local, w, std::uint32_t(side_)) * mesh_.morphDelta_m[v];
        out.positions.push_back(pos);
      }
      out.indices.push_back(slot[key]);
    }
  }
}

std::unique_ptr<LodMethod> makeGeoMipMapLod() {
  return std::make_unique<GeoMipMapLod>();
}

}  // namespace krajina
