// Small golden images (320×180) of a handful of scenes on the test hills — each sky model, each LOD method,
// each shadow mode, each material mode and the light map — so a change to what the renderer draws shows up as
// a failing test with a diff image.
//
// Tolerance: PSNR ≥ 40 dB against the golden (per 8-bit channel, all pixels). llvmpipe renders bit-exactly
// run to run on one machine (the dither is a function of the pixel, not of time), so today's renders match
// with PSNR = ∞; 40 dB (an RMS error of 2.6 of 255) leaves room for another LLVM version or CPU feature set
// rounding a few values differently, and fails on any visible change (a shifted shadow or a different fog
// colour is 20–30 dB).
//
// On failure the render and a difference image (|a − b| × 8) are written to KRAJINA_TEST_OUTPUT_DIR (default:
// the working directory) as golden-<name>-actual.png and golden-<name>-diff.png. To accept new renders as
// goldens after looking at them: scripts/update-goldens.sh (runs this test with KRAJINA_UPDATE_GOLDENS=1).
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <stb/stb_image.h>

#include <gtest/gtest.h>

#include "gl_test_support.h"
#include "krajina/core/sun.h"
#include "krajina/core/views.h"

#ifndef KRAJINA_GOLDEN_DIR
#error "KRAJINA_GOLDEN_DIR must name gl/tests/goldens"
#endif

namespace krajina::gl {
namespace {

constexpr int kW = 320, kH = 180;
constexpr double kMinPsnrDb = 40.0;

std::string outputDir() {
  const char* dir = std::getenv("KRAJINA_TEST_OUTPUT_DIR");
  return dir && *dir ? std::string(dir) : std::string(".");
}

double psnrDb(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double d = double(a[k]) - double(b[k]);
    sum += d * d;
  }
  const double mse = sum / double(a.size());
  return mse == 0.0 ? INFINITY : 10.0 * std::log10(255.0 * 255.0 / mse);
}

void writePng(const std::string& path, const std::vector<std::uint8_t>& rgb) {
  stbi_write_png(path.c_str(), kW, kH, 3, rgb.data(), kW * 3);
}

// Compares `rgb` with goldens/<name>.png (or writes it there with KRAJINA_UPDATE_GOLDENS=1).
void expectGolden(const std::string& name, const std::vector<std::uint8_t>& rgb) {
  SCOPED_TRACE(name);
  const std::string golden = std::string(KRAJINA_GOLDEN_DIR) + "/" + name + ".png";
  if (const char* update = std::getenv("KRAJINA_UPDATE_GOLDENS"); update && std::string(update) == "1") {
    writePng(golden, rgb);
    return;
  }
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load(golden.c_str(), &w, &h, &channels, 3);
  ASSERT_NE(data, nullptr) << "cannot read " << golden << ": " << stbi_failure_reason()
                           << " (scripts/update-goldens.sh makes it)";
  const std::vector<std::uint8_t> expected(data, data + std::size_t(w) * std::size_t(h) * 3);
  stbi_image_free(data);
  ASSERT_EQ(w, kW);
  ASSERT_EQ(h, kH);
  const double psnr = psnrDb(rgb, expected);
  if (psnr >= kMinPsnrDb) return;
  std::vector<std::uint8_t> diff(rgb.size());
  for (std::size_t k = 0; k < rgb.size(); ++k)
    diff[k] = std::uint8_t(std::min(255, 8 * std::abs(int(rgb[k]) - int(expected[k]))));
  const std::string base = outputDir() + "/golden-" + name;
  writePng(base + "-actual.png", rgb);
  writePng(base + "-diff.png", diff);
  ADD_FAILURE() << "PSNR " << psnr << " dB against " << golden << " (need " << kMinPsnrDb << " dB); wrote "
                << base << "-actual.png and -diff.png";
}

FrameSettings goldenFrame(const Heightfield& field) {
  // From the south-east over the ridge, looking north-west into a low western sun's shadows.
  FrameSettings fs;
  fs.camera.position_m = {4200.0, double(field.maxHeight()) + 900.0, 4600.0};
  fs.camera.yaw_deg = 315.0;
  fs.camera.pitch_deg = -24.0;
  fs.width_px = kW;
  fs.height_px = kH;
  fs.sunDirection = directionFromAngles(260, 12);
  return fs;
}

TEST(GoldenGLTest, SkyModels) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  FrameSettings fs = goldenFrame(scene.field);
  const DrawList list = scene.select(fs);
  RenderTarget target(kW, kH);
  for (SkyModel model :
       {SkyModel::Physical, SkyModel::Gradient, SkyModel::Thesis1, SkyModel::Thesis2, SkyModel::Thesis3}) {
    fs.sky.model = model;
    expectGolden("sky-" + std::string(skyModelName(model)),
                 testing::renderRgb(*scene.renderer, target, fs, list));
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

TEST(GoldenGLTest, LodMethodsAndShadowModes) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  FrameSettings fs = goldenFrame(scene.field);
  RenderTarget target(kW, kH);
  for (const char* name : {"geomipmap", "rings", "cdlod"}) {
    auto method = makeLodMethod(name);
    ASSERT_TRUE(method.ok());
    ASSERT_TRUE((*method)->build(scene.field, {}).ok());
    ASSERT_TRUE(scene.renderer->setLodMethod(**method).ok());
    DrawList list;
    (*method)->select(View::fromCamera(fs.camera, kW, kH), 2.0f, list);
    expectGolden(std::string("method-") + name, testing::renderRgb(*scene.renderer, target, fs, list));
  }
  ASSERT_TRUE(scene.renderer->setLodMethod(*scene.method).ok());
  const DrawList list = scene.select(fs);
  for (auto [shadows, name] :
       {std::pair{TerrainShadows::Map, "map"}, std::pair{TerrainShadows::Off, "off"}}) {
    fs.terrainShadows = shadows;
    expectGolden(std::string("shadows-") + name, testing::renderRgb(*scene.renderer, target, fs, list));
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

TEST(GoldenGLTest, MaterialModesAndTheLightMap) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  FrameSettings fs = goldenFrame(scene.field);
  const DrawList list = scene.select(fs);
  RenderTarget target(kW, kH);
  for (std::size_t m = 0; m < kMaterialModeNames.size(); ++m) {
    fs.materials = MaterialMode(m);
    expectGolden("materials-" + std::string(kMaterialModeNames[m]),
                 testing::renderRgb(*scene.renderer, target, fs, list));
  }
  fs.materials = MaterialMode::Texture;
  fs.lighting = TerrainLightingModel::LightMap;
  expectGolden("lighting-lightmap", testing::renderRgb(*scene.renderer, target, fs, list));
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
