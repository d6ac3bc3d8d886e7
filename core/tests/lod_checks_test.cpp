#include <gtest/gtest.h>

#include "krajina/core/lod_checks.h"

namespace krajina {
namespace {

// Two quads side by side as four triangles over a 3x2 grid of vertices.
TriangleMesh twoQuads(float s) {
  TriangleMesh m;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) m.positions.push_back({float(i) * s, 0.0f, float(j) * s});
  m.indices = {0, 3, 1, 1, 3, 4, 1, 4, 2, 2, 4, 5};
  return m;
}

TEST(LodChecksTest, AClosedGridIsWatertight) {
  const Heightfield f(3, 2, 1.0f);
  const WatertightReport r = checkWatertight(twoQuads(1.0f), f);
  EXPECT_TRUE(r.watertight());
  EXPECT_EQ(r.borderEdges, 6u);
  EXPECT_EQ(r.triangles, 4u);
}

TEST(LodChecksTest, AMissingTriangleIsAHoleOnlyInsideTheTerrain) {
  Heightfield f(5, 5, 1.0f);
  TriangleMesh m;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) m.positions.push_back({float(i), 0.0f, float(j)});
  for (std::uint32_t j = 0; j < 4; ++j)
    for (std::uint32_t i = 0; i < 4; ++i) {
      if (i == 1 && j == 1) continue;  // a hole inside
      const std::uint32_t a = j * 5 + i;
      m.indices.insert(m.indices.end(), {a, a + 5, a + 1, a + 1, a + 5, a + 6});
    }
  const WatertightReport r = checkWatertight(m, f);
  EXPECT_EQ(r.openEdges, 4u);
  EXPECT_FALSE(r.watertight());
}

TEST(LodChecksTest, FindsATJunction) {
  const Heightfield f(3, 3, 1.0f);
  // A coarse triangle whose edge x = 0 (z from 0 to 2) meets two finer triangles on the other side, which
  // share a vertex at (0, 0, 1) in the middle of that edge: a T-junction.
  TriangleMesh t;
  t.positions = {{0, 0, 0}, {0, 0, 2}, {2, 0, 0}, {-1, 0, 1}, {0, 0, 1}};
  t.indices = {0, 1, 2, 0, 3, 4, 4, 3, 1};
  EXPECT_EQ(checkWatertight(t, f, true).tJunctions, 1u);
  // Split the coarse triangle at the same vertex and the junction is gone.
  t.indices = {0, 4, 2, 4, 1, 2, 0, 3, 4, 4, 3, 1};
  EXPECT_EQ(checkWatertight(t, f, true).tJunctions, 0u);
}

TEST(LodChecksTest, ScreenErrorIsZeroForTheExactMeshAndGrowsWithAnOffset) {
  Heightfield f(9, 9, 10.0f);
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i) f.at(i, j) = float(i + j);
  f.updateRange();
  TriangleMesh m;
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i) m.positions.push_back({float(i) * 10.0f, f.at(i, j), float(j) * 10.0f});
  for (std::uint32_t j = 0; j < 8; ++j)
    for (std::uint32_t i = 0; i < 8; ++i) {
      const std::uint32_t a = j * 9 + i;
      m.indices.insert(m.indices.end(), {a, a + 9, a + 1, a + 1, a + 9, a + 10});
    }
  Camera cam;
  cam.position_m = {40.0, 60.0, 120.0};
  cam.pitch_deg = -35.0;
  const View view = View::fromCamera(cam, 320, 180);
  const ScreenErrorReport exact = measureScreenSpaceError(f, m, view);
  EXPECT_GT(exact.samples, 20u);
  EXPECT_LT(exact.maxErrorPx, 1e-3);
  for (auto& v : m.positions) v.y += 1.0f;
  const ScreenErrorReport lifted = measureScreenSpaceError(f, m, view);
  EXPECT_GT(lifted.maxErrorPx, 1.0);
}

}  // namespace
}  // namespace krajina
