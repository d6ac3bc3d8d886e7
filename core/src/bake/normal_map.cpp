// Normals from the mesh (thesis eq. 7–9) and the normal map from central differences (thesis §2.1.2,
// "Normálová mapa"). The normal map is one pass over the heights, rows split between threads; the inner loop
// has no branch, no allocation and no trigonometry, so the compiler vectorises it.
#include "krajina/core/normal_map.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <vector>

#include "bake/parallel_items.h"
#include "bake/vector_math.h"

namespace krajina {
namespace {

using bake::inverseSqrt;

// Gradients are already multiplied by the plasticity and divided by the difference's run (2s or s).
inline PackedNormal normalFromGradient(float gx, float gz) {
  const float inv = inverseSqrt(1.0f + gx * gx + gz * gz);
  return packNormal(-gx * inv, -gz * inv);
}

// One row: `north` and `south` are the rows used for ∂h/∂z (the row itself at the borders), kz their factor.
KRAJINA_VECTOR_CLONES void normalRow(const float* __restrict north, const float* __restrict row,
                                     const float* __restrict south, int width, float kx_central,
                                     float kx_border, float kz, PackedNormal* __restrict out) {
  out[0] = normalFromGradient((row[1] - row[0]) * kx_border, (south[0] - north[0]) * kz);
  for (int i = 1; i < width - 1; ++i)
    out[i] = normalFromGradient((row[i + 1] - row[i - 1]) * kx_central, (south[i] - north[i]) * kz);
  const int l = width - 1;
  out[l] = normalFromGradient((row[l] - row[l - 1]) * kx_border, (south[l] - north[l]) * kz);
}

}  // namespace

void computeNormalMap(const Heightfield& field, const NormalMapParams& params, std::span<PackedNormal> out) {
  assert(!field.empty());
  assert(out.size() == field.sampleCount());
  assert(std::isfinite(params.plasticity) && params.plasticity > 0.0f);
  const int w = field.width();
  const int h = field.height();
  const float* heights = field.heights().data();
  const float central = params.plasticity / (2.0f * field.spacing());
  const float border = params.plasticity / field.spacing();
  // Chunks of rows, several per thread so a thread slowed by another process does not hold everyone up.
  const int threads = bake::resolveThreads(params.threads, field.sampleCount());
  const int chunk_rows = std::max(8, h / (8 * threads));
  const int chunks = (h + chunk_rows - 1) / chunk_rows;
  bake::parallelItems(chunks, threads, [&](int c) {
    const int j_end = std::min(h, (c + 1) * chunk_rows);
    for (int j = c * chunk_rows; j < j_end; ++j) {
      const float* row = heights + std::size_t(j) * std::size_t(w);
      const bool top = j == 0, bottom = j == h - 1;
      const float* north = top ? row : row - w;
      const float* south = bottom ? row : row + w;
      normalRow(north, row, south, w, central, border, top || bottom ? border : central,
                out.data() + std::size_t(j) * std::size_t(w));
    }
  });
}

void computeMeshNormals(const StaticMesh& mesh, std::span<glm::vec3> out, int threads_requested) {
  assert(out.size() == mesh.positions.size());
  assert(mesh.indices.size() % 3 == 0);
  const std::size_t vertices = mesh.positions.size();
  const std::size_t triangles = mesh.indices.size() / 3;
  const int threads =
      int(std::min<std::size_t>(std::size_t(bake::resolveThreads(threads_requested, mesh.positions.size())),
                                std::max<std::size_t>(1, triangles / 65536)));
  // Thread 0 accumulates into `out`, the others into their own slice of `scratch`; summed afterwards.
  // Splitting by triangle keeps every thread's reads sequential; splitting by vertex would make each read all
  // indices.
  std::vector<glm::vec3> scratch(std::size_t(threads - 1) * vertices);
  const glm::vec3* p = mesh.positions.data();
  const std::uint32_t* idx = mesh.indices.data();
  bake::parallelItems(threads, threads, [&](int t) {
    glm::vec3* acc = t == 0 ? out.data() : scratch.data() + std::size_t(t - 1) * vertices;
    std::fill(acc, acc + vertices, glm::vec3(0.0f));
    const std::size_t begin = triangles * std::size_t(t) / std::size_t(threads);
    const std::size_t end = triangles * std::size_t(t + 1) / std::size_t(threads);
    for (std::size_t k = begin; k < end; ++k) {
      const std::uint32_t a = idx[3 * k], b = idx[3 * k + 1], c = idx[3 * k + 2];
      assert(a < vertices && b < vertices && c < vertices);
      const glm::vec3 u = p[b] - p[a];  // eq. 7
      const glm::vec3 v = p[c] - p[a];
      const glm::vec3 n{u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};  // eq. 8
      acc[a] += n;
      acc[b] += n;
      acc[c] += n;
    }
  });
  const int chunks = int(std::min<std::size_t>(64, std::max<std::size_t>(1, vertices / 4096)));
  bake::parallelItems(chunks, threads, [&](int c) {
    const std::size_t begin = vertices * std::size_t(c) / std::size_t(chunks);
    const std::size_t end = vertices * std::size_t(c + 1) / std::size_t(chunks);
    for (std::size_t v = begin; v < end; ++v) {
      glm::vec3 n = out[v];
      for (int t = 1; t < threads; ++t) n += scratch[std::size_t(t - 1) * vertices + v];
      const float len2 = n.x * n.x + n.y * n.y + n.z * n.z;
      out[v] = len2 > 0.0f ? n * (1.0f / std::sqrt(len2)) : glm::vec3(0.0f, 1.0f, 0.0f);  // eq. 9
    }
  });
}

}  // namespace krajina
