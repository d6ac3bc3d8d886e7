// Every LOD method, rendered headless with a magenta background and no sky, camera low over the terrain: no
// magenta pixel may show inside the terrain's footprint (the reference's terrain pixels, shrunk by 2 px so
// silhouettes that legitimately differ between levels of detail don't count). A crack or a hole would show.
#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "gl_test_support.h"
#include "krajina/core/cdlod.h"
#include "krajina/core/lod.h"
#include "krajina/core/roam.h"
#include "krajina/core/sun.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"

namespace krajina::gl {
namespace {

constexpr int kW = 320, kH = 180;

std::vector<bool> magentaMask(const std::vector<std::uint8_t>& rgb) {
  std::vector<bool> m(std::size_t(kW) * kH);
  for (std::size_t k = 0; k < m.size(); ++k)
    m[k] = rgb[3 * k] > 200 && rgb[3 * k + 1] < 60 && rgb[3 * k + 2] > 200;
  return m;
}

FrameSettings magentaFrame(const Camera& cam) {
  FrameSettings fs;
  fs.camera = cam;
  fs.width_px = kW;
  fs.height_px = kH;
  fs.sunDirection = directionFromAngles(135, 40);
  fs.drawSky = false;
  fs.clearColor = {1.0f, 0.0f, 1.0f};  // toDisplay is not applied to the clear colour: it stays pure magenta
  fs.fogDensity_per_m = 0.0;
  return fs;
}

std::vector<std::uint8_t> renderFrame(Renderer& renderer, LodMethod& method, const Camera& cam) {
  DrawList list;
  method.select(View::fromCamera(cam, kW, kH), 1.0f, list);
  RenderTarget target(kW, kH);
  return testing::renderRgb(renderer, target, magentaFrame(cam), list);
}

std::vector<std::uint8_t> renderWith(const Heightfield& field, LodMethod& method, const Camera& cam) {
  auto renderer = Renderer::create(field, method);
  EXPECT_TRUE(renderer.ok()) << (renderer.ok() ? "" : renderer.error().message);
  if (!renderer.ok()) return {};
  return renderFrame(**renderer, method, cam);
}

// The footprint: terrain pixels of the reference image whose 5x5 neighbourhood is all terrain.
std::vector<bool> footprintOf(const std::vector<bool>& ref_bg) {
  std::vector<bool> footprint(ref_bg.size(), false);
  for (int y = 2; y < kH - 2; ++y)
    for (int x = 2; x < kW - 2; ++x) {
      bool all = true;
      for (int dy = -2; dy <= 2 && all; ++dy)
        for (int dx = -2; dx <= 2 && all; ++dx) all = !ref_bg[std::size_t(y + dy) * kW + x + dx];
      footprint[std::size_t(y) * kW + x] = all;
    }
  return footprint;
}

// Pixels where two RGB images differ by more than 12 in some channel.
std::size_t pixelsDiffering(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t differ = 0;
  for (std::size_t k = 0; k + 2 < std::min(a.size(), b.size()); k += 3) {
    int d = 0;
    for (std::size_t c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a[k + c]) - int(b[k + c])));
    differ += d > 12;
  }
  return differ;
}

std::size_t holesIn(const std::vector<bool>& footprint, const std::vector<std::uint8_t>& img) {
  const std::vector<bool> bg = magentaMask(img);
  std::size_t holes = 0;
  for (std::size_t k = 0; k < bg.size(); ++k) holes += footprint[k] && bg[k];
  return holes;
}

TEST(LodRenderGLTest, NoBackgroundShowsThroughAnyMethod) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  Camera cam;
  cam.position_m = {2560.0, 0.0, 4600.0};
  cam.position_m.y = field.sampleBilinear(2560.0f, 4600.0f) + 40.0;
  cam.yaw_deg = 10.0;
  cam.pitch_deg = -8.0;

  auto reference = makeLodMethod("reference");
  ASSERT_TRUE((*reference)->build(field, {}).ok());
  const auto ref_img = renderWith(field, **reference, cam);
  const std::vector<bool> ref_bg = magentaMask(ref_img);
  const std::vector<bool> footprint = footprintOf(ref_bg);
  const auto footprint_px = std::size_t(std::count(footprint.begin(), footprint.end(), true));
  ASSERT_GT(footprint_px, std::size_t(kW * kH / 4)) << "the camera should see mostly terrain";
  ASSERT_GT(std::count(ref_bg.begin(), ref_bg.end(), true), 0) << "and some background above the horizon";

  for (const std::string& name : lodMethodNames()) {
    SCOPED_TRACE(name);
    auto method = makeLodMethod(name);
    ASSERT_TRUE(method.ok());
    ASSERT_TRUE((*method)->build(field, {}).ok());
    const auto img = renderWith(field, **method, cam);
    testing::saveForInspection("lod_" + name, img, kW, kH);
    EXPECT_EQ(holesIn(footprint, img), 0u) << name << ": background pixels inside the terrain";
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// Draws a fixed world-space mesh as one static range: what a method's CPU twin (drawnTriangles) says it
// draws.
class FixedMesh final : public LodMethod {
 public:
  explicit FixedMesh(const TriangleMesh& mesh) {
    mesh_.positions = mesh.positions;
    mesh_.indices = mesh.indices;
  }
  std::string_view name() const override { return "fixed"; }
  Status build(const Heightfield&, const LodConfig&) override { return Ok{}; }
  void select(const View&, float, DrawList& out) override {
    out.clear();
    out.ranges.push_back({0, std::uint32_t(mesh_.indices.size()), 0, 0, 0.0f});
    out.triangles = mesh_.indices.size() / 3;
  }
  const StaticMesh* staticMesh() const override { return &mesh_; }
  LodStats stats() const override { return {}; }

 private:
  StaticMesh mesh_;
};

// What a method says it drew for `list` (its CPU twin, drawnTriangles) as a FixedMesh, with its draw list.
struct CpuTwin {
  CpuTwin(const LodMethod& method, const View& view, const DrawList& list) : mesh(drawn(method, view, list)) {
    mesh.select(view, 0.0f, draws);
  }
  static TriangleMesh drawn(const LodMethod& method, const View& view, const DrawList& list) {
    TriangleMesh out;
    method.drawnTriangles(view, list, out);
    return out;
  }
  FixedMesh mesh;
  DrawList draws;
};

// Wireframe settings: no sky, no fog, magenta background.
FrameSettings wireframeSettings(const Camera& cam) {
  FrameSettings fs;
  fs.camera = cam;
  fs.width_px = kW;
  fs.height_px = kH;
  fs.sunDirection = directionFromAngles(135, 40);
  fs.drawSky = false;
  fs.clearColor = {1.0f, 0.0f, 1.0f};
  fs.fogDensity_per_m = 0.0;
  fs.wireframe = true;  // the shading comes from the height texture either way: compare the edges
  return fs;
}

// A wireframe of what `method` draws for `draws`: the edges show where the vertices went.
std::vector<std::uint8_t> renderWireframe(const Heightfield& field, LodMethod& method, const Camera& cam,
                                          const DrawList& draws) {
  auto renderer = Renderer::create(field, method);
  EXPECT_TRUE(renderer.ok());
  RenderTarget target(kW, kH);
  return renderer.ok() ? testing::renderRgb(**renderer, target, wireframeSettings(cam), draws)
                       : std::vector<std::uint8_t>();
}

// The GPU's vertex shader and the CPU twin agree: CDLOD drawn by terrain_grid.vert and its drawnTriangles
// drawn as a plain mesh give the same wireframe image, on views where nodes of several levels are mid-morph
// (a mistake in the shader's morph band, e.g. the corners taken in another order, moves vertices by up to a
// quad side, and the edges with them).
TEST(LodRenderGLTest, CdlodShaderMatchesItsCpuTwin) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  for (const int grid : {16, 8}) {  // the default node grid, and the smallest the CLI takes
    LodConfig config;
    config.cdlodGridQuads = grid;
    auto cdlod = makeLodMethod("cdlod");
    ASSERT_TRUE(cdlod.ok());
    ASSERT_TRUE((*cdlod)->build(field, config).ok());
    int morphing_views = 0;
    for (const auto& [yaw, pitch, above, tau] :
         {std::tuple{10.0, -8.0, 40.0, 1.0f}, std::tuple{200.0, -25.0, 300.0, 2.0f},
          std::tuple{95.0, -4.0, 15.0, 4.0f}}) {
      Camera cam;
      cam.position_m = {2300.0, 0.0, 3900.0};
      cam.position_m.y = field.sampleBilinear(2300.0f, 3900.0f) + above;
      cam.yaw_deg = yaw;
      cam.pitch_deg = pitch;
      const View view = View::fromCamera(cam, kW, kH);
      DrawList list;
      (*cdlod)->select(view, tau, list);
      // Some vertex of this view is mid-morph (else the morph would not be tested).
      bool morphing = false;
      for (const GridInstance& node : list.instances)
        for (int j = 0; j <= grid && !morphing; ++j)
          for (int i = 0; i <= grid && !morphing; ++i) {
            float k = 0.0f;
            cdlodGridVertex(field, node, grid, i, j, glm::vec3(view.position_m), &k);
            morphing = k > 0.05f && k < 0.95f && (i & 1);
          }
      morphing_views += morphing;
      CpuTwin twin(**cdlod, view, list);
      const std::vector<std::uint8_t> gpu = renderWireframe(field, **cdlod, cam, list);
      const std::vector<std::uint8_t> cpu = renderWireframe(field, twin.mesh, cam, twin.draws);
      ASSERT_EQ(gpu.size(), cpu.size());
      const std::string tag = std::to_string(grid) + "_" + std::to_string(int(yaw));
      testing::saveForInspection("cdlod_gpu_" + tag, gpu, kW, kH);
      testing::saveForInspection("cdlod_cpu_" + tag, cpu, kW, kH);
      const std::size_t differ = pixelsDiffering(gpu, cpu);
      // Measured: 0 pixels on each view; the corners taken in reverse order in the shader: 320 on the first.
      // A few pixels are allowed for positions equal up to rounding that rasterise differently.
      EXPECT_LE(differ, std::size_t(20))
          << "grid " << grid << " yaw " << yaw << ": " << differ << " pixels differ";
    }
    EXPECT_GE(morphing_views, 2) << "grid " << grid;
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// The rings' per-view layouts (LodConfig::ringRegionBounds): one renderer, made before the first select
// (so its drawer holds build()'s coarse mesh), follows views that each rebuild the mesh; its drawer must
// upload every new revision, and its wireframe equals the CPU twin's drawn by a fresh renderer.
TEST(LodRenderGLTest, RingsPerViewMeshesAreUploadedAndMatchTheCpuTwin) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  LodConfig config;
  config.ringErrorPx = 2.0f;
  config.ringProjectionScale_px =
      float(kH) / (2.0f * std::tan(0.5f * float(60.0 * 3.14159265358979 / 180.0)));
  auto rings = makeLodMethod("rings");
  ASSERT_TRUE(rings.ok());
  ASSERT_TRUE((*rings)->build(field, config).ok());
  auto renderer = Renderer::create(field, **rings);
  ASSERT_TRUE(renderer.ok());
  RenderTarget target(kW, kH);
  std::uint64_t revisions = 0, last = (*rings)->staticMesh()->revision;
  for (const auto& [x, z, yaw, pitch, above] :
       {std::tuple{2300.0, 3900.0, 10.0, -8.0, 40.0}, std::tuple{800.0, 1200.0, 200.0, -25.0, 300.0},
        std::tuple{4000.0, 900.0, 95.0, -4.0, 15.0}}) {
    Camera cam;
    cam.position_m = {x, field.sampleBilinear(float(x), float(z)) + above, z};
    cam.yaw_deg = yaw;
    cam.pitch_deg = pitch;
    const View view = View::fromCamera(cam, kW, kH);
    DrawList list;
    (*rings)->select(view, 2.0f, list);
    revisions += (*rings)->staticMesh()->revision != last;
    last = (*rings)->staticMesh()->revision;
    const std::vector<std::uint8_t> gpu =
        testing::renderRgb(**renderer, target, wireframeSettings(cam), list);
    CpuTwin twin(**rings, view, list);
    const std::vector<std::uint8_t> cpu = renderWireframe(field, twin.mesh, cam, twin.draws);
    ASSERT_EQ(gpu.size(), cpu.size());
    testing::saveForInspection("rings_gpu_" + std::to_string(int(yaw)), gpu, kW, kH);
    testing::saveForInspection("rings_cpu_" + std::to_string(int(yaw)), cpu, kW, kH);
    const std::size_t differ = pixelsDiffering(gpu, cpu);
    // Measured: at most 50 of 57 600 pixels, in the far rows where many edges share a pixel; a drawer that
    // keeps its first mesh differs on 2 336 – 11 869 (checked).
    EXPECT_LE(differ, std::size_t(150)) << "yaw " << yaw << ": " << differ << " pixels differ";
  }
  EXPECT_GE(revisions, 2u);  // the views needed new meshes, and the drawer drew them
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// Geometry clipmaps: one renderer follows a camera flying across the map, so the drawer's texture array is
// updated toroidally (rows and columns only) frame after frame; on every third frame the GPU's wireframe
// equals that of the CPU twin (whose heights come from the core's store, itself tested against a full
// rebuild), and no background shows through.
TEST(LodRenderGLTest, ClipmapTexturesFollowTheCameraAndMatchTheCpuTwin) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  LodConfig config;
  config.clipmapRingSize = 31;  // many levels and bands in view
  auto clipmap = makeLodMethod("clipmap");
  ASSERT_TRUE(clipmap.ok());
  ASSERT_TRUE((*clipmap)->build(field, config).ok());
  auto renderer = Renderer::create(field, **clipmap);
  ASSERT_TRUE(renderer.ok()) << renderer.error().message;
  auto reference = makeLodMethod("reference");
  ASSERT_TRUE((*reference)->build(field, {}).ok());
  auto ref_renderer = Renderer::create(field, **reference);
  ASSERT_TRUE(ref_renderer.ok());
  auto frame = [&](const Camera& cam, bool wireframe) {
    FrameSettings fs = magentaFrame(cam);
    fs.wireframe = wireframe;
    return fs;
  };
  for (int f = 0; f < 12; ++f) {
    Camera cam;
    cam.position_m = {1800.0 + 37.0 * f, 0.0, 3900.0 - 23.0 * f};
    cam.position_m.y = field.sampleBilinear(float(cam.position_m.x), float(cam.position_m.z)) + 60.0;
    cam.yaw_deg = 20.0 + 3.0 * f;
    cam.pitch_deg = -12.0;
    const View view = View::fromCamera(cam, kW, kH);
    DrawList list;
    (*clipmap)->select(view, 2.0f, list);
    RenderTarget target(kW, kH);
    const bool compare = f % 3 == 2;
    const std::vector<std::uint8_t> gpu = testing::renderRgb(**renderer, target, frame(cam, compare), list);
    if (!compare) continue;
    CpuTwin twin(**clipmap, view, list);
    auto fixed_renderer = Renderer::create(field, twin.mesh);
    ASSERT_TRUE(fixed_renderer.ok());
    const std::vector<std::uint8_t> cpu =
        testing::renderRgb(**fixed_renderer, target, frame(cam, true), twin.draws);
    ASSERT_EQ(gpu.size(), cpu.size());
    testing::saveForInspection("clipmap_gpu_" + std::to_string(f), gpu, kW, kH);
    testing::saveForInspection("clipmap_cpu_" + std::to_string(f), cpu, kW, kH);
    const std::size_t differ = pixelsDiffering(gpu, cpu);
    EXPECT_LE(differ, std::size_t(20)) << "frame " << f << ": " << differ << " pixels differ";
    const std::vector<std::uint8_t> shaded = testing::renderRgb(**renderer, target, frame(cam, false), list);
    const std::vector<bool> footprint =
        footprintOf(magentaMask(renderFrame(**ref_renderer, **reference, cam)));
    EXPECT_EQ(holesIn(footprint, shaded), 0u) << "frame " << f << ": background pixels inside the terrain";
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// The pixels in which the wireframe the GPU draws from `list` differs from its CPU twin's (drawnTriangles);
// both images saved as <name>_gpu and <name>_cpu.
std::size_t gpuAgainstTwin(const Heightfield& field, LodMethod& method, const Camera& cam,
                           const DrawList& list, const std::string& name) {
  CpuTwin twin(method, View::fromCamera(cam, kW, kH), list);
  const std::vector<std::uint8_t> gpu = renderWireframe(field, method, cam, list);
  const std::vector<std::uint8_t> cpu = renderWireframe(field, twin.mesh, cam, twin.draws);
  EXPECT_EQ(gpu.size(), cpu.size());
  testing::saveForInspection(name + "_gpu", gpu, kW, kH);
  testing::saveForInspection(name + "_cpu", cpu, kW, kH);
  return gpu.size() == cpu.size() ? pixelsDiffering(gpu, cpu) : gpu.size();
}

// RUSTiC's clusters placed by terrain_clusters.vert and by its CPU twin (expandClusters) give the same
// wireframe: the lattice, the corners and the heights agree.
TEST(LodRenderGLTest, RusticShaderMatchesItsCpuTwin) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  auto rustic = makeLodMethod("rustic");
  ASSERT_TRUE(rustic.ok());
  ASSERT_TRUE((*rustic)->build(field, {}).ok());
  Camera cam;
  cam.position_m = {2300.0, 0.0, 3900.0};
  cam.position_m.y = field.sampleBilinear(2300.0f, 3900.0f) + 60.0;
  cam.yaw_deg = 10.0;
  cam.pitch_deg = -12.0;
  const View view = View::fromCamera(cam, kW, kH);
  DrawList list;
  (*rustic)->select(view, 2.0f, list);
  ASSERT_GT(list.clusters.size(), 20u);
  EXPECT_LE(gpuAgainstTwin(field, **rustic, cam, list, "rustic"), std::size_t(20));
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// ROAM's queues: the stream's geomorph runs in terrain_dynamic.vert; its CPU twin (roamStreamHeight, through
// drawnTriangles) is what `krajina mesh` writes and the τ tests measure. A camera low over the hills, after a
// few frames of a slow walk, so that many split vertices are inside their morph band.
TEST(LodRenderGLTest, RoamShaderMatchesItsCpuTwin) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  auto roam = makeLodMethod("roam");
  ASSERT_TRUE(roam.ok());
  ASSERT_TRUE((*roam)->build(field, {}).ok());
  Camera cam;
  DrawList list;
  for (int frame = 0; frame < 4; ++frame) {
    cam.position_m = {2300.0 + 3.0 * frame, 0.0, 3900.0 - 5.0 * frame};
    cam.position_m.y = field.sampleBilinear(float(cam.position_m.x), float(cam.position_m.z)) + 60.0;
    cam.yaw_deg = 10.0;
    cam.pitch_deg = -12.0;
    (*roam)->select(View::fromCamera(cam, kW, kH), 2.0f, list);
  }
  ASSERT_NE(list.stream.generation, 0u) << "the stream path is not the one drawn";
  // Vertices inside the band: their twin height lies strictly between the mean of their hypotenuse's ends
  // (a.w) and their own (a.y), so an inverted or missing morph in the shader moves them.
  std::size_t morphing = 0;
  for (const StreamVertex& v : list.stream.vertices) {
    if (v.a.w == v.a.y) continue;
    const float y = roamStreamHeight(v, list.stream.morph);
    morphing += y != v.a.y && y != v.a.w;
  }
  ASSERT_GT(morphing, 50u);
  EXPECT_LE(gpuAgainstTwin(field, **roam, cam, list, "roam"), std::size_t(20));
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// ROAM streams a new mesh every frame through its ring of mapped regions (drawer_dynamic.cpp): frame after
// frame of a moving camera, with one renderer, none shows a hole, and the mesh changes between frames.
TEST(LodRenderGLTest, RoamStreamsAHolelessMeshEveryFrame) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  auto reference = makeLodMethod("reference");
  ASSERT_TRUE((*reference)->build(field, {}).ok());
  auto roam = makeLodMethod("roam");
  ASSERT_TRUE((*roam)->build(field, {}).ok());
  auto ref_renderer = Renderer::create(field, **reference);
  auto roam_renderer = Renderer::create(field, **roam);
  ASSERT_TRUE(ref_renderer.ok() && roam_renderer.ok());
  std::vector<std::uint8_t> previous;
  int changed = 0;
  for (int frame = 0; frame < 8; ++frame) {
    Camera cam;
    cam.position_m = {2560.0 - 120.0 * frame, 0.0, 4600.0 - 250.0 * frame};
    cam.position_m.y =
        field.sampleBilinear(float(cam.position_m.x), float(cam.position_m.z)) + 40.0 + 30.0 * frame;
    cam.yaw_deg = 10.0 + 4.0 * frame;
    cam.pitch_deg = -8.0;
    const std::vector<bool> footprint =
        footprintOf(magentaMask(renderFrame(**ref_renderer, **reference, cam)));
    const auto img = renderFrame(**roam_renderer, **roam, cam);
    EXPECT_EQ(holesIn(footprint, img), 0u) << "frame " << frame;
    changed += !previous.empty() && img != previous;
    previous = img;
  }
  EXPECT_EQ(changed, 7);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// The queues' stream is mirrored on the GPU and patched frame to frame (drawer_dynamic.cpp): along a slow
// walk, one renderer that patches draws exactly the image of one that uploads the whole stream every frame
// (its lists' frame numbers do not follow each other, so its drawer cannot patch), with the geomorph done by
// terrain_dynamic.vert in both. (Both see every frame: the sky's state follows the frames a renderer saw.)
TEST(LodRenderGLTest, RoamsPatchedStreamDrawsWhatAWholeUploadDraws) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  auto roam = makeLodMethod("roam");
  ASSERT_TRUE((*roam)->build(field, {}).ok());
  auto patched = Renderer::create(field, **roam);
  auto whole = Renderer::create(field, **roam);
  ASSERT_TRUE(patched.ok() && whole.ok());
  RenderTarget target(kW, kH);
  std::uint64_t generation = 0;
  std::size_t pages = 0;
  int changed = 0;
  std::vector<std::uint8_t> previous;
  for (int frame = 0; frame < 10; ++frame) {
    Camera cam;
    cam.position_m = {2560.0 - 6.0 * frame, 0.0, 4600.0 - 12.0 * frame};
    cam.position_m.y = field.sampleBilinear(float(cam.position_m.x), float(cam.position_m.z)) + 40.0;
    cam.yaw_deg = 10.0 + 0.5 * frame;
    cam.pitch_deg = -8.0;
    DrawList list;
    (*roam)->select(View::fromCamera(cam, kW, kH), 1.0f, list);
    ASSERT_NE(list.stream.generation, 0u) << "frame " << frame;
    if (frame == 0) generation = list.stream.generation;
    ASSERT_EQ(list.stream.generation, generation) << "frame " << frame << ": the stream was written again";
    pages += list.stream.vertexPages.size() + list.stream.indexPages.size();
    const FrameSettings fs = magentaFrame(cam);
    const auto img = testing::renderRgb(**patched, target, fs, list);
    // The same list with frame numbers the drawer cannot follow: it uploads the whole stream.
    DrawList whole_list = list;
    whole_list.stream.frame += frame % 2 ? 1000 : 2000;
    const auto ref = testing::renderRgb(**whole, target, fs, whole_list);
    ASSERT_EQ(img.size(), ref.size());
    EXPECT_TRUE(img == ref) << "frame " << frame << ": " << pixelsDiffering(img, ref) << " pixels differ";
    if (frame == 9) testing::saveForInspection("roam_patched", img, kW, kH);
    changed += !previous.empty() && img != previous;
    previous = img;
  }
  EXPECT_GT(pages, 10u) << "nothing was patched";
  EXPECT_GE(changed, 5);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
