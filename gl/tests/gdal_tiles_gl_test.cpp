// A mosaic streamed in tiles (core/gdal_tiles.h) renders as the same data loaded whole: a VRT of four
// unequal pieces of the real DEM fixture jacksboro_3s.tif, streamed through the tile cache into a window of
// 4 × 4 tiles of 129 samples (cut at the raster's last sample) and drawn with CDLOD, against the fixture
// loaded whole (loadHeightmap) and drawn with CDLOD, at 320×180 from the fixture's first view. Tolerance: no
// channel differs by more than 2 (expected: none differs at all, the fields are equal bit for bit).
#ifdef KRAJINA_HAVE_GDAL

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gl_test_support.h"
#include "krajina/core/first_view.h"
#include "krajina/core/gdal_tiles.h"
#include "krajina/core/heightmap_io.h"
#include "krajina/core/materials.h"
#include "krajina/core/sun.h"
#include "krajina/core/tile_bakes.h"
#include "krajina/core/tile_window.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"

namespace krajina::gl {
namespace {

namespace fs = std::filesystem;

const std::string kFixture = std::string(KRAJINA_TEST_DATA_DIR) + "/jacksboro_3s.tif";

// The fixture (403 × 344) as a VRT of four pieces cut at column 150 and row 211, each its own source.
std::string writeMosaic(const fs::path& dir) {
  const std::string vrt = (dir / "mosaic.vrt").string();
  std::ofstream out(vrt);
  out << "<VRTDataset rasterXSize=\"403\" rasterYSize=\"344\"><SRS>EPSG:4326</SRS>\n"
         "<GeoTransform>-8.4413749999999993e+01, 8.3333333333331593e-04, 0, 3.6732916666666668e+01, 0, "
         "-8.3333333333333968e-04</GeoTransform>\n<VRTRasterBand dataType=\"Int16\" band=\"1\">\n";
  const int cols[] = {0, 150, 403}, rows[] = {0, 211, 344};
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) {
      const int x = cols[c], y = rows[r], w = cols[c + 1] - x, h = rows[r + 1] - y;
      out << "<SimpleSource><SourceFilename relativeToVRT=\"0\">" << kFixture
          << "</SourceFilename><SourceBand>1</SourceBand><SrcRect xOff=\"" << x << "\" yOff=\"" << y
          << "\" xSize=\"" << w << "\" ySize=\"" << h << "\"/><DstRect xOff=\"" << x << "\" yOff=\"" << y
          << "\" xSize=\"" << w << "\" ySize=\"" << h << "\"/></SimpleSource>\n";
    }
  }
  out << "</VRTRasterBand></VRTDataset>\n";
  return vrt;
}

std::shared_ptr<LodMethod> cdlod(const Heightfield& field) {
  auto made = makeLodMethod("cdlod");
  EXPECT_TRUE(made);
  std::shared_ptr<LodMethod> method(std::move(*made));
  EXPECT_TRUE(method->build(field, {}));
  return method;
}

TEST(GdalTilesGLTest, AStreamedMosaicRendersAsTheRasterLoadedWhole) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const fs::path dir = fs::temp_directory_path() / ("krajina_gdal_tiles_gl_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string vrt = writeMosaic(dir);

  auto whole = loadHeightmap(kFixture);
  ASSERT_TRUE(whole) << whole.error().message;
  auto source = openGdalTileSource(vrt, {});
  ASSERT_TRUE(source) << source.error().message;
  EXPECT_EQ((*source)->info().sources, 1u);  // four pieces of one file
  TileCacheOptions co;
  co.capacityBytes = std::size_t(64) << 20;
  auto cache = TileCache::create(std::shared_ptr<const TileSource>(std::move(*source)), co);
  ASSERT_TRUE(cache) << cache.error().message;
  TileWindowOptions wo;
  wo.tiles = 4;
  wo.prefetch = 1;
  auto window = TileWindow::create(**cache, wo, [](const WindowContents& w) -> Result<std::shared_ptr<void>> {
    return std::shared_ptr<void>(cdlod(*w.field));
  });
  ASSERT_TRUE(window) << window.error().message;
  ASSERT_TRUE((*window)->fill({18000.0, 16000.0}));
  const WindowContents& streamed = (*window)->current();
  ASSERT_EQ(streamed.field->width(), 403);
  ASSERT_EQ(streamed.field->height(), 344);

  RendererOptions o;
  o.ambientOcclusion = false;
  o.materials.rules = rulesForRelief(whole->field.minHeight(), whole->field.maxHeight());
  o.materials.layerSize = 64;
  FrameSettings fs;
  fs.camera = firstView(whole->field).camera;
  fs.sunDirection = directionFromAngles(135, 35);
  fs.terrainShadows = TerrainShadows::Off;
  fs.ambientOcclusion = false;
  RenderTarget target(fs.width_px, fs.height_px);
  ASSERT_EQ(fs.width_px, 320);
  const auto frame = [&](const Heightfield& field, const std::shared_ptr<LodMethod>& method) {
    auto renderer = Renderer::create(field, *method, o);
    EXPECT_TRUE(renderer) << renderer.error().message;
    DrawList list;
    method->select(View::fromCamera(fs.camera, fs.width_px, fs.height_px), 1.0f, list);
    return testing::renderRgb(**renderer, target, fs, list);
  };
  const auto a = frame(*streamed.field, std::static_pointer_cast<LodMethod>(streamed.prepared));
  const auto b = frame(whole->field, cdlod(whole->field));
  testing::saveForInspection("gdal_tiles_streamed", a, fs.width_px, fs.height_px);
  testing::saveForInspection("gdal_tiles_whole", b, fs.width_px, fs.height_px);
  ASSERT_EQ(a.size(), b.size());
  int differing = 0, exact = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    differing += std::abs(int(a[k]) - int(b[k])) > 2;
    exact += a[k] == b[k];
  }
  EXPECT_EQ(differing, 0);
  EXPECT_EQ(exact, int(a.size()));
  // The frame shows terrain (not a sky- or clear-coloured frame that would match anyway).
  int varied = 0;
  for (std::size_t k = 3; k < a.size(); k += 3) varied += a[k] != a[k - 3];
  EXPECT_GT(varied, int(a.size() / 3 / 4));
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
  fs::remove_all(dir);
}

// With ambient occlusion and exact shadows on, as `--tiles` draws by default: the tiles' sky visibility,
// baked per tile over a 64-sample border (core/tile_bakes.h), against the whole raster's own bake, and the
// sweep over the window (the whole raster: it fits) against the whole load's. Tolerance: at most 0.5 % of
// the channels differ by more than 2, none by more than 8 (the AO differs by at most 0.009 where a far
// horizon lies beyond the border). The same frame without AO, or without shadows, differs from the whole
// load's by far more (the check that both are drawn).
TEST(GdalTilesGLTest, WithAoAndShadowsTheMosaicRendersAsTheRasterLoadedWhole) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const fs::path dir = fs::temp_directory_path() / ("krajina_gdal_tiles_gl_ao_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string vrt = writeMosaic(dir);
  auto whole = loadHeightmap(kFixture);
  ASSERT_TRUE(whole) << whole.error().message;
  GdalTileOptions g;
  g.border = 64;
  auto source = openGdalTileSource(vrt, g);
  ASSERT_TRUE(source) << source.error().message;
  auto baked = withSkyVisibility(std::shared_ptr<const TileSource>(std::move(*source)), {64, 1, 16});
  ASSERT_TRUE(baked) << baked.error().message;
  TileCacheOptions co;
  co.capacityBytes = std::size_t(64) << 20;
  auto cache = TileCache::create(*baked, co);
  ASSERT_TRUE(cache) << cache.error().message;
  TileWindowOptions wo;
  wo.tiles = 4;
  wo.prefetch = 1;
  auto window = TileWindow::create(**cache, wo, [](const WindowContents& w) -> Result<std::shared_ptr<void>> {
    return std::shared_ptr<void>(cdlod(*w.field));
  });
  ASSERT_TRUE(window) << window.error().message;
  ASSERT_TRUE((*window)->fill({18000.0, 16000.0}));
  const WindowContents& streamed = (*window)->current();
  ASSERT_EQ(streamed.field->width(), 403);
  ASSERT_TRUE(streamed.skyVisibility);

  RendererOptions o;
  o.materials.rules = rulesForRelief(whole->field.minHeight(), whole->field.maxHeight());
  o.materials.layerSize = 64;
  FrameSettings fs;
  fs.camera = firstView(whole->field).camera;
  fs.sunDirection = directionFromAngles(225, 18);  // low from the south-west: long shadows
  fs.terrainShadows = TerrainShadows::Exact;
  fs.ambientOcclusion = true;
  RenderTarget target(fs.width_px, fs.height_px);
  const auto frame = [&](const Heightfield& field, const std::shared_ptr<LodMethod>& method,
                         std::shared_ptr<const std::vector<float>> sky, const FrameSettings& f) {
    RendererOptions ro = o;
    ro.skyVisibility = std::move(sky);
    auto renderer = Renderer::create(field, *method, ro);
    EXPECT_TRUE(renderer) << renderer.error().message;
    EXPECT_EQ((*renderer)->lighting().skyVisibilityBakes(), ro.skyVisibility ? 0 : 1);
    DrawList list;
    method->select(View::fromCamera(f.camera, f.width_px, f.height_px), 1.0f, list);
    return testing::renderRgb(**renderer, target, f, list);
  };
  const auto method = std::static_pointer_cast<LodMethod>(streamed.prepared);
  const auto a = frame(*streamed.field, method, streamed.skyVisibility, fs);
  const auto whole_method = cdlod(whole->field);
  const auto b = frame(whole->field, whole_method, nullptr, fs);
  testing::saveForInspection("gdal_tiles_lit_streamed", a, fs.width_px, fs.height_px);
  testing::saveForInspection("gdal_tiles_lit_whole", b, fs.width_px, fs.height_px);
  const auto compare = [](const std::vector<std::uint8_t>& x, const std::vector<std::uint8_t>& y) {
    int over2 = 0, worst = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const int d = std::abs(int(x[k]) - int(y[k]));
      over2 += d > 2;
      worst = std::max(worst, d);
    }
    return std::pair(over2, worst);
  };
  const auto [over2, worst] = compare(a, b);
  std::fprintf(stderr, "tiles with AO and shadows against the whole load: %d channels > 2, max %d\n", over2,
               worst);
  EXPECT_LE(over2, int(a.size() / 200));
  EXPECT_LE(worst, 8);
  FrameSettings no_ao = fs;
  no_ao.ambientOcclusion = false;
  const auto unoccluded = frame(*streamed.field, method, streamed.skyVisibility, no_ao);
  int changed = 0;  // AO darkens the ambient part only: a few levels in the valleys of this gentle relief
  for (std::size_t k = 0; k < a.size(); ++k) changed += unoccluded[k] != b[k];
  std::fprintf(stderr, "without AO: %d channels differ from the whole load's, %d by more than 2\n", changed,
               compare(unoccluded, b).first);
  EXPECT_GT(changed, int(a.size() / 10));
  FrameSettings no_shadows = fs;
  no_shadows.terrainShadows = TerrainShadows::Off;
  EXPECT_GT(compare(frame(*streamed.field, method, streamed.skyVisibility, no_shadows), b).first,
            int(a.size() / 50));
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace krajina::gl

#endif  // KRAJINA_HAVE_GDAL
