// Geo-MipMapping index patterns (de Boer 2000, crack fixing by adapting the finer block's edges): one pattern
// per block shape, level L and combination of coarser neighbours.
//
// Where the block divides into level-(L+1) cells, the pattern refines those cells (each split by its diagonal
// into two right triangles) by bisection: a half-cell splits at its hypotenuse midpoint (the cell centre),
// each half again at its leg midpoint — all of them give "union jack" level-L cells. On an edge next to a
// coarser block the level-L edge vertices are left out (the edge keeps every second vertex): the cells along
// it become the classic fans. Every triangle lies inside one level-(L+1) triangle, so at morph 1 the pattern
// is the coarser surface.
//
// Where it does not (the block's coarsest level; narrow blocks at the terrain's last column / row, which
// never morph there), level-L cells are split by their diagonals, and an edge next to a coarser block is
// fanned onto every second edge vertex: per coarse segment A–B with inner vertices I0, I1 (the middle), I2,
// the triangles (A, I1, B), (A, I0, I1), (B, I1, I2).
#include "geomipmap/patterns.h"

#include <bit>
#include <cassert>
#include <utility>

namespace krajina::geomip {
namespace {

class Writer {
 public:
  Writer(int stride, std::vector<std::uint32_t>& out) : stride_(stride), out_(out) {}

  // Counter-clockwise seen from +y: cross(p1 − p0, p2 − p0).y = Δz1·Δx2 − Δx1·Δz2 > 0.
  void tri(int i0, int j0, int i1, int j1, int i2, int j2) {
    const std::int64_t cy = std::int64_t(j1 - j0) * (i2 - i0) - std::int64_t(i1 - i0) * (j2 - j0);
    assert(cy != 0);
    if (cy < 0) std::swap(i1, i2), std::swap(j1, j2);
    out_.push_back(index(i0, j0));
    out_.push_back(index(i1, j1));
    out_.push_back(index(i2, j2));
  }

 private:
  std::uint32_t index(int i, int j) const {
    return std::uint32_t(j) * std::uint32_t(stride_) + std::uint32_t(i);
  }
  int stride_;
  std::vector<std::uint32_t>& out_;
};

}  // namespace

bool cellDiagonalIsMain(int cx, int cz, int nx, int nz) {
  if (nx >= 2 && nz >= 2) {
    const bool west = cx == 0, east = cx == nx - 1, north = cz == 0, south = cz == nz - 1;
    if ((west && north) || (east && south)) return true;
    if ((east && north) || (west && south)) return false;
  }
  return ((cx ^ cz) & 1) == 0;
}

Neighbours coarseNeighbours(int i, int j, int level, int quads_x, int quads_z) {
  const int p = 1 << level;
  const bool odd_i = (i >> level) & 1, odd_j = (j >> level) & 1;
  if (odd_i && odd_j) {
    const int q = 2 * p;
    if (cellDiagonalIsMain((i - p) / q, (j - p) / q, quads_x / q, quads_z / q))
      return {i - p, j - p, i + p, j + p};
    return {i + p, j - p, i - p, j + p};
  }
  if (odd_i) return {i - p, j, i + p, j};
  return {i, j - p, i, j + p};
}

namespace {

// Level L refining the level-(L+1) cells; the block divides into them.
void appendRefinedPattern(int qx, int qz, int level, unsigned coarser_edges, Writer& w) {
  const int p = 1 << level, q = 2 * p;
  const bool n_edge = coarser_edges & 1u, e_edge = coarser_edges & 2u, s_edge = coarser_edges & 4u,
             w_edge = coarser_edges & 8u;
  auto on_coarser_edge = [&](int i, int j) {
    return (n_edge && j == 0) || (s_edge && j == qz) || (w_edge && i == 0) || (e_edge && i == qx);
  };
  // Every level-L vertex but those of a coarser edge.
  auto kept = [&](int i, int j) {
    return !on_coarser_edge(i, j);
  };
  // Right triangle with the right angle at r and hypotenuse a–b, with its hypotenuse midpoint c.
  auto half = [&](int ri, int rj, int ai, int aj, int bi, int bj) {
    const int ci = (ai + bi) / 2, cj = (aj + bj) / 2;
    const int mai = (ri + ai) / 2, maj = (rj + aj) / 2, mbi = (ri + bi) / 2, mbj = (rj + bj) / 2;
    const bool ka = kept(mai, maj), kb = kept(mbi, mbj);
    if (kept(ci, cj)) {
      // Children (a, r, c) and (r, b, c), right-angled at c, bisected at the legs' midpoints.
      if (ka) {
        w.tri(ai, aj, mai, maj, ci, cj);
        w.tri(mai, maj, ri, rj, ci, cj);
      } else {
        w.tri(ai, aj, ri, rj, ci, cj);
      }
      if (kb) {
        w.tri(ri, rj, mbi, mbj, ci, cj);
        w.tri(mbi, mbj, bi, bj, ci, cj);
      } else {
        w.tri(ri, rj, bi, bj, ci, cj);
      }
    } else if (ka && kb) {
      w.tri(mai, maj, ri, rj, mbi, mbj);
      w.tri(ai, aj, mai, maj, mbi, mbj);
      w.tri(ai, aj, mbi, mbj, bi, bj);
    } else if (ka) {
      w.tri(ai, aj, mai, maj, bi, bj);
      w.tri(mai, maj, ri, rj, bi, bj);
    } else if (kb) {
      w.tri(ri, rj, mbi, mbj, ai, aj);
      w.tri(mbi, mbj, bi, bj, ai, aj);
    } else {
      w.tri(ri, rj, ai, aj, bi, bj);
    }
  };
  const int nx2 = qx / q, nz2 = qz / q;
  for (int cz = 0; cz < nz2; ++cz) {
    for (int cx = 0; cx < nx2; ++cx) {
      const int i0 = cx * q, j0 = cz * q, i1 = i0 + q, j1 = j0 + q;
      if (cellDiagonalIsMain(cx, cz, nx2, nz2)) {  // hypotenuse NW–SE, right angles NE and SW
        half(i1, j0, i0, j0, i1, j1);
        half(i0, j1, i0, j0, i1, j1);
      } else {  // hypotenuse NE–SW, right angles NW and SE
        half(i0, j0, i1, j0, i0, j1);
        half(i1, j1, i1, j0, i0, j1);
      }
    }
  }
}

}  // namespace

bool appendPattern(int quads_x, int quads_z, int level, unsigned coarser_edges, int stride,
                   std::vector<std::uint32_t>& out) {
  const int p = 1 << level;
  if (quads_x % p != 0 || quads_z % p != 0) return false;
  const int nx = quads_x / p, nz = quads_z / p;
  const bool n_edge = coarser_edges & 1u, e_edge = coarser_edges & 2u, s_edge = coarser_edges & 4u,
             w_edge = coarser_edges & 8u;
  if (quads_x % (2 * p) == 0 && quads_z % (2 * p) == 0) {
    Writer w(stride, out);
    appendRefinedPattern(quads_x, quads_z, level, coarser_edges, w);
    return true;
  }
  if ((n_edge || s_edge) && nx % 2 != 0) return false;
  if ((e_edge || w_edge) && nz % 2 != 0) return false;
  if (nz == 1 && n_edge && s_edge) return false;
  if (nx == 1 && w_edge && e_edge) return false;

  Writer w(stride, out);
  auto cell = [&](int cx, int cz) {
    const int i0 = cx * p, j0 = cz * p, i1 = i0 + p, j1 = j0 + p;
    if (cellDiagonalIsMain(cx, cz, nx, nz)) {
      w.tri(i0, j0, i1, j0, i1, j1);
      w.tri(i0, j0, i1, j1, i0, j1);
    } else {
      w.tri(i0, j0, i1, j0, i0, j1);
      w.tri(i1, j0, i1, j1, i0, j1);
    }
  };

  // An edge strip in (u, v) coordinates: u along the edge (0..len), v the depth from it (0 = on the edge).
  // `map` turns (u, v) into block-local (i, j); `inner` says whether the strip meets the perpendicular
  // strips at the block's corners (only the strip's half of a corner cell is its own) or spans the whole row.
  auto fans = [&](int len, bool inner, auto map) {
    for (int u0 = 0; u0 < len; u0 += 2 * p) {
      const auto [ai, aj] = map(u0, 0);
      const auto [bi, bj] = map(u0 + 2 * p, 0);
      const auto [mi, mj] = map(u0 + p, p);
      w.tri(ai, aj, mi, mj, bi, bj);
      if (!inner || u0 > 0) {
        const auto [ci, cj] = map(u0, p);
        w.tri(ai, aj, ci, cj, mi, mj);
      }
      if (!inner || u0 + 2 * p < len) {
        const auto [ci, cj] = map(u0 + 2 * p, p);
        w.tri(bi, bj, mi, mj, ci, cj);
      }
    }
  };

  if (nx >= 2 && nz >= 2) {
    for (int cz = 1; cz < nz - 1; ++cz)
      for (int cx = 1; cx < nx - 1; ++cx) cell(cx, cz);
    const int qx = quads_x, qz = quads_z;
    auto strip = [&](bool coarser, int len, int cells, auto map, auto cell_at) {
      if (coarser) {
        fans(len, true, map);
        return;
      }
      // The corner halves: (0,0)-(p,0)-(p,p) and (len−p,0)-(len,0)-(len−p,p) in (u, v).
      {
        const auto [a0, b0] = map(0, 0);
        const auto [a1, b1] = map(p, 0);
        const auto [a2, b2] = map(p, p);
        w.tri(a0, b0, a1, b1, a2, b2);
      }
      {
        const auto [a0, b0] = map(len - p, 0);
        const auto [a1, b1] = map(len, 0);
        const auto [a2, b2] = map(len - p, p);
        w.tri(a0, b0, a1, b1, a2, b2);
      }
      for (int c = 1; c < cells - 1; ++c) cell_at(c);
    };
    using IJ = std::pair<int, int>;
    strip(
        n_edge, qx, nx,
        [](int u, int v) {
          return IJ{u, v};
        },
        [&](int c) { cell(c, 0); });
    strip(
        s_edge, qx, nx,
        [qz](int u, int v) {
          return IJ{u, qz - v};
        },
        [&](int c) { cell(c, nz - 1); });
    strip(
        w_edge, qz, nz,
        [](int u, int v) {
          return IJ{v, u};
        },
        [&](int c) { cell(0, c); });
    strip(
        e_edge, qz, nz,
        [qx](int u, int v) {
          return IJ{qx - v, u};
        },
        [&](int c) { cell(nx - 1, c); });
    return true;
  }

  // One cell deep: a row (nz == 1) or a column (nx == 1) of cells, or of fans onto the coarser side.
  using IJ = std::pair<int, int>;
  if (nz == 1 && (n_edge || s_edge)) {
    if (n_edge)
      fans(quads_x, false, [](int u, int v) { return IJ{u, v}; });
    else
      fans(quads_x, false, [qz = quads_z](int u, int v) { return IJ{u, qz - v}; });
  } else if (nx == 1 && (w_edge || e_edge)) {
    if (w_edge)
      fans(quads_z, false, [](int u, int v) { return IJ{v, u}; });
    else
      fans(quads_z, false, [qx = quads_x](int u, int v) { return IJ{qx - v, u}; });
  } else {
    for (int cz = 0; cz < nz; ++cz)
      for (int cx = 0; cx < nx; ++cx) cell(cx, cz);
  }
  return true;
}

}  // namespace krajina::geomip
