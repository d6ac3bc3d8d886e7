// Normal map and mesh normals against analytic normals (planes, paraboloids) and against each other.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include <glm/geometric.hpp>

#include "krajina/core/lod.h"
#include "krajina/core/normal_map.h"

namespace krajina {
namespace {

// Quantisation of PackedNormal (1/32767 per component, y reconstructed) plus float rounding.
constexpr float kPackTolerance = 1e-4f;

Heightfield makeField(int w, int h, float spacing, const std::function<float(float, float)>& height_at_xz) {
  std::vector<float> heights(std::size_t(w) * std::size_t(h));
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      heights[std::size_t(j) * std::size_t(w) + std::size_t(i)] =
          height_at_xz(float(i) * spacing, float(j) * spacing);
  Heightfield f(w, h, spacing, std::move(heights));
  f.updateRange();
  return f;
}

std::vector<PackedNormal> normalMap(const Heightfield& f, float plasticity = 1.0f, int threads = 0) {
  std::vector<PackedNormal> out(f.sampleCount());
  NormalMapParams p;
  p.plasticity = plasticity;
  p.threads = threads;
  computeNormalMap(f, p, out);
  return out;
}

void expectNear(const glm::vec3& got, const glm::vec3& want, float tolerance, int i, int j) {
  EXPECT_NEAR(got.x, want.x, tolerance) << "at (" << i << ", " << j << ")";
  EXPECT_NEAR(got.y, want.y, tolerance) << "at (" << i << ", " << j << ")";
  EXPECT_NEAR(got.z, want.z, tolerance) << "at (" << i << ", " << j << ")";
}

TEST(BakeNormalsTest, PackRoundTripsUnitVectors) {
  for (const glm::vec3 n : {glm::vec3(0, 1, 0), glm::normalize(glm::vec3(1, 1, 0)),
                            glm::normalize(glm::vec3(-3, 1, 2)), glm::normalize(glm::vec3(0.2f, 1, -0.7f))}) {
    const glm::vec3 back = unpackNormal(packNormal(n));
    expectNear(back, n, kPackTolerance, 0, 0);
  }
}

TEST(BakeNormalsTest, PlaneIsExactEverywhereIncludingBorders) {
  // h = 0.3 x − 0.8 z + 50: the normal is (−0.3, 1, 0.8) normalised; central and one-sided differences are
  // both exact on a plane, so the borders must match too.
  const Heightfield f = makeField(37, 23, 2.5f, [](float x, float z) { return 0.3f * x - 0.8f * z + 50.0f; });
  const std::vector<PackedNormal> n = normalMap(f);
  const glm::vec3 want = glm::normalize(glm::vec3(-0.3f, 1.0f, 0.8f));
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i)
      expectNear(unpackNormal(n[std::size_t(j) * 37 + std::size_t(i)]), want, kPackTolerance, i, j);
}

TEST(BakeNormalsTest, PlasticityScalesTheSlope) {
  const Heightfield f = makeField(16, 16, 1.0f, [](float x, float z) { return 0.5f * x + 0.25f * z; });
  for (const float p : {0.5f, 1.0f, 3.0f}) {
    const std::vector<PackedNormal> n = normalMap(f, p);
    const glm::vec3 want = glm::normalize(glm::vec3(-0.5f * p, 1.0f, -0.25f * p));
    expectNear(unpackNormal(n[5 * 16 + 7]), want, kPackTolerance, 7, 5);
  }
}

TEST(BakeNormalsTest, ParaboloidMatchesAnalyticNormalsInsideAndBoundedAtBorders) {
  // h = k ((x − cx)² + (z − cz)²): central differences of a quadratic are exact, so interior texels match the
  // analytic normal (−2k(x − cx), 1, −2k(z − cz)); one-sided border differences are off by k·s in the slope.
  const float k = 0.004f, s = 3.0f, cx = 40.0f * s, cz = 25.0f * s;
  const int w = 81, h = 61;
  const Heightfield f =
      makeField(w, h, s, [&](float x, float z) { return k * ((x - cx) * (x - cx) + (z - cz) * (z - cz)); });
  const std::vector<PackedNormal> n = normalMap(f, 1.0f, 2);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const float x = float(i) * s, z = float(j) * s;
      const glm::vec3 want = glm::normalize(glm::vec3(-2 * k * (x - cx), 1.0f, -2 * k * (z - cz)));
      const bool border = i == 0 || j == 0 || i == w - 1 || j == h - 1;
      expectNear(unpackNormal(n[std::size_t(j) * w + std::size_t(i)]), want,
                 border ? 2 * k * s : kPackTolerance, i, j);
    }
}

TEST(BakeNormalsTest, SameResultForAnyThreadCount) {
  const Heightfield f =
      makeField(129, 77, 10.0f, [](float x, float z) { return 80 * std::sin(x / 97) * std::cos(z / 61); });
  EXPECT_EQ(normalMap(f, 1.5f, 1), normalMap(f, 1.5f, 2));
  EXPECT_EQ(normalMap(f, 1.5f, 1), normalMap(f, 1.5f, 7));
}

TEST(BakeNormalsTest, MeshNormalsOfAFlatGridPointUp) {
  const Heightfield f = makeField(9, 7, 1.0f, [](float, float) { return 3.0f; });
  auto method = makeLodMethod("reference");
  ASSERT_TRUE(method.ok());
  ASSERT_TRUE((*method)->build(f, LodConfig{}).ok());
  const StaticMesh& mesh = *(*method)->staticMesh();
  std::vector<glm::vec3> normals(mesh.positions.size());
  computeMeshNormals(mesh, normals);
  for (const glm::vec3& v : normals) expectNear(v, glm::vec3(0, 1, 0), 1e-6f, 0, 0);
}

TEST(BakeNormalsTest, MeshNormalsMatchTheNormalMapOnASmoothSurface) {
  // A smooth surface (wavelengths of tens of samples): face normals summed per vertex and central differences
  // agree to second order in the spacing; 0.5° is a few times the difference this surface gives.
  const Heightfield f = makeField(97, 65, 5.0f, [](float x, float z) {
    return 60.0f * std::sin(x / 70.0f) * std::cos(z / 45.0f) + 0.05f * x;
  });
  auto method = makeLodMethod("reference");
  ASSERT_TRUE(method.ok());
  ASSERT_TRUE((*method)->build(f, LodConfig{}).ok());
  const StaticMesh& mesh = *(*method)->staticMesh();
  ASSERT_EQ(mesh.positions.size(), f.sampleCount());  // vertex j·w + i is sample (i, j)
  std::vector<glm::vec3> mesh_normals(mesh.positions.size());
  computeMeshNormals(mesh, mesh_normals, 2);
  const std::vector<PackedNormal> map = normalMap(f);
  const float cos_tolerance = std::cos(0.5f * 3.14159265f / 180.0f);
  double worst = 1.0;
  for (int j = 1; j < f.height() - 1; ++j)
    for (int i = 1; i < f.width() - 1; ++i) {
      const std::size_t v = std::size_t(j) * std::size_t(f.width()) + std::size_t(i);
      EXPECT_NEAR(glm::length(mesh_normals[v]), 1.0f, 1e-5f);
      const float c = glm::dot(mesh_normals[v], unpackNormal(map[v]));
      worst = std::min(worst, double(c));
      EXPECT_GT(c, cos_tolerance) << "at (" << i << ", " << j << ")";
    }
  EXPECT_LT(worst, 1.0);  // not trivially equal: the two methods do differ a little
}

TEST(BakeNormalsTest, MeshNormalsWeighFacesAndHandleUnusedVertices) {
  // Two triangles sharing vertex 0: a large one in the xz plane (facing +y, area 8) and a small vertical one
  // (facing +x, area 0.5). Their sum at vertex 0 leans mostly up. Vertex 4 is used by no triangle.
  StaticMesh mesh;
  mesh.positions = {{0, 0, 0}, {4, 0, 0}, {0, 0, -4}, {0, 1, 0}, {9, 9, 9}, {0, 0, 1}};
  mesh.indices = {0, 1, 2, 0, 3, 5};
  std::vector<glm::vec3> n(mesh.positions.size());
  computeMeshNormals(mesh, n, 1);
  // (1)×(2): (4,0,0)×(0,0,−4) = (0, 16, 0); (3)−(0) × (5)−(0) = (0,1,0)×(0,0,1) = (1, 0, 0).
  expectNear(n[0], glm::normalize(glm::vec3(1, 16, 0)), 1e-6f, 0, 0);
  expectNear(n[1], glm::vec3(0, 1, 0), 1e-6f, 1, 0);
  expectNear(n[3], glm::vec3(1, 0, 0), 1e-6f, 3, 0);
  expectNear(n[4], glm::vec3(0, 1, 0), 1e-6f, 4, 0);
}

}  // namespace
}  // namespace krajina
