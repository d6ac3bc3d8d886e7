// RUSTiC (rustic.h): the library's cluster shape is ROAM's own subdivision, the cluster errors are the max of
// the bounds below, and the contract of every LOD method (watertight, measured error ≤ τ) holds with
// clusters as leaves.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "krajina/core/lod_checks.h"
#include "krajina/core/rustic.h"
#include "krajina/core/views.h"
#include "lod_test_support.h"

namespace krajina {
namespace {

using testing::landscape;
using testing::randomCamera;
using testing::triangleSet;

LodConfig config(LodConfig::RoamMode mode, int cluster_depth = 6, int segments = 4) {
  LodConfig c;
  c.roamMode = mode;
  c.roamSegments = segments;
  c.rusticClusterDepth = cluster_depth;
  return c;
}

Heightfield bumpyField(int size) {
  Heightfield f(size, size, 4.0f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> noise(-2.0f, 2.0f);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) f.at(i, j) = 0.3f * float(i) + noise(rng);
  f.updateRange();
  return f;
}

TEST(RusticTest, ClusterShapesAreUniformBintreeSubtrees) {
  for (const int depth : {2, 4, 6, 8}) {
    const StaticMesh shape = rusticClusterShape(depth);
    const int side = 1 << (depth / 2);
    EXPECT_EQ(shape.indices.size(), 3u << depth) << depth;
    EXPECT_EQ(shape.positions.size(), std::size_t((side + 1) * (side + 2) / 2)) << depth;
    // Same orientation as the root (apex, end 0, end 1), area S²/2 in all.
    const double root = double(side) * double(side);  // cross of (S, 0) × (0, S) in (u, v)
    double area = 0.0;
    for (std::size_t k = 0; k < shape.indices.size(); k += 3) {
      const glm::vec3 a = shape.positions[shape.indices[k]], b = shape.positions[shape.indices[k + 1]],
                      c = shape.positions[shape.indices[k + 2]];
      const double cross = double(b.x - a.x) * double(c.z - a.z) - double(b.z - a.z) * double(c.x - a.x);
      ASSERT_GT(cross * root, 0.0) << depth;
      area += 0.5 * cross;
    }
    EXPECT_DOUBLE_EQ(area, 0.5 * root) << depth;
  }
}

// On a 17² map, RUSTiC with clusters of depth 8 is the two base triangles, each drawn as its whole subtree:
// the same triangles, vertex for vertex, as ROAM split everywhere.
TEST(RusticTest, AClusterDrawsWhatRoamDrawsFullySplit) {
  const Heightfield f = bumpyField(17);
  RoamLod roam, rustic(/*clusters=*/true);
  ASSERT_TRUE(roam.build(f, config(LodConfig::RoamMode::Rebuild, 8, 1)).ok());
  ASSERT_TRUE(rustic.build(f, config(LodConfig::RoamMode::Rebuild, 8, 1)).ok());
  for (int j = 0; j <= 16; ++j)
    for (int i = 0; i <= 16; ++i)
      if (roamDiamond(i, j, 4).valid) roam.forceSplit(i, j);
  TriangleMesh a, b;
  roam.writeMesh(a);
  rustic.writeMesh(b);
  EXPECT_EQ(a.indices.size(), 3u * 2u * 256u);
  EXPECT_EQ(triangleSet(a), triangleSet(b));
  EXPECT_EQ(rustic.splitDiamonds(), 0u);
}

// The largest |h − plane| over the samples of each drawn triangle, found by testing every sample of the map.
double bruteForceError(const Heightfield& f, const TriangleMesh& mesh) {
  double worst = 0.0;
  for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
    const glm::vec3 a = mesh.positions[mesh.indices[k]], b = mesh.positions[mesh.indices[k + 1]],
                    c = mesh.positions[mesh.indices[k + 2]];
    const double det = double(b.x - a.x) * (c.z - a.z) - double(b.z - a.z) * (c.x - a.x);
    for (int j = 0; j < f.height(); ++j)
      for (int i = 0; i < f.width(); ++i) {
        const double x = double(i) * f.spacing() - a.x, z = double(j) * f.spacing() - a.z;
        const double u = (x * (c.z - a.z) - z * (c.x - a.x)) / det,
                     v = ((b.x - a.x) * z - (b.z - a.z) * x) / det;
        if (u < -1e-9 || v < -1e-9 || u + v > 1 + 1e-9) continue;
        worst = std::max(worst, std::abs(f.at(i, j) - (a.y + u * (b.y - a.y) + v * (c.y - a.y))));
      }
  }
  return worst;
}

// E_c bounds the exact error of every cluster it stands for (checked against brute force), nests like ROAM's
// bounds, and is tighter than them.
TEST(RusticTest, ClusterErrorsBoundTheirClustersAndNest) {
  const Heightfield f = bumpyField(33);
  const int n = 5;
  const RoamErrorMap base = *buildRoamErrorMap(f);
  for (const int depth : {2, 4}) {
    RoamErrorMap raised = base;
    raiseToClusterErrors(raised, f, depth);
    const StaticMesh shape = rusticClusterShape(depth);
    int tighter = 0, diamonds = 0;
    double slack = 0.0;
    for (int j = 0; j <= 32; ++j)
      for (int i = 0; i <= 32; ++i) {
        const RoamDiamond d = roamDiamond(i, j, n);
        if (!d.valid) continue;
        const float e = raised.bound_m(i, j);
        for (int c = 0; c < d.children; ++c) EXPECT_GE(e, raised.bound_m(d.child[c].x, d.child[c].y));
        EXPECT_LE(raised.at(i, j).error, base.at(i, j).error);
        if (d.depth > 2 * n - depth) {
          EXPECT_EQ(e, 0.0f) << "below the clusters' reach";
          continue;
        }
        for (int a = 0; a < d.apexes; ++a) {
          TriangleMesh cluster;
          expandClusters(f, shape, 1 << (depth / 2), {{d.apex[a], d.end[0], d.end[1], 0}}, cluster);
          const double exact = bruteForceError(f, cluster);
          ASSERT_LE(exact, double(e) + 1e-4) << i << "," << j << " depth " << depth;
          slack = std::max(slack, double(e) - exact);
        }
        ++diamonds;
        tighter += raised.at(i, j).error < base.at(i, j).error;
      }
    EXPECT_GT(tighter, diamonds / 2) << depth;
    std::printf("clusters %d: %d of %d diamonds tighter than ROAM's bound, largest slack %.3f m\n", depth,
                tighter, diamonds, slack);
  }
}

TEST(RusticTest, RefusesClusterDepthsThatAreOddOrTooDeep) {
  const Heightfield f = bumpyField(17);
  for (const int depth : {0, 3, 12}) {
    RoamLod m(/*clusters=*/true);
    const Status s = m.build(f, config(LodConfig::RoamMode::Queues, depth, 1));
    ASSERT_FALSE(s.ok()) << depth;
    EXPECT_NE(s.error().message.find("--rustic-cluster"), std::string::npos) << s.error().message;
  }
  // 8 segments fix 6 of the 8 levels of a 17² map: clusters of 4 do not fit, of 2 do.
  RoamLod m(/*clusters=*/true);
  EXPECT_FALSE(m.build(f, config(LodConfig::RoamMode::Queues, 4, 8)).ok());
  EXPECT_TRUE(m.build(f, config(LodConfig::RoamMode::Queues, 2, 8)).ok());
  EXPECT_FALSE(m.build(bumpyField(18), config(LodConfig::RoamMode::Queues)).ok());
}

TEST(RusticTest, WatertightOverManyCamerasWithAndWithoutCullingInBothModes) {
  const Heightfield& f = landscape();
  for (const auto mode : {LodConfig::RoamMode::Queues, LodConfig::RoamMode::Rebuild}) {
    RoamLod m(/*clusters=*/true);
    ASSERT_TRUE(m.build(f, config(mode)).ok());
    EXPECT_GT(testing::expectWatertightOverRandomCameras(m, f), 50u * 200u);
  }
}

TEST(RusticTest, ScreenSpaceErrorWithinTau) {
  const Heightfield& f = landscape();
  const std::vector<Camera> cameras = testing::errorTestCameras(f);
  for (const int depth : {4, 6}) {
    RoamLod m(/*clusters=*/true);
    ASSERT_TRUE(m.build(f, config(LodConfig::RoamMode::Queues, depth)).ok());
    for (float tau : {1.0f, 2.0f, 4.0f}) {
      const double worst = testing::worstScreenErrorPx(m, f, cameras, tau);
      EXPECT_LE(worst, tau) << "tau " << tau << " clusters " << depth;
      EXPECT_GT(worst, 0.3 * tau) << "tau " << tau << " clusters " << depth;
    }
  }
}

// The queues and the rebuild reach the same clusters along the flight, and the tree they adapt is far
// smaller than ROAM's at the same τ (the point of RUSTiC).
TEST(RusticTest, QueuesAndRebuildAgreeOnATreeFarSmallerThanRoams) {
  const Heightfield& f = landscape();
  RoamLod queues(true), rebuild(true), roam;
  ASSERT_TRUE(queues.build(f, config(LodConfig::RoamMode::Queues)).ok());
  ASSERT_TRUE(rebuild.build(f, config(LodConfig::RoamMode::Rebuild)).ok());
  ASSERT_TRUE(roam.build(f, config(LodConfig::RoamMode::Queues)).ok());
  std::uint64_t changes = 0, rustic_split = 0, roam_split = 0;
  for (int frame = 0; frame < 120; ++frame) {
    const View view = View::fromCamera(flightCamera(f, frame, 3000), 640, 360);
    ASSERT_EQ(triangleSet(testing::drawnMesh(queues, view, 2.0f)),
              triangleSet(testing::drawnMesh(rebuild, view, 2.0f)))
        << frame;
    DrawList list;
    roam.select(view, 2.0f, list);
    if (frame > 0) changes += queues.lastChanges();
    rustic_split += queues.splitDiamonds(), roam_split += roam.splitDiamonds();
  }
  EXPECT_GT(changes, 0u);
  EXPECT_LT(rustic_split * 8, roam_split);
}

TEST(RusticTest, IsRegisteredAndDrawsClusters) {
  auto m = makeLodMethod("rustic");
  ASSERT_TRUE(m.ok());
  EXPECT_EQ((*m)->name(), "rustic");
  EXPECT_EQ((*m)->drawKind(), DrawKind::Clusters);
  const Heightfield& f = landscape();
  ASSERT_TRUE((*m)->build(f, {}).ok());
  EXPECT_EQ((*m)->drawParameter(), 4u);  // depth 4: a lattice of 4
  DrawList list;
  const View view = View::fromCamera(defaultCamera(f), 640, 360);
  (*m)->select(view, 2.0f, list);
  EXPECT_GT(list.clusters.size(), 10u);
  EXPECT_TRUE(list.indices.empty());
  EXPECT_EQ(list.triangles, list.clusters.size() * 16u);
  TriangleMesh mesh;
  (*m)->drawnTriangles(view, list, mesh);
  EXPECT_EQ(mesh.indices.size(), 3 * list.triangles);
}

}  // namespace
}  // namespace krajina
