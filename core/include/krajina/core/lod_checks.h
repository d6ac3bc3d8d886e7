// Checks on what a LOD method draws (its drawnTriangles), shared by the tests of every method and by
// `krajina bench lod`: watertightness (no holes, no T-junctions) and the measured screen-space error.
#pragma once

#include <cstdint>

#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"

namespace krajina {

struct WatertightReport {
  std::uint64_t triangles = 0;
  std::uint64_t degenerate = 0;        // zero-area triangles in x/z
  std::uint64_t borderEdges = 0;       // used once, on the outline of the drawn region
  std::uint64_t openEdges = 0;         // used once but not on the outline: a hole or a crack
  std::uint64_t nonManifoldEdges = 0;  // used by three or more triangles
  std::uint64_t tJunctions = 0;        // a vertex strictly inside another triangle's edge (in x/z)
  bool watertight() const { return openEdges == 0 && nonManifoldEdges == 0 && tJunctions == 0; }
};

// `mesh` is welded by position first. An edge used once is on the border when both its end points lie on the
// terrain's outline (x or z at 0 or at the extent) — with culling on, pass cull_outline_ok to accept edges
// used once anywhere (the drawn region then has an outline of its own), and only non-manifold edges and
// T-junctions count.
WatertightReport checkWatertight(TriangleMesh mesh, const Heightfield& field, bool cull_outline_ok = false);

struct ScreenErrorReport {
  double maxErrorPx = 0.0;  // largest projected vertical distance between the surface and the mesh
  double meanErrorPx = 0.0;
  std::uint64_t samples = 0;    // heightmap points in front of the camera and covered by the mesh
  std::uint64_t uncovered = 0;  // in front of the camera, inside the viewport, but not under any triangle
};

// For every `stride`-th heightmap sample inside the view: the true point (x, h, z) and the mesh point (x, h',
// z) are projected with the view; their vertical distance in pixels is the error. Points behind the near
// plane or outside the viewport are skipped.
ScreenErrorReport measureScreenSpaceError(const Heightfield& field, const TriangleMesh& mesh,
                                          const View& view, int stride = 1);

}  // namespace krajina
