// The first view of large-extent DEMs (issue 16 item 1): the default render — first_view.h's camera, fog and
// aerial-perspective rules, the physical sky — shows terrain over most of the frame, with contrast. The same
// measures on the former defaults (the camera above the south edge pitched −12°, fog 8·10⁻⁵ /m, physical
// aerial perspective) fail on the 290 km map: the uniform haze the issue describes.
//
// Maps: a generated 1201² grid at 92.6 m (111 km, 259–6136 m: the extent and relief of a 3" SRTM tile of the
// Everest area), and, with GDAL, the real DEMs in core/tests/data (README there: a 3" USGS DEM, 37 km, and a
// 2' topography/bathymetry grid of the Pacific North-West, 290 km).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gl_test_support.h"
#include "krajina/core/first_view.h"
#include "krajina/core/generator.h"
#include "krajina/core/heightmap_io.h"
#include "krajina/core/sun.h"
#include "krajina/core/views.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"

namespace krajina::gl {
namespace {

struct FrameMeasure {
  double terrain_fraction = 0.0;  // pixels that differ from the frame with nothing drawn
  double luma_stddev = 0.0;       // over those pixels, in 8-bit units
};

double luma(const std::vector<std::uint8_t>& img, std::size_t k) {
  return 0.2126 * img[k] + 0.7152 * img[k + 1] + 0.0722 * img[k + 2];
}

FrameMeasure measure(testing::ReferenceScene& scene, FrameSettings fs) {
  RenderTarget target(fs.width_px, fs.height_px);
  // Which pixels are terrain: the frame without the sky, against the same frame with nothing in it.
  FrameSettings bare = fs;
  bare.drawSky = false;
  bare.clearColor = {1.0f, 0.0f, 1.0f};
  const auto empty = testing::renderRgb(*scene.renderer, target, bare, DrawList{});
  const auto with_terrain = testing::renderRgb(*scene.renderer, target, bare, scene.select(fs));
  const auto img = testing::renderRgb(*scene.renderer, target, fs, scene.select(fs));
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k + 2 < img.size(); k += 3) {
    if (empty[k] == with_terrain[k] && empty[k + 1] == with_terrain[k + 1] &&
        empty[k + 2] == with_terrain[k + 2])
      continue;
    const double y = luma(img, k);
    sum += y, sum2 += y * y, ++n;
  }
  FrameMeasure m;
  m.terrain_fraction = double(n) / double(img.size() / 3);
  if (n > 1)
    m.luma_stddev = std::sqrt(std::max(0.0, sum2 / double(n) - (sum / double(n)) * (sum / double(n))));
  return m;
}

FrameSettings defaults(const Heightfield& field) {
  FrameSettings fs;
  fs.width_px = 320;
  fs.height_px = 180;
  fs.camera = firstView(field, double(fs.width_px) / fs.height_px).camera;
  fs.fogDensity_per_m = fogDensityForExtent(field);
  fs.aerialDistanceScale = aerialDistanceScaleForExtent(field);
  fs.sunDirection = directionFromAngles(135, 35);
  return fs;
}

// The criteria: terrain over 80 % of the frame, and relief and shading that show (a luma spread of 16/255
// separates shaded slopes from haze: the new defaults give 25–57, the former ones 12 on the 290 km map).
constexpr double kMinTerrainFraction = 0.8;
constexpr double kMinLumaStddev = 16.0;

void expectGoodFirstView(const std::string& name, Heightfield field) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(std::move(field));
  ASSERT_TRUE(scene.ok());
  const FrameSettings fs = defaults(scene.field);
  const FrameMeasure m = measure(scene, fs);
  RenderTarget target(fs.width_px, fs.height_px);
  testing::saveForInspection("first_view_" + name,
                             testing::renderRgb(*scene.renderer, target, fs, scene.select(fs)), fs.width_px,
                             fs.height_px);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
  EXPECT_GE(m.terrain_fraction, kMinTerrainFraction) << name;
  EXPECT_GE(m.luma_stddev, kMinLumaStddev) << name;
  ::testing::Test::RecordProperty(name + "_terrain_fraction", std::to_string(m.terrain_fraction));
  ::testing::Test::RecordProperty(name + "_luma_stddev", std::to_string(m.luma_stddev));
  std::printf("%s: terrain %.3f of the frame, luma stddev %.1f\n", name.c_str(), m.terrain_fraction,
              m.luma_stddev);
}

TEST(FirstViewGLTest, GeneratedSrtmSizedTileShowsTerrainWithContrast) {
  GeneratorOptions g;
  g.size = 1201;
  g.spacing_m = 92.6f;
  g.heightRange_m = 6136.0f - 259.0f;
  g.erosion = false;
  auto field = generateTerrain(g);
  ASSERT_TRUE(field.ok()) << field.error().message;
  for (float& h : field->heights()) h += 259.0f;
  field->updateRange();
  expectGoodFirstView("generated_111km", std::move(*field));
}

#ifdef KRAJINA_HAVE_GDAL
Heightfield fixture(const std::string& name) {
  auto loaded = loadHeightmap(std::string(KRAJINA_TEST_DATA_DIR) + "/" + name);
  EXPECT_TRUE(loaded.ok()) << (loaded.ok() ? "" : loaded.error().message);
  return loaded.ok() ? std::move(loaded->field) : Heightfield();
}

TEST(FirstViewGLTest, RealDemsShowTerrainWithContrast) {
  expectGoodFirstView("jacksboro_37km", fixture("jacksboro_3s.tif"));
  expectGoodFirstView("topobathy_290km", fixture("topobathy_2m.tif"));
}

TEST(FirstViewGLTest, TheFormerDefaultsFailTheSameMeasureOnTheLargeMap) {
  testing::context();
  testing::ReferenceScene scene(fixture("topobathy_2m.tif"));
  ASSERT_TRUE(scene.ok());
  FrameSettings fs = defaults(scene.field);
  fs.camera = defaultCamera(scene.field);
  fs.fogDensity_per_m = 8e-5;
  fs.aerialDistanceScale = 1.0;
  const FrameMeasure m = measure(scene, fs);
  std::printf("former defaults: terrain %.3f, luma stddev %.1f\n", m.terrain_fraction, m.luma_stddev);
  EXPECT_LT(m.terrain_fraction, kMinTerrainFraction);
  EXPECT_LT(m.luma_stddev, kMinLumaStddev);
}
#endif

}  // namespace
}  // namespace krajina::gl
