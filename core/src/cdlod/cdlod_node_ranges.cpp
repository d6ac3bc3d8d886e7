// CDLOD's per-node error bounds and morph ranges (krajina/core/cdlod.h, "Per-node error bounds and ranges"):
// ε per node from one pass over the samples per level, the per-node height steps of the next level's grid,
// and the ranges R = a·λ + b built from the finest level up so that every selection is crack-free.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <thread>

#include "cdlod_surface.h"
#include "krajina/core/cdlod.h"

namespace krajina {
namespace {

constexpr float kMorphEndOfRange = 0.99f;  // morph end / R: float slack so boundary vertices reach k = 1
constexpr float kDiagonalMargin = 1.01f;   // on D_L in the nesting bound
constexpr float kMorphSnap = 0.995f;       // k snaps to 1 from here (cdlod_lod.cpp uses the same)
constexpr float kFoldMargin = 1.1f;        // on the fold bound (cdlod.h, "(folds)"), for nodes the edge cuts

// The samples of node (x, z) at level L along one axis: [index·Q, min((index+1)·Q, samples − 1)].
struct Span {
  int lo, hi;
};
Span nodeSpan(int index, int quads, int samples) {
  return {index * quads, std::min((index + 1) * quads, samples - 1)};
}

// v(n) >= v(m)/kappa for the nodes n the terrain's edge cuts (`cut`) and their 8 neighbours m, the smallest
// such values at or above the input. The cut nodes are the last column and row of the level (an L), so two
// raster passes are exact.
void pullFromNeighbours(std::vector<float>& v, const std::vector<bool>& cut, int nx, int nz, float kappa) {
  const float inv = 1.0f / kappa;
  auto at = [&](int x, int z) -> float& {
    return v[std::size_t(z) * std::size_t(nx) + std::size_t(x)];
  };
  auto pull = [&](int x, int z) {
    if (!cut[std::size_t(z) * std::size_t(nx) + std::size_t(x)]) return;
    for (int mz = std::max(z - 1, 0); mz <= std::min(z + 1, nz - 1); ++mz)
      for (int mx = std::max(x - 1, 0); mx <= std::min(x + 1, nx - 1); ++mx)
        at(x, z) = std::max(at(x, z), at(mx, mz) * inv);
  };
  for (int z = 0; z < nz; ++z)
    for (int x = 0; x < nx; ++x) pull(x, z);
  for (int z = nz - 1; z >= 0; --z)
    for (int x = nx - 1; x >= 0; --x) pull(x, z);
}

}  // namespace

std::vector<std::vector<float>> cdlodNodeErrors(const Heightfield& field, const CdlodQuadtree& tree) {
  const int w = field.width(), h = field.height(), levels = tree.levelCount();
  const float* data = field.heights().data();
  auto row = [&](int j) {
    return data + std::size_t(j) * std::size_t(w);
  };
  auto zeros = [&] {
    std::vector<std::vector<float>> e(static_cast<std::size_t>(levels));
    for (int l = 0; l < levels; ++l)
      e[std::size_t(l)].assign(std::size_t(tree.nodesX(l)) * std::size_t(tree.nodesZ(l)), 0.0f);
    return e;
  };
  // Rows outside, levels inside: each row is read once from memory for all levels. Bands of rows in parallel
  // (the maximum does not depend on the order, so the result does not depend on the thread count).
  auto band = [&](int j_begin, int j_end, std::vector<std::vector<float>>& error) {
    std::vector<float> surface(std::size_t(w), 0.0f), diff(std::size_t(w), 0.0f);
    for (int j = j_begin; j < j_end; ++j)
      for (int l = 0; l < levels; ++l) {
        const int step = 2 << l;  // the level-(L+1) grid
        const int j0 = std::min(j / step, (h - 2) / step) * step, j1 = std::min(j0 + step, h - 1);
        cdlodRowSurface(row(j0), row(j1), w, step, float(j - j0) / float(j1 - j0), surface.data());
        const float* r = row(j);
        for (int i = 0; i < w; ++i) diff[std::size_t(i)] = std::abs(r[i] - surface[std::size_t(i)]);
        const int q = tree.nodeQuads(l), nx = tree.nodesX(l), nz = tree.nodesZ(l);
        const int zq = j / q, z_a = std::min(zq, nz - 1);
        const int z_b = j % q == 0 && zq > 0 ? std::min(zq - 1, nz - 1) : z_a;
        std::vector<float>& e = error[std::size_t(l)];
        for (int x = 0; x < nx; ++x) {
          const Span s = nodeSpan(x, q, w);
          const float m = *std::max_element(diff.begin() + s.lo, diff.begin() + s.hi + 1);
          for (const int z : {z_a, z_b}) {
            float& slot = e[std::size_t(z) * std::size_t(nx) + std::size_t(x)];
            slot = std::max(slot, m);
          }
        }
      }
  };
  const int threads =
      std::clamp(int(std::thread::hardware_concurrency()), 1, std::max(1, int(field.sampleCount() >> 20)));
  std::vector<std::vector<std::vector<float>>> partial(std::size_t(threads), zeros());
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(band, int(std::int64_t(h) * t / threads), int(std::int64_t(h) * (t + 1) / threads),
                      std::ref(partial[std::size_t(t)]));
  band(0, int(std::int64_t(h) / threads), partial[0]);
  for (std::thread& t : pool) t.join();
  std::vector<std::vector<float>> error = std::move(partial[0]);
  for (std::size_t t = 1; t < partial.size(); ++t)
    for (std::size_t l = 0; l < error.size(); ++l)
      for (std::size_t k = 0; k < error[l].size(); ++k) error[l][k] = std::max(error[l][k], partial[t][l][k]);
  return error;
}

void CdlodNodeRanges::build(const Heightfield& field, const CdlodQuadtree& tree, float morph_fraction) {
  assert(tree.levelCount() >= 1);
  f_ = morph_fraction;
  const int levels = tree.levelCount(), n = tree.leafQuads();
  const int w = field.width(), h = field.height();
  const std::vector<std::vector<float>> error = cdlodNodeErrors(field, tree);
  levels_.assign(std::size_t(levels), Level{});
  diagonal_m_.assign(std::size_t(levels), 0.0f);
  for (int l = 0; l < levels; ++l) {
    const double side = double(tree.nodeQuads(l)) * field.spacing(), dh = tree.maxHeightRange(l);
    diagonal_m_[std::size_t(l)] = float(std::sqrt(2.0 * side * side + dh * dh));
  }

  for (int l = 0; l < levels; ++l) {
    Level& level = levels_[std::size_t(l)];
    level.nx = tree.nodesX(l), level.nz = tree.nodesZ(l);
    level.nodes.assign(std::size_t(level.nx) * std::size_t(level.nz), Node{});
    const int q = tree.nodeQuads(l), step = 2 << l;
    const float sigma = morphStartFraction(l), band = kMorphEndOfRange - sigma;
    const float quad_m = std::ldexp(field.spacing(), l);
    std::vector<float> a(level.nodes.size()), b(level.nodes.size(), 0.0f);
    std::vector<bool> cut(level.nodes.size(), false);  // the node reaches beyond the terrain's edge
    for (int z = 0; z < level.nz; ++z)
      for (int x = 0; x < level.nx; ++x) {
        const std::size_t k = std::size_t(z) * std::size_t(level.nx) + std::size_t(x);
        float e = error[std::size_t(l)][k];
        if (l > 0) {  // nested: at least the children's bounds
          const Level& child = levels_[std::size_t(l - 1)];
          for (int cz = 2 * z; cz <= std::min(2 * z + 1, child.nz - 1); ++cz)
            for (int cx = 2 * x; cx <= std::min(2 * x + 1, child.nx - 1); ++cx)
              e = std::max(e, child.nodes[std::size_t(cz) * std::size_t(child.nx) + std::size_t(cx)].error_m);
        }
        level.nodes[k].error_m = e;
        a[k] = e / kMorphEndOfRange;
        // Folds (cdlod.h, "(folds)"): only where the terrain's edge cuts the node; a block centre's lead
        // keeps every other block open.
        cut[k] = (x + 1) * q > w - 1 || (z + 1) * q > h - 1;
        b[k] = quad_m / band;  // (band) the morph band spans at least one quad of the level
        if (cut[k]) {
          // g(n): the largest height step between neighbouring level-(L+1) vertices over the node (a vertex
          // every `step` samples from the node's corner, and on its last sample).
          const Span sx = nodeSpan(x, q, w), sz = nodeSpan(z, q, h);
          auto next = [step](int v, int hi) {
            return v == hi ? hi + 1 : std::min(v + step, hi);
          };
          float rise = 0.0f;
          for (int j = sz.lo; j <= sz.hi; j = next(j, sz.hi))
            for (int i = sx.lo; i <= sx.hi; i = next(i, sx.hi)) {
              const float here = field.at(i, j);
              if (i < sx.hi) rise = std::max(rise, std::abs(field.at(next(i, sx.hi), j) - here));
              if (j < sz.hi) rise = std::max(rise, std::abs(field.at(i, next(j, sz.hi)) - here));
            }
          b[k] = std::max(b[k],
                          kFoldMargin / (kMorphSnap - 0.5f * sigma) * std::hypot(2.0f * quad_m, rise) / band);
        }
        if (l > 0) {  // nesting: over the level-(L−1) nodes that share a stretch of edge with this one
          const Level& child = levels_[std::size_t(l - 1)];
          const double child_side = double(tree.nodeQuads(l - 1)) * field.spacing();
          float a_hat = 0.0f, b_reach = 0.0f;
          for (int cz = std::max(2 * z - 1, 0); cz <= std::min(2 * z + 2, child.nz - 1); ++cz)
            for (int cx = std::max(2 * x - 1, 0); cx <= std::min(2 * x + 2, child.nx - 1); ++cx) {
              const bool inside_x = cx >> 1 == x, inside_z = cz >> 1 == z;
              if (!inside_x && !inside_z) continue;  // touches the node at a corner only (cdlod.h)
              const Node& c = child.nodes[std::size_t(cz) * std::size_t(child.nx) + std::size_t(cx)];
              // The child's own box diagonal (its height range, not the level's largest).
              const double dh = double(tree.maxHeight(l - 1, cx, cz)) - tree.minHeight(l - 1, cx, cz);
              const auto diagonal = float(std::sqrt(2.0 * child_side * child_side + dh * dh));
              a_hat = std::max(a_hat, c.aHat);
              b_reach = std::max(b_reach, c.bHat + kDiagonalMargin * diagonal);
            }
          a[k] = std::max(a[k], a_hat / sigma);
          b[k] = std::max(b[k], b_reach / sigma);
        }
      }
    const float kappa = 1.0f + 0.25f * band * float(n);
    pullFromNeighbours(a, cut, level.nx, level.nz, kappa);
    pullFromNeighbours(b, cut, level.nx, level.nz, kappa);
    for (int z = 0; z < level.nz; ++z)
      for (int x = 0; x < level.nx; ++x) {
        Node& node = level.nodes[std::size_t(z) * std::size_t(level.nx) + std::size_t(x)];
        node.a = a[std::size_t(z) * std::size_t(level.nx) + std::size_t(x)];
        node.b = b[std::size_t(z) * std::size_t(level.nx) + std::size_t(x)];
        for (int mz = std::max(z - 1, 0); mz <= std::min(z + 1, level.nz - 1); ++mz)
          for (int mx = std::max(x - 1, 0); mx <= std::min(x + 1, level.nx - 1); ++mx) {
            const std::size_t m = std::size_t(mz) * std::size_t(level.nx) + std::size_t(mx);
            node.aHat = std::max(node.aHat, a[m]), node.bHat = std::max(node.bHat, b[m]);
          }
      }
  }
}

std::size_t CdlodNodeRanges::bytes() const {
  std::size_t nodes = 0;
  for (const Level& l : levels_) nodes += l.nodes.size();
  return nodes * sizeof(Node) + diagonal_m_.size() * sizeof(float);
}

}  // namespace krajina
