// The terrain's materials on the GPU (gl/terrain_materials.h): every --materials mode and the light map
// render cleanly; splatting puts texture detail on the near ground, blends into the colour map without a
// step, and does not shimmer in the distance; the light map follows the sun.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "gl_test_support.h"
#include "krajina/core/sun.h"

namespace krajina::gl {
namespace {

constexpr int kW = 320, kH = 180;

float luminance(const std::vector<std::uint8_t>& rgb, int x, int y) {
  return testing::luminance(rgb, kW, x, y);
}

double meanLuminance(const std::vector<std::uint8_t>& rgb, int y0, int y1) {
  double sum = 0.0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < kW; ++x) sum += luminance(rgb, x, y);
  return sum / double((y1 - y0) * kW);
}

// Standing on the hills' southern slope at eye height, looking north across the valley to the ridge.
FrameSettings groundFrame(const Heightfield& field) {
  FrameSettings fs;
  const double x = 2600.0, z = 4200.0;
  fs.camera.position_m = {x, double(field.sampleBilinear(float(x), float(z))) + 1.8, z};
  fs.camera.yaw_deg = 0.0;
  fs.camera.pitch_deg = -8.0;
  fs.width_px = kW;
  fs.height_px = kH;
  fs.sunDirection = directionFromAngles(150, 35);
  fs.fogDensity_per_m = 0.0;
  return fs;
}

// The test hills with the reference method, a 320×180 target, GL errors counted from here.
class MaterialsGLTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::context().debug().reset();
    ASSERT_TRUE(scene.ok());
  }
  void TearDown() override { EXPECT_EQ(testing::context().debug().errorCount(), 0u); }
  std::vector<std::uint8_t> render(const FrameSettings& fs) {
    return testing::renderRgb(*scene.renderer, target, fs, scene.select(fs));
  }
  HeadlessContext& context = testing::context();  // first: the scene's renderer needs it
  testing::ReferenceScene scene{testing::hills()};
  RenderTarget target{kW, kH};
};

TEST_F(MaterialsGLTest, EveryModeAndLightingRendersWithoutGlErrors) {
  FrameSettings fs = groundFrame(scene.field);
  fs.camera.position_m.y += 300.0;
  fs.camera.pitch_deg = -20.0;
  std::vector<double> means;
  for (std::size_t m = 0; m < kMaterialModeNames.size(); ++m)
    for (auto lighting : {TerrainLightingModel::PerPixel, TerrainLightingModel::LightMap}) {
      SCOPED_TRACE(std::string(kMaterialModeNames[m]) + " " +
                   std::string(kLightingModelNames[int(lighting)]));
      fs.materials = MaterialMode(m);
      fs.lighting = lighting;
      const auto rgb = render(fs);
      testing::saveForInspection(std::string("materials-") + std::string(kMaterialModeNames[m]) + "-" +
                                     std::string(kLightingModelNames[int(lighting)]),
                                 rgb, kW, kH);
      // Lit terrain, never black: the lower half of the frame is terrain in every mode.
      const double mean = meanLuminance(rgb, kH / 2, kH);
      EXPECT_GT(mean, 20.0);
      means.push_back(mean);
    }
  // The modes colour the same rules: their mean brightness agrees within a factor of 1.6.
  const auto [lo, hi] = std::minmax_element(means.begin(), means.end());
  EXPECT_LT(*hi / *lo, 1.6);
}

TEST_F(MaterialsGLTest, SplattingPutsDetailOnTheNearGround) {
  FrameSettings fs = groundFrame(scene.field);
  fs.materials = MaterialMode::Texture;
  const auto plain = render(fs);
  fs.materials = MaterialMode::Splat;
  const auto splat = render(fs);
  fs.materials = MaterialMode::Detail;
  const auto detail = render(fs);
  testing::saveForInspection("materials-ground-texture", plain, kW, kH);
  testing::saveForInspection("materials-ground-splat", splat, kW, kH);
  testing::saveForInspection("materials-ground-detail", detail, kW, kH);
  // The bottom third is ground within a few metres.
  const double e_plain = testing::nearGroundEnergy(plain, kW, kH, "texture");
  const double e_splat = testing::nearGroundEnergy(splat, kW, kH, "splat");
  const double e_detail = testing::nearGroundEnergy(detail, kW, kH, "detail");
  EXPECT_GT(e_splat, 10.0 * e_plain) << e_splat << " vs " << e_plain;
  EXPECT_GT(e_detail, 3.0 * e_plain) << e_detail << " vs " << e_plain;
}

TEST_F(MaterialsGLTest, SplatBlendsIntoTheColourMapWithoutAStep) {
  // From above, looking down the valley: the near field, the blend band and the far field all in view.
  FrameSettings fs = groundFrame(scene.field);
  fs.camera.position_m.y += 120.0;
  fs.camera.pitch_deg = -14.0;
  fs.materials = MaterialMode::Texture;
  const auto plain = render(fs);
  fs.materials = MaterialMode::Splat;
  const auto splat = render(fs);
  testing::saveForInspection("materials-blend-texture", plain, kW, kH);
  testing::saveForInspection("materials-blend-splat", splat, kW, kH);
  // Row by row, splatting's mean brightness follows the colour map's (its layers' means are the colour
  // map's colours): no row jumps against its neighbour where the near field hands over to the far.
  std::vector<double> ratio;
  for (int y = kH / 3; y < kH; ++y)
    ratio.push_back(meanLuminance(splat, y, y + 1) / meanLuminance(plain, y, y + 1));
  for (std::size_t k = 0; k < ratio.size(); ++k) {
    EXPECT_GT(ratio[k], 0.7) << "row " << kH / 3 + int(k);
    EXPECT_LT(ratio[k], 1.4) << "row " << kH / 3 + int(k);
    if (k > 0) {
      EXPECT_LT(std::abs(ratio[k] - ratio[k - 1]), 0.12) << "row " << kH / 3 + int(k);
    }
  }
}

std::ptrdiff_t passCount(const std::vector<std::string_view>& passes, std::string_view name) {
  return std::count(passes.begin(), passes.end(), name);
}

// With splat, the draws wholly beyond splat_far_m go into their own pass with the colour map alone (a
// software rasteriser pays for the layers' reads in every pixel of a draw that binds them), and the near
// draws whose slope bound keeps them off the side plane into one with a program without it. The picture is
// the one the full splat shader draws, for every drawer's footprints.
TEST(MaterialsFarFieldGLTest, TheFarFieldPassDrawsWhatTheSplatShaderWouldForEveryDrawer) {
  testing::context().debug().reset();
  for (const char* method : {"reference", "geomipmap", "cdlod", "rings", "roam", "rustic", "clipmap"}) {
    SCOPED_TRACE(method);
    testing::ReferenceScene scene{testing::hills(), method};
    ASSERT_TRUE(scene.ok());
    RenderTarget target{kW, kH};
    FrameSettings fs = groundFrame(scene.field);
    fs.camera.position_m.y += 120.0;
    fs.camera.pitch_deg = -14.0;
    fs.materials = MaterialMode::Splat;
    const DrawList list = scene.select(fs);
    const auto split = testing::renderRgb(*scene.renderer, target, fs, list);
    const auto passes = scene.renderer->lastPasses();
    fs.splitFlatField = false;
    const auto far_only = testing::renderRgb(*scene.renderer, target, fs, list);
    fs.splitFarField = false;
    const auto whole = testing::renderRgb(*scene.renderer, target, fs, list);
    EXPECT_EQ(passCount(scene.renderer->lastPasses(), "terrain far field"), 0);
    EXPECT_EQ(passCount(scene.renderer->lastPasses(), "terrain top plane"), 0);
    // ROAM's mesh is one draw, which reaches the eye: nothing to split off.
    const bool roam = std::string(method) == "roam";
    EXPECT_EQ(passCount(passes, "terrain far field"), roam ? 0 : 1);
    // The hills are nowhere steeper than the biplanar threshold: every near draw is flat by its bound.
    EXPECT_EQ(passCount(passes, "terrain top plane"), roam ? 0 : 1);
    testing::saveForInspection(std::string("materials-farfield-") + method, split, kW, kH);
    EXPECT_LT(testing::channelsOff(split, whole), int(whole.size()) / 500) << "split by slope too";
    EXPECT_LT(testing::channelsOff(far_only, whole), int(whole.size()) / 500) << "far field alone";
  }
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

// A plain with a mesa whose flanks are steeper than the biplanar threshold (48°): some near draws need the
// side plane and some do not. The slope bounds put the latter in the top-plane pass, and the picture is the
// one the full splat shader draws. It fails when the bound is too generous (flatNormalY 0.3 instead of 0.8).
TEST(MaterialsFarFieldGLTest, TheTopPlanePassDrawsWhatTheSplatShaderWouldBesideSteepFlanks) {
  testing::context().debug().reset();
  const Heightfield mesa = testing::mesa();
  for (const char* method : {"reference", "geomipmap", "cdlod"}) {
    SCOPED_TRACE(method);
    testing::ReferenceScene scene{Heightfield(mesa), method};
    ASSERT_TRUE(scene.ok());
    RenderTarget target{kW, kH};
    // 150 m above the plain south of the mesa, looking north down at its flank.
    FrameSettings fs = groundFrame(scene.field);
    fs.camera.position_m = {640.0, 250.0, 1100.0};
    fs.camera.pitch_deg = -35.0;
    fs.materials = MaterialMode::Splat;
    const DrawList list = scene.select(fs);
    const auto split = testing::renderRgb(*scene.renderer, target, fs, list);
    const auto passes = scene.renderer->lastPasses();
    fs.splitFlatField = false;
    const auto whole = testing::renderRgb(*scene.renderer, target, fs, list);
    EXPECT_EQ(passCount(passes, "terrain top plane"), 1);
    testing::saveForInspection(std::string("materials-topplane-") + method, split, kW, kH);
    EXPECT_LT(testing::channelsOff(split, whole), int(whole.size()) / 500);
  }
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

// Shimmer is aliasing: when the camera moves by a fraction of a pixel's footprint, a well-filtered texture's
// pixels change by a fraction of the local contrast, an aliased one's by the whole contrast. Half a metre is
// under a twentieth of a pixel at the distances in these rows (hundreds of metres to 2 km).
TEST_F(MaterialsGLTest, DistantTerrainDoesNotShimmerWhenTheCameraMovesHalfAMetre) {
  FrameSettings fs = groundFrame(scene.field);
  fs.camera.position_m.y += 120.0;
  fs.camera.pitch_deg = -14.0;
  const auto changeOverContrast = [&](MaterialMode mode) {
    fs.materials = mode;
    FrameSettings a = fs, b = fs;
    b.camera.position_m.x += 0.5;
    const auto ra = render(a);
    const auto rb = render(b);
    testing::saveForInspection(std::string("materials-shimmer-") + std::string(kMaterialModeNames[int(mode)]),
                               ra, kW, kH);
    return testing::changeOverContrast(ra, rb, kW, 45, 80);
  };
  const double plain = changeOverContrast(MaterialMode::Texture);
  const double splat = changeOverContrast(MaterialMode::Splat);
  RecordProperty("distant_change_over_contrast_texture", std::to_string(plain));
  RecordProperty("distant_change_over_contrast_splat", std::to_string(splat));
  EXPECT_LT(splat, 0.35) << "texture mode: " << plain;
}

TEST_F(MaterialsGLTest, TheLightMapRebakesWhenTheSunMovesAndOnlyThen) {
  FrameSettings fs = groundFrame(scene.field);
  fs.camera.position_m.y += 300.0;
  fs.camera.pitch_deg = -20.0;
  fs.lighting = TerrainLightingModel::LightMap;
  const auto morning = render(fs);
  const int bakes = scene.renderer->materials().lightMapBakes();
  EXPECT_GE(bakes, 1);
  (void)render(fs);
  EXPECT_EQ(scene.renderer->materials().lightMapBakes(), bakes);  // the same sun: no rebake
  fs.sunDirection = directionFromAngles(250, 10);
  const auto evening = render(fs);
  EXPECT_GT(scene.renderer->materials().lightMapBakes(), bakes);
  double changed = 0.0;
  for (std::size_t k = 0; k < morning.size(); ++k) changed += std::abs(int(morning[k]) - int(evening[k]));
  EXPECT_GT(changed / double(morning.size()), 3.0);  // the picture follows the new sun
}

}  // namespace
}  // namespace krajina::gl
