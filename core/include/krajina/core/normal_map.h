// Terrain normals, both ways of the thesis (§2.1.2, SPEC §1.3):
//   computeMeshNormals  from a built mesh: face normals by cross product (eq. 7–8), summed per vertex and
//                       normalised (eq. 9);
//   computeNormalMap    straight from the heightmap: central differences along rows and columns (one-sided at
//   the
//                       borders), the vertical component scaled by the thesis's "plasticity" factor.
//
// Memory: a normal map is 4 bytes per texel (PackedNormal): 4.2 MB at 1025², 67 MB at 4097². Mesh normals are
// 12 bytes per vertex (glm::vec3), the size of the positions.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"

namespace krajina {

// One normal-map texel: the unit normal's x in the low 16 bits and z in the high 16 bits, each as snorm16
// (v / 32767, error ≤ 1.6e-5). y is implied, y = sqrt(1 − x² − z²) ≥ 0: a heightfield's normal always points
// up. On the GPU this is an RG16_SNORM texel.
using PackedNormal = std::uint32_t;

inline PackedNormal packNormal(float x, float z) {
  // Round half away from zero; |x|, |z| <= 1 for a unit vector, so the ints stay within ±32767.
  const int ix = int(x * 32767.0f + (x >= 0.0f ? 0.5f : -0.5f));
  const int iz = int(z * 32767.0f + (z >= 0.0f ? 0.5f : -0.5f));
  return std::uint32_t(std::uint16_t(std::int16_t(ix))) |
         (std::uint32_t(std::uint16_t(std::int16_t(iz))) << 16);
}
inline PackedNormal packNormal(const glm::vec3& unit_normal) {
  return packNormal(unit_normal.x, unit_normal.z);
}

inline glm::vec3 unpackNormal(PackedNormal p) {
  const float x = float(std::int16_t(std::uint16_t(p & 0xFFFFu))) * (1.0f / 32767.0f);
  const float z = float(std::int16_t(std::uint16_t(p >> 16))) * (1.0f / 32767.0f);
  const float yy = 1.0f - x * x - z * z;
  return {x, yy > 0.0f ? std::sqrt(yy) : 0.0f, z};
}

struct NormalMapParams {
  // The unnormalised normal is (−p·∂h/∂x, 1, −p·∂h/∂z): the vertical component is scaled by 1/p against the
  // horizontal ones (thesis: "upravit vychýlení po ose Y ... plasticitu modelu"). p = 1 gives the true
  // surface normal; p > 1 exaggerates the relief, p < 1 flattens it. Must be finite and > 0.
  float plasticity = 1.0f;
  int threads = 0;  // 0: std::thread::hardware_concurrency()
};

// Writes the normal of every heightfield sample, row-major like the heights (row j = z, column i = x).
// Interior samples use central differences (h[i+1] − h[i−1]) / 2s, border samples one-sided ones (h[1] −
// h[0]) / s. Preconditions: !field.empty(); out.size() == field.sampleCount(); params.plasticity finite and >
// 0.
void computeNormalMap(const Heightfield& field, const NormalMapParams& params, std::span<PackedNormal> out);

// Per-vertex normals of `mesh`: for each triangle (A, B, C) the face normal (B − A) × (C − A) (eq. 7–8; its
// length is twice the area, so larger faces weigh more), summed into its three vertices, then normalised (eq.
// 9). With counter-clockwise triangles seen from above (StaticMesh's winding) the normals point up. A vertex
// used by no triangle, or only by degenerate ones, gets (0, 1, 0). Preconditions: out.size() ==
// mesh.positions.size(); mesh.indices.size() % 3 == 0; every index < positions.size(). Allocates (threads −
// 1) · 12 bytes per vertex of scratch (one accumulator per extra thread).
void computeMeshNormals(const StaticMesh& mesh, std::span<glm::vec3> out, int threads = 0);

}  // namespace krajina
