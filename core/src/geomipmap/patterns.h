// Private: Geo-MipMapping's cell diagonals, coarse neighbours and index patterns (see
// krajina/core/geomipmap.h).
#pragma once

#include <cstdint>
#include <vector>

namespace krajina::geomip {

// Whether level cell (cx, cz) of a block nx × nz cells wide is split NW–SE (else NE–SW): "union jack", each
// cell's diagonal pointing at the centre of its parent cell, except the four corner cells of a block at least
// 2 × 2 cells large, which point at the block's inner corner. For even nx, nz both rules agree.
bool cellDiagonalIsMain(int cx, int cz, int nx, int nz);

struct Neighbours {
  int i1, j1, i2, j2;
};
// The two vertices that block-local sample (i, j), a vertex of `level` dropped at level + 1, lies between at
// level + 1: the ends of the coarse cell edge it halves, or of the coarse cell's diagonal for a cell centre.
// The block is quads_x × quads_z, both multiples of 2^(level+1) when (i, j) is a cell centre.
Neighbours coarseNeighbours(int i, int j, int level, int quads_x, int quads_z);

// Appends the triangles (counter-clockwise seen from +y) of a block quads_x × quads_z at `level` whose edges
// in `coarser_edges` (bit k: 0 N, 1 E, 2 S, 3 W) meet a block one level coarser; indices are j·stride + i of
// block-local sample (i, j). Returns false (appending nothing) for a combination that cannot occur: a level
// whose step does not divide the block, or a stitched edge whose length the coarser step does not divide.
bool appendPattern(int quads_x, int quads_z, int level, unsigned coarser_edges, int stride,
                   std::vector<std::uint32_t>& out);

}  // namespace krajina::geomip
