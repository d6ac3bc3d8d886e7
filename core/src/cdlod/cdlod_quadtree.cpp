// CDLOD's min/max quadtree and per-level errors (F. Strugar, "Continuous Distance-Dependent Level of Detail
// for Rendering Heightmaps", JGT 2009, §2.1). The tree is implicit — one row-major array of (min, max) per
// level, children found by index — so a node costs 4 B (two uint16 heights quantised over the terrain's
// range, min rounded down and max up so the box always contains the surface).
#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <thread>

#include "cdlod_surface.h"
#include "krajina/core/cdlod.h"

namespace krajina {
namespace {

int topLevel(int width, int height, int leaf_quads) {
  const int quads = std::max(width, height) - 1;
  int top = 0;
  while ((std::int64_t(leaf_quads) << top) < quads) ++top;
  return top;
}

int nodesAlong(int samples, int leaf_quads, int level) {
  const std::int64_t q = std::int64_t(leaf_quads) << level;
  return std::max(1, int((std::int64_t(samples - 1) + q - 1) / q));
}

}  // namespace

void CdlodQuadtree::build(const Heightfield& field, int leaf_quads) {
  assert(leaf_quads >= 1 && !field.empty());
  leaf_quads_ = leaf_quads;
  const int w = field.width(), h = field.height();
  levels_.assign(std::size_t(topLevel(w, h, leaf_quads)) + 1, Level{});

  // Leaves in float first: one pass over the rows, each row updating the leaves it touches (a row on a leaf
  // boundary belongs to the leaves on both sides, and so does a boundary column).
  const int nx = nodesAlong(w, leaf_quads, 0), nz = nodesAlong(h, leaf_quads, 0);
  std::vector<float> leaf_lo(std::size_t(nx) * nz, INFINITY), leaf_hi(std::size_t(nx) * nz, -INFINITY);
  float all_lo = INFINITY, all_hi = -INFINITY;
  for (int j = 0; j < h; ++j) {
    // The leaves z with z·Q <= j <= (z+1)·Q.
    const int z_a = std::min(j / leaf_quads, nz - 1);
    const int z_b = std::min(j % leaf_quads == 0 ? std::max(j / leaf_quads - 1, 0) : j / leaf_quads, z_a);
    const float* row = field.heights().data() + std::size_t(j) * std::size_t(w);
    for (int x = 0; x < nx; ++x) {
      const int i0 = x * leaf_quads, i1 = std::min(i0 + leaf_quads, w - 1);
      float lo = row[i0], hi = row[i0];
      for (int i = i0 + 1; i <= i1; ++i) lo = std::min(lo, row[i]), hi = std::max(hi, row[i]);
      for (const int z : {z_a, z_b}) {
        const std::size_t k = std::size_t(z) * nx + x;
        leaf_lo[k] = std::min(leaf_lo[k], lo), leaf_hi[k] = std::max(leaf_hi[k], hi);
      }
      all_lo = std::min(all_lo, lo), all_hi = std::max(all_hi, hi);
    }
  }

  // 65000 rather than 65535 steps: headroom so that the largest code still dequantises above the maximum.
  base_m_ = all_lo;
  step_m_ = all_hi > all_lo ? (all_hi - all_lo) / 65000.0f : 1.0f;
  auto quantise_down = [&](float v) {
    auto c = std::uint16_t(std::clamp(std::floor((double(v) - base_m_) / step_m_), 0.0, 65535.0));
    while (c > 0 && dequantise(c) > v) --c;
    return c;
  };
  auto quantise_up = [&](float v) {
    auto c = std::uint16_t(std::clamp(std::ceil((double(v) - base_m_) / step_m_), 0.0, 65535.0));
    while (c < 65535 && dequantise(c) < v) ++c;
    return c;
  };

  Level& leaves = levels_[0];
  leaves.nx = nx, leaves.nz = nz;
  leaves.nodes.resize(leaf_lo.size());
  for (std::size_t k = 0; k < leaf_lo.size(); ++k)
    leaves.nodes[k] = {quantise_down(leaf_lo[k]), quantise_up(leaf_hi[k])};

  // Parents: the children's footprints (with their shared boundaries) cover the parent's exactly.
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    const Level& child = levels_[l - 1];
    Level& level = levels_[l];
    level.nx = nodesAlong(w, leaf_quads, int(l)), level.nz = nodesAlong(h, leaf_quads, int(l));
    level.nodes.assign(std::size_t(level.nx) * level.nz, MinMax{65535, 0});
    for (int z = 0; z < child.nz; ++z)
      for (int x = 0; x < child.nx; ++x) {
        const MinMax& c = child.nodes[std::size_t(z) * child.nx + x];
        MinMax& p = level.nodes[std::size_t(z / 2) * level.nx + std::size_t(x / 2)];
        p.lo = std::min(p.lo, c.lo), p.hi = std::max(p.hi, c.hi);
      }
  }
  for (Level& level : levels_) {
    std::uint16_t range = 0;
    for (const MinMax& m : level.nodes) range = std::max(range, std::uint16_t(m.hi - m.lo));
    level.maxRange_m = float(range) * step_m_;
  }
}

std::size_t CdlodQuadtree::nodeCount() const {
  std::size_t n = 0;
  for (const Level& l : levels_) n += l.nodes.size();
  return n;
}

std::size_t CdlodQuadtree::bytesFor(int width, int height, int leaf_quads) {
  std::size_t n = 0;
  for (int l = 0; l <= topLevel(width, height, leaf_quads); ++l)
    n += std::size_t(nodesAlong(width, leaf_quads, l)) * std::size_t(nodesAlong(height, leaf_quads, l));
  return n * sizeof(MinMax);
}

void cdlodRowSurface(const float* r0, const float* r1, int w, int step, float v, float* out) {
  for (int i0 = 0; i0 < w - 1; i0 += step) {
    const int n = std::min(step, w - 1 - i0), i1 = i0 + n;
    const float h00 = r0[i0], h10 = r0[i1], h01 = r1[i0], h11 = r1[i1], inv = 1.0f / float(n);
    const int split = std::min(int((1.0f - v) * float(n)), n - 1);  // the last sample in the NW triangle
    const float a_nw = h00 + v * (h01 - h00), b_nw = (h10 - h00) * inv;
    for (int t = 0; t <= split; ++t) out[i0 + t] = a_nw + b_nw * float(t);
    const float a_se = h01 + (1.0f - v) * (h10 - h11), b_se = (h11 - h01) * inv;
    for (int t = split + 1; t < n; ++t) out[i0 + t] = a_se + b_se * float(t);
  }
  out[w - 1] = r0[w - 1] + v * (r1[w - 1] - r0[w - 1]);  // the east edge of the last cell
}

namespace {

// max |a[i] − b[i]|, in independent lanes so that it vectorises.
float maxDifference(const float* a, const float* b, int n) {
  constexpr int kLanes = 8;
  float lane[kLanes] = {};
  int i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (int k = 0; k < kLanes; ++k) lane[k] = std::max(lane[k], std::abs(a[i + k] - b[i + k]));
  float worst = 0.0f;
  for (; i < n; ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  for (float x : lane) worst = std::max(worst, x);
  return worst;
}

}  // namespace

std::vector<float> cdlodLevelErrors(const Heightfield& field, int level_count) {
  const auto levels = std::size_t(std::max(level_count, 1));
  const int w = field.width(), h = field.height();
  const float* data = field.heights().data();
  auto row = [&](int j) {
    return data + std::size_t(j) * std::size_t(w);
  };
  // Rows outside, levels inside: each row is read once from memory for all levels. Bands of rows in parallel
  // (the maximum does not depend on the order, so the result does not depend on the thread count).
  auto band = [&](int j_begin, int j_end, std::vector<float>& error) {
    std::vector<float> surface(std::size_t(w), 0.0f);
    for (int j = j_begin; j < j_end; ++j)
      for (std::size_t l = 1; l < levels; ++l) {
        const int step = 1 << l;
        // Grid rows every `step` samples, the last cut at the border (never empty).
        const int j0 = std::min(j / step, (h - 2) / step) * step, j1 = std::min(j0 + step, h - 1);
        cdlodRowSurface(row(j0), row(j1), w, step, float(j - j0) / float(j1 - j0), surface.data());
        error[l] = std::max(error[l], maxDifference(row(j), surface.data(), w));
      }
  };
  const int threads =
      std::clamp(int(std::thread::hardware_concurrency()), 1, std::max(1, int(field.sampleCount() >> 20)));
  std::vector<std::vector<float>> partial(std::size_t(threads), std::vector<float>(levels, 0.0f));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(band, int(std::int64_t(h) * t / threads), int(std::int64_t(h) * (t + 1) / threads),
                      std::ref(partial[std::size_t(t)]));
  band(0, int(std::int64_t(h) / threads), partial[0]);
  for (std::thread& t : pool) t.join();
  std::vector<float> error(levels, 0.0f);
  for (const auto& p : partial)
    for (std::size_t l = 0; l < levels; ++l) error[l] = std::max(error[l], p[l]);
  return error;
}

}  // namespace krajina
