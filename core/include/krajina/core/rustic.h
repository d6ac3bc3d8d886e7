// RUSTiC: R. Pomeranz, "ROAM Using Surface Triangle Clusters" (2000), the step between ROAM and ROAM 2.0's
// chunks. ROAM (roam.h) adapts a bintree down to single triangles; RUSTiC stops the bintree c levels short
// and draws each leaf triangle as a pre-built cluster of the 2^c bintree triangles below it, from a static
// index buffer. So the CPU adapts (splits, merges, culls, writes) a tree 2^c times smaller, and the GPU gets
// batches of 2^c triangles instead of a new index stream.
//
// ## The library of cluster shapes
// A cluster is the uniform subtree of depth c below a bintree triangle: c of ROAM's splits applied to every
// triangle, in the bintree's own order (so the diagonals alternate exactly as ROAM's do). In the triangle's
// lattice coordinates — apex (0, 0), hypotenuse ends (S, 0) and (0, S), S = 2^(c/2) — every vertex is
// integral, and the shape maps onto any bintree triangle of depth ≤ 2n − c, in any of its eight
// orientations, by sample = apex + (u·(end0 − apex) + v·(end1 − apex))/S: an integral heightmap sample.
// The library is this one shape per cluster depth (rusticClusterShape); Pomeranz's library also held
// adaptive shapes chosen per triangle in preprocessing, which this one does not (see the issue note).
//
// ## Why clusters meet without cracks
// c is even: a triangle's uniform depth-c subtree cuts each of its three edges into S equal parts. In a
// conforming bintree mesh two leaves share an edge either as the same edge of two triangles of one depth
// (leg–leg, hypotenuse–hypotenuse) or as the hypotenuse of one and a leg of its coarser neighbour (one level
// apart, the same length): both cut it into S equal parts, at the same samples. (An odd c would cut a
// hypotenuse into 2S and the coarser leg into S: T-junctions.)
//
// ## The error of a cluster and the τ guarantee
// A leaf triangle of diamond d (depth k) is drawn as flat triangles of depth k + c, each one of the two
// triangles of a descendant d′ of d, c levels down. X(d′) = the exact error of d′'s two triangles (the
// largest |h − plane| over their samples); E_c(d) = the max of X over d's descendants c levels down, raised
// to its children's E_c (so E_c is nested like ROAM's bounds; it is also at most ROAM's bound e(d), and
// mostly well below it: exact errors, not sums of hats). RUSTiC splits d when K·E_c(d)/dist(d) > τ, dist to
// d's cylinder, which contains every descendant: an unsplit leaf's cluster errs ≤ τ on screen. Because E_c
// nests, ROAM's rebuild, queues, force split, culling and triangle target carry over unchanged; E_c = 0 from
// depth 2n − c down, where the tree stops by itself. No geomorph: a split swaps one cluster for two.
//
// ## Memory per sample
// ROAM's 8 B error-map record (E_c replaces e in the bound), without ROAM's 4 B frame vertex table; the
// library is one shape (for c = 6: 36 vertices, 64 triangles). On the GPU: the height texture and one
// draw record per cluster.
#pragma once

#include "krajina/core/lod.h"
#include "krajina/core/roam.h"

namespace krajina {

// The cluster of depth c (even, ≥ 2): positions (u, 0, v) on the lattice 0..S, S = 2^(c/2), 2^c triangles
// in the bintree's order, counter-clockwise seen from +y when mapped as ClusterInstance says.
StaticMesh rusticClusterShape(int depth);

// In place: each diamond's bound becomes E_c, its cluster error: the max over its descendants `depth` levels
// down of their exact error (the largest |h − plane| over the samples of their two flat triangles), then
// raised to its children's E_c so that the bounds stay nested.
void raiseToClusterErrors(RoamErrorMap& map, const Heightfield& field, int depth);

// The clusters' triangles in world space, exactly as terrain_clusters.vert places them: heights are the
// samples' own.
void expandClusters(const Heightfield& field, const StaticMesh& shape, int lattice_side,
                    const std::vector<ClusterInstance>& clusters, TriangleMesh& out);

}  // namespace krajina
