#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "krajina/core/lod.h"
#include "krajina/core/lod_checks.h"
#include "krajina/core/views.h"

namespace krajina {
namespace {

Heightfield bumpy(int n) {
  Heightfield f(n, n, 2.0f);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) f.at(i, j) = float((i * 7 + j * 13) % 11);
  f.updateRange();
  return f;
}

TEST(ReferenceLodTest, EverySampleIsAVertexAndEveryQuadTwoTriangles) {
  const Heightfield f = bumpy(70);  // not a multiple of the tile size
  auto m = makeLodMethod("reference");
  ASSERT_TRUE(m.ok());
  LodConfig cfg;
  cfg.tileQuads = 16;
  ASSERT_TRUE((*m)->build(f, cfg).ok());
  const StaticMesh* mesh = (*m)->staticMesh();
  ASSERT_NE(mesh, nullptr);
  EXPECT_EQ(mesh->positions.size(), 70u * 70u);
  EXPECT_EQ(mesh->indices.size(), 69u * 69u * 6u);
  EXPECT_EQ(mesh->positions[71], glm::vec3(2.0f, f.at(1, 1), 2.0f));

  Camera cam;
  View view = View::fromCamera(cam, 320, 180, /*cull=*/false);
  DrawList list;
  (*m)->select(view, 1.0f, list);
  EXPECT_EQ(list.triangles, 69u * 69u * 2u);
  // One range per tile, the tiles together the whole index buffer in order.
  ASSERT_FALSE(list.ranges.empty());
  std::uint32_t next = 0;
  for (const DrawRange& r : list.ranges) {
    EXPECT_EQ(r.firstIndex, next);
    next = r.firstIndex + r.indexCount;
  }
  EXPECT_EQ(next, std::uint32_t(mesh->indices.size()));
  EXPECT_EQ((*m)->stats().triangles, 69u * 69u * 2u);
}

TEST(ReferenceLodTest, TrianglesFaceUp) {
  const Heightfield f(5, 5, 1.0f);
  auto m = makeLodMethod("reference");
  ASSERT_TRUE((*m)->build(f, {}).ok());
  const StaticMesh& mesh = *(*m)->staticMesh();
  for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
    const glm::vec3 a = mesh.positions[mesh.indices[k]], b = mesh.positions[mesh.indices[k + 1]],
                    c = mesh.positions[mesh.indices[k + 2]];
    EXPECT_GT(glm::cross(b - a, c - a).y, 0.0f) << "triangle " << k / 3;
  }
}

TEST(ReferenceLodTest, CullingDropsTilesBehindTheCamera) {
  const Heightfield f = bumpy(129);
  auto m = makeLodMethod("reference");
  LodConfig cfg;
  cfg.tileQuads = 16;
  ASSERT_TRUE((*m)->build(f, cfg).ok());
  Camera cam;
  cam.position_m = {128.0, 50.0, 128.0};  // the centre, looking north
  cam.pitch_deg = -30;
  DrawList culled, all;
  (*m)->select(View::fromCamera(cam, 320, 180, true), 1.0f, culled);
  (*m)->select(View::fromCamera(cam, 320, 180, false), 1.0f, all);
  EXPECT_GT(culled.triangles, 0u);
  EXPECT_LT(culled.triangles, all.triangles * 6 / 10);  // the southern half is behind the camera
}

TEST(ReferenceLodTest, UnknownMethodListsTheKnownOnes) {
  auto m = makeLodMethod("roam9000");
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("reference"), std::string::npos);
}

TEST(MeshExportTest, ObjHasSharedVerticesAndTheDrawnFaces) {
  const Heightfield f = bumpy(9);
  auto m = makeLodMethod("reference");
  ASSERT_TRUE((*m)->build(f, {}).ok());
  DrawList list;
  const View view = View::fromCamera(Camera{}, 64, 64, false);
  (*m)->select(view, 1.0f, list);
  TriangleMesh tris;
  (*m)->drawnTriangles(view, list, tris);
  EXPECT_EQ(tris.positions.size(), 81u);
  EXPECT_EQ(tris.indices.size(), 128u * 3u);
  // Duplicated vertices (as separately drawn instances produce) are welded on export.
  const auto n = std::uint32_t(tris.positions.size());
  for (std::uint32_t k = 0; k < 3; ++k) tris.positions.push_back(tris.positions[tris.indices[k]]);
  tris.indices.insert(tris.indices.end(), {n, n + 1, n + 2});
  const auto path = std::filesystem::temp_directory_path() / "krajina_mesh_export_test.obj";
  ASSERT_TRUE(writeObj(path.string(), tris).ok());
  std::ifstream in(path);
  std::string line;
  int v = 0, faces = 0;
  std::map<std::tuple<float, float, float>, int> seen;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      float x, y, z;
      ls >> x >> y >> z;
      EXPECT_EQ(seen[std::make_tuple(x, y, z)]++, 0) << "duplicate vertex " << line;
      ++v;
    } else if (tag == "f") {
      int a, b, c;
      ls >> a >> b >> c;
      EXPECT_GE(std::min({a, b, c}), 1);
      EXPECT_LE(std::max({a, b, c}), v);
      ++faces;
    }
  }
  EXPECT_EQ(v, 81);
  EXPECT_EQ(faces, 129);
  EXPECT_FALSE(writeObj("/nonexistent-dir/x.obj", tris).ok());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace krajina

namespace krajina {
namespace {

TEST(ReferenceLodTest, IsWatertightAndHasNoScreenSpaceError) {
  const Heightfield f = [] {
    Heightfield h(65, 65, 5.0f);
    for (int j = 0; j < 65; ++j)
      for (int i = 0; i < 65; ++i) h.at(i, j) = 30.0f * std::sin(float(i) * 0.3f) * std::cos(float(j) * 0.2f);
    h.updateRange();
    return h;
  }();
  auto m = makeLodMethod("reference");
  LodConfig cfg;
  cfg.tileQuads = 16;
  ASSERT_TRUE((*m)->build(f, cfg).ok());
  Camera cam;
  cam.position_m = {160.0, 80.0, 330.0};
  cam.pitch_deg = -25.0;
  for (bool cull : {false, true}) {
    const View view = View::fromCamera(cam, 320, 180, cull);
    DrawList list;
    (*m)->select(view, 1.0f, list);
    TriangleMesh tris;
    (*m)->drawnTriangles(view, list, tris);
    const WatertightReport w = checkWatertight(tris, f, cull);
    EXPECT_TRUE(w.watertight()) << "open " << w.openEdges << " non-manifold " << w.nonManifoldEdges << " T "
                                << w.tJunctions;
    const ScreenErrorReport e = measureScreenSpaceError(f, tris, view);
    EXPECT_GT(e.samples, 100u);
    EXPECT_LT(e.maxErrorPx, 1e-2);
    EXPECT_EQ(e.uncovered, 0u);
  }
}

}  // namespace
}  // namespace krajina
