// The GDAL tile source (core/gdal_tiles.h): mosaics made at test time from the real DEM fixture
// jacksboro_3s.tif (split with GDALTranslate into GeoTIFF pieces of unequal sizes + a VRT) and from SRTM .hgt
// tiles written with GDAL's SRTMHGT driver, and a COG; the streamed windows equal the same raster loaded
// whole bit for bit; the cache never exceeds its cap while a window flies over a mosaic 5× larger than the
// cap; bad input.
#ifdef KRAJINA_HAVE_GDAL

#include <fmt/format.h>
#include <gdal/cpl_string.h>
#include <gdal/gdal.h>
#include <gdal/gdal_utils.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "krajina/core/gdal_tiles.h"
#include "krajina/core/heightmap_io.h"
#include "krajina/core/sky_visibility.h"
#include "krajina/core/tile_bakes.h"
#include "krajina/core/tile_cache.h"
#include "krajina/core/tile_window.h"
#include "test_support.h"

namespace krajina {
namespace {

using testing::TempDir;
namespace fs = std::filesystem;

const std::string kJacksboro = std::string(KRAJINA_TEST_DATA_DIR) + "/jacksboro_3s.tif";

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// gdal_translate -srcwin x y w h [-of format] src dst
void translate(const std::string& src, const std::string& dst, std::vector<std::string> args) {
  GDALAllRegister();
  GDALDatasetH in = GDALOpen(src.c_str(), GA_ReadOnly);
  ASSERT_NE(in, nullptr) << src;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  GDALTranslateOptions* o = GDALTranslateOptionsNew(argv.data(), nullptr);
  ASSERT_NE(o, nullptr);
  GDALDatasetH out = GDALTranslate(dst.c_str(), in, o, nullptr);
  GDALTranslateOptionsFree(o);
  ASSERT_NE(out, nullptr) << dst;
  GDALClose(out);
  GDALClose(in);
}

void crop(const std::string& src, const std::string& dst, int x, int y, int w, int h) {
  translate(src, dst,
            {"-srcwin", std::to_string(x), std::to_string(y), std::to_string(w), std::to_string(h)});
}

void writeVrt(const std::string& dst, const std::vector<std::string>& files) {
  std::vector<const char*> names;
  for (const std::string& f : files) names.push_back(f.c_str());
  int usage = 0;
  GDALDatasetH vrt = GDALBuildVRT(dst.c_str(), int(names.size()), nullptr, names.data(), nullptr, &usage);
  ASSERT_NE(vrt, nullptr) << dst;
  GDALClose(vrt);
}

// `src` (w × h from its (0, 0)) as a VRT of pieces cut at the given columns and rows (unequal, crossing the
// tile grid anywhere).
std::string splitIntoMosaic(const std::string& src, const fs::path& dir, const std::vector<int>& cols,
                            const std::vector<int>& rows) {
  std::vector<std::string> pieces;
  for (std::size_t r = 0; r + 1 < rows.size(); ++r) {
    for (std::size_t c = 0; c + 1 < cols.size(); ++c) {
      const std::string piece = (dir / fmt::format("piece_{}_{}.tif", r, c)).string();
      crop(src, piece, cols[c], rows[r], cols[c + 1] - cols[c], rows[r + 1] - rows[r]);
      pieces.push_back(piece);
    }
  }
  const std::string vrt = (dir / "mosaic.vrt").string();
  writeVrt(vrt, pieces);
  return vrt;
}

std::shared_ptr<GdalTileSource> open(const std::string& path, int samples) {
  GdalTileOptions o;
  o.samples = samples;
  auto made = openGdalTileSource(path, o);
  EXPECT_TRUE(made) << (made ? "" : made.error().message);
  return made ? std::shared_ptr<GdalTileSource>(std::move(*made)) : nullptr;
}

// The window's field equals the whole field's rectangle under it, bit for bit.
// A cache of `capacity_tiles` tiles over `source` and a window of tiles² with one tile of prefetch (the
// window reads the cache: it is declared after it).
struct StreamedWindow {
  std::unique_ptr<TileCache> cache;
  std::unique_ptr<TileWindow> window;
};
StreamedWindow streamedWindow(const std::shared_ptr<GdalTileSource>& source, std::size_t capacity_tiles,
                              int tiles) {
  StreamedWindow w;
  TileCacheOptions co;
  co.capacityBytes = capacity_tiles * source->layout().tileBytes();
  auto cache = TileCache::create(source, co);
  EXPECT_TRUE(cache);
  if (!cache) return w;
  w.cache = std::move(*cache);
  TileWindowOptions wo;
  wo.tiles = tiles;
  wo.prefetch = 1;
  auto window = TileWindow::create(*w.cache, wo);
  EXPECT_TRUE(window);
  if (window) w.window = std::move(*window);
  return w;
}

void expectWindowIsWhole(const WindowContents& w, const Heightfield& whole, int samples) {
  const int i0 = int(w.first.x) * (samples - 1), j0 = int(w.first.z) * (samples - 1);
  int differ = 0, compared = 0;
  for (int j = 0; j < w.field->height(); ++j) {
    for (int i = 0; i < w.field->width(); ++i) {
      const int gi = std::min(i0 + i, whole.width() - 1), gj = std::min(j0 + j, whole.height() - 1);
      const float a = w.field->at(i, j), b = whole.at(gi, gj);
      differ += std::memcmp(&a, &b, sizeof(float)) != 0;
      ++compared;
    }
  }
  EXPECT_EQ(differ, 0) << "of " << compared << " samples, window at tile (" << w.first.x << ", " << w.first.z
                       << ")";
}

TEST(GdalTilesTest, AVrtMosaicStreamsTheSameHeightsAsTheRasterLoadedWhole) {
  TempDir dir;
  const std::string whole_tif = (dir.path() / "whole.tif").string();
  crop(kJacksboro, whole_tif, 40, 30, 257, 257);
  const std::string vrt = splitIntoMosaic(whole_tif, dir.path(), {0, 90, 170, 257}, {0, 61, 200, 257});
  auto whole = loadHeightmap(whole_tif);
  ASSERT_TRUE(whole) << whole.error().message;

  auto source = open(vrt, 65);
  ASSERT_TRUE(source);
  EXPECT_EQ(source->info().width, 257);
  EXPECT_EQ(source->info().format, "gdal:VRT");
  EXPECT_EQ(source->info().sources, 9u);
  EXPECT_EQ(source->layout().spacing_m, whole->field.spacing());  // the same geotransform and CRS → spacing
  const auto cov = source->coverage(0);
  ASSERT_TRUE(cov);
  EXPECT_EQ(cov->x1, 4);
  EXPECT_EQ(cov->z1, 4);
  EXPECT_NEAR(source->info().minHeight_m, whole->field.minHeight(), 1e-3);
  EXPECT_NEAR(source->info().maxHeight_m, whole->field.maxHeight(), 1e-3);

  TileCacheOptions co;
  co.threads = 2;  // two loaders, two dataset handles
  co.capacityBytes = std::size_t(64) * source->layout().tileBytes();
  auto cache = TileCache::create(source, co);
  ASSERT_TRUE(cache);
  TileWindowOptions wo;
  wo.tiles = 4;
  wo.prefetch = 1;
  auto window = TileWindow::create(**cache, wo);
  ASSERT_TRUE(window);
  // The camera anywhere: the window stays over the raster, which it covers exactly.
  ASSERT_TRUE((*window)->fill({5000.0, -300.0}));
  const WindowContents& w = (*window)->current();
  EXPECT_EQ(w.first.x, 0);
  EXPECT_EQ(w.first.z, 0);
  ASSERT_EQ(w.field->width(), whole->field.width());
  ASSERT_EQ(w.field->height(), whole->field.height());
  EXPECT_EQ(w.field->spacing(), whole->field.spacing());
  EXPECT_EQ(std::memcmp(w.field->heights().data(), whole->field.heights().data(),
                        whole->field.heights().size() * sizeof(float)),
            0);
  // No prefetch beyond the raster: only its 16 tiles were loaded.
  EXPECT_EQ((*cache)->stats().loaded, 16u);
  EXPECT_EQ((*cache)->stats().failed, 0u);
}

// --nodata hole under --tiles: with keepVoids every tile carries the voids it read (before the per-tile
// fill), tiles without voids an all-clear mask, and the windows' masks (255 where void) equal the whole
// load's voidMask under them, across tile seams (the 120 × 80 NoData block spans tiles 2..4 × 2..3 of 65),
// for windows at several places; the tiles' bytes include the mask, and the cache's cap holds them.
TEST(GdalTilesTest, EachTileCarriesItsVoidsIntoTheWindowsMask) {
  TempDir dir;
  const std::string vrt = (dir.path() / "hole.vrt").string();
  {
    std::ofstream out(vrt);
    out << "<VRTDataset rasterXSize=\"403\" rasterYSize=\"344\"><VRTRasterBand dataType=\"Int16\" band=\"1\">"
        << "<NoDataValue>-32768</NoDataValue>";
    const int pieces[4][4] = {{0, 0, 403, 130}, {0, 130, 150, 80}, {270, 130, 133, 80}, {0, 210, 403, 134}};
    for (const auto& p : pieces)
      out << fmt::format(
          "<SimpleSource><SourceFilename relativeToVRT=\"0\">{}</SourceFilename><SourceBand>1</SourceBand>"
          "<SrcRect xOff=\"{}\" yOff=\"{}\" xSize=\"{}\" ySize=\"{}\"/><DstRect xOff=\"{}\" yOff=\"{}\" "
          "xSize=\"{}\" ySize=\"{}\"/></SimpleSource>",
          kJacksboro, p[0], p[1], p[2], p[3], p[0], p[1], p[2], p[3]);
    out << "</VRTRasterBand></VRTDataset>";
  }
  LoadOptions lo;
  lo.keepVoidMask = true;
  auto whole = loadHeightmap(vrt, lo);
  ASSERT_TRUE(whole) << whole.error().message;
  ASSERT_EQ(whole->voidMask.size(), whole->field.sampleCount());
  GdalTileOptions o;
  o.samples = 65;
  o.keepVoids = true;
  auto made = openGdalTileSource(vrt, o);
  ASSERT_TRUE(made) << made.error().message;
  std::shared_ptr<GdalTileSource> source(std::move(*made));
  EXPECT_TRUE(source->layout().voidMasks);
  EXPECT_EQ(source->layout().tileBytes(), std::size_t(67 * 67 * 5));
  auto plain_tile = source->load({0, 0, 0});
  ASSERT_TRUE(plain_tile);
  EXPECT_EQ(plain_tile->voids, std::vector<std::uint8_t>(67 * 67, 0));
  EXPECT_EQ(plain_tile->bytes(), source->layout().tileBytes());

  StreamedWindow streamed = streamedWindow(source, 40, 4);
  ASSERT_TRUE(streamed.window);
  auto* window = &streamed.window;  // as the Result the other tests hold: (*window)->
  auto* cache = &streamed.cache;
  const double tile = (*window)->tileExtent_m();
  std::size_t voids_seen = 0;
  for (const glm::dvec2 at :
       {glm::dvec2(0.0), glm::dvec2(3.2 * tile, 2.6 * tile), glm::dvec2(5.5 * tile, 4.5 * tile)}) {
    ASSERT_TRUE((*window)->fill(at));
    const WindowContents& w = (*window)->current();
    ASSERT_TRUE(w.voids);
    ASSERT_EQ(w.voids->size(), w.field->sampleCount());
    const int i0 = int(w.first.x) * 64, j0 = int(w.first.z) * 64;
    int differ = 0;
    for (int j = 0; j < w.field->height(); ++j) {
      for (int i = 0; i < w.field->width(); ++i) {
        const int gi = std::min(i0 + i, whole->field.width() - 1),
                  gj = std::min(j0 + j, whole->field.height() - 1);
        const std::uint8_t v = (*w.voids)[std::size_t(j) * std::size_t(w.field->width()) + std::size_t(i)];
        differ +=
            v != (whole->voidMask[std::size_t(gj) * std::size_t(whole->field.width()) + std::size_t(gi)] ? 255
                                                                                                         : 0);
        voids_seen += v != 0;
      }
    }
    EXPECT_EQ(differ, 0) << "window at tile (" << w.first.x << ", " << w.first.z << ")";
  }
  EXPECT_GT(voids_seen, 9600u);  // the block, in more than one window
  EXPECT_LE((*cache)->stats().peakBytes, (*cache)->capacityBytes());
}

TEST(GdalTilesTest, BordersAndTilesBeyondTheRasterRepeatItsEdge) {
  TempDir dir;
  const std::string vrt = splitIntoMosaic(kJacksboro, dir.path(), {0, 200, 403}, {0, 100, 344});
  auto whole = loadHeightmap(kJacksboro);
  ASSERT_TRUE(whole);
  auto source = open(vrt, 129);
  ASSERT_TRUE(source);
  const auto cov = source->coverage(0);
  ASSERT_TRUE(cov);
  EXPECT_EQ(cov->x1, 4);  // 402 / 128 → 4 tiles
  EXPECT_EQ(cov->z1, 3);  // 343 / 128 → 3 tiles
  for (const TileKey key : {TileKey{0, 0, 0}, TileKey{3, 2, 0}, TileKey{1, 1, 0}, TileKey{5, -1, 0}}) {
    auto tile = source->load(key);
    ASSERT_TRUE(tile) << tile.error().message;
    int differ = 0;
    for (int j = -1; j <= 129; ++j) {
      for (int i = -1; i <= 129; ++i) {
        const int gi = std::clamp(int(key.x) * 128 + i, 0, 402),
                  gj = std::clamp(int(key.z) * 128 + j, 0, 343);
        differ += tile->at(i, j) != whole->field.at(gi, gj);
      }
    }
    EXPECT_EQ(differ, 0) << describe(key);
  }
  // A window wider than the raster (4 × 4 tiles over 4 × 3) is cut at its last sample: the raster itself.
  StreamedWindow streamed = streamedWindow(source, 36, 4);
  ASSERT_TRUE(streamed.window);
  auto* window = &streamed.window;  // as the Result the other tests hold: (*window)->
  ASSERT_TRUE((*window)->fill({0.0, 0.0}));
  const Heightfield& field = *(*window)->current().field;
  ASSERT_EQ(field.width(), 403);
  ASSERT_EQ(field.height(), 344);
  EXPECT_EQ(std::memcmp(field.heights().data(), whole->field.heights().data(), field.bytes()), 0);
  EXPECT_EQ(field.minHeight(), whole->field.minHeight());

  auto level1 = source->load({0, 0, 1});
  ASSERT_FALSE(level1);
  EXPECT_TRUE(contains(level1.error().message, "levels 0..0"))
      << level1.error().message;  // GdalTileOptions::levels
}

// A Cloud-Optimized GeoTIFF (512² internal tiles, overviews) streams the same heights as the fixture.
TEST(GdalTilesTest, ACogStreamsTheSameHeightsAsTheFixture) {
  TempDir dir;
  const std::string cog = (dir.path() / "fixture_cog.tif").string();
  translate(kJacksboro, cog, {"-of", "COG", "-co", "BLOCKSIZE=128"});
  auto whole = loadHeightmap(kJacksboro);
  ASSERT_TRUE(whole);
  auto source = open(cog, 65);
  ASSERT_TRUE(source);
  EXPECT_EQ(source->info().format, "gdal:GTiff");
  EXPECT_EQ(source->layout().spacing_m, whole->field.spacing());
  for (const TileKey key : {TileKey{0, 0, 0}, TileKey{3, 2, 0}, TileKey{6, 5, 0}}) {
    auto tile = source->load(key);
    ASSERT_TRUE(tile) << tile.error().message;
    int differ = 0;
    for (int j = -1; j <= 65; ++j)
      for (int i = -1; i <= 65; ++i)
        differ += tile->at(i, j) != whole->field.at(std::clamp(int(key.x) * 64 + i, 0, 402),
                                                    std::clamp(int(key.z) * 64 + j, 0, 343));
    EXPECT_EQ(differ, 0) << describe(key);
  }
}

// A window of 3 × 3 tiles (+1 prefetch ring: 25 tiles) flies east and back over a mosaic of 13 × 11 tiles
// (143, 5.7× the cap): every window equals the whole raster under it, and the cache never holds more than
// its cap.
TEST(GdalTilesTest, TheCacheNeverExceedsItsCapFlyingOverALargerMosaic) {
  TempDir dir;
  const std::string vrt = splitIntoMosaic(kJacksboro, dir.path(), {0, 77, 250, 403}, {0, 150, 344});
  auto whole = loadHeightmap(kJacksboro);
  ASSERT_TRUE(whole);
  auto source = open(vrt, 33);
  ASSERT_TRUE(source);
  TileCacheOptions co;
  co.threads = 2;
  co.capacityBytes = 25 * source->layout().tileBytes() + 100;
  auto cache = TileCache::create(source, co);
  ASSERT_TRUE(cache);
  const std::size_t mosaic_tiles = 13 * 11;
  EXPECT_GT(mosaic_tiles * source->layout().tileBytes(), 5 * co.capacityBytes);
  TileWindowOptions wo;
  wo.tiles = 3;
  wo.prefetch = 1;
  auto window = TileWindow::create(**cache, wo);
  ASSERT_TRUE(window);
  const double extent = source->layout().tileExtent_m(0);
  const double z = 5.5 * extent;
  ASSERT_TRUE((*window)->fill({0.0, z}));
  expectWindowIsWhole((*window)->current(), whole->field, 33);
  int moves = 0;
  for (int step = 0; step < 60; ++step) {
    const double x = (step < 30 ? step : 60 - step) * 0.5 * extent;
    // update() never waits: let the loads and the window's worker finish between its calls.
    bool moved = (*window)->update({x, z});
    (*cache)->waitUntilIdle();
    moved = (*window)->update({x, z}) || moved;  // starts the move once the tiles are resident
    (*window)->waitForPending();
    moved = (*window)->update({x, z}) || moved;
    if (moved) {
      ++moves;
      expectWindowIsWhole((*window)->current(), whole->field, 33);
    }
    ASSERT_LE((*cache)->stats().residentBytes, co.capacityBytes);
  }
  const TileCacheStats s = (*cache)->stats();
  EXPECT_LE(s.peakBytes, co.capacityBytes);
  EXPECT_GT(s.evicted, 0u);
  EXPECT_EQ(s.failed, 0u);
  EXPECT_GE(moves, 15);
  EXPECT_FALSE((*window)->lastError()) << *(*window)->lastError();
}

// SRTM tiles: 1201² samples of 3", named by their south-west corner, neighbours sharing their edge rows.
double srtmHeight(int gi, int gj) {
  return std::round(600.0 + 400.0 * std::sin(gi / 97.0) * std::cos(gj / 131.0) + 0.25 * (gi % 7));
}

void writeHgt(const fs::path& dir, int lat, int lon, int tile_col, int tile_row, bool with_void) {
  GDALAllRegister();
  GDALDatasetH mem = GDALCreate(GDALGetDriverByName("MEM"), "", 1201, 1201, 1, GDT_Int16, nullptr);
  ASSERT_NE(mem, nullptr);
  double gt[6] = {lon - 0.5 / 1200.0, 1.0 / 1200.0, 0.0, lat + 1 + 0.5 / 1200.0, 0.0, -1.0 / 1200.0};
  GDALSetGeoTransform(mem, gt);
  GDALSetProjection(mem, "EPSG:4326");
  std::vector<std::int16_t> v(1201 * 1201);
  for (int j = 0; j < 1201; ++j)
    for (int i = 0; i < 1201; ++i) {
      const bool hole = with_void && i >= 500 && i < 520 && j >= 700 && j < 710;
      v[std::size_t(j) * 1201 + std::size_t(i)] =
          hole ? std::int16_t(-32768) : std::int16_t(srtmHeight(tile_col * 1200 + i, tile_row * 1200 + j));
    }
  GDALRasterBandH band = GDALGetRasterBand(mem, 1);
  GDALSetRasterNoDataValue(band, -32768);
  ASSERT_EQ(GDALRasterIO(band, GF_Write, 0, 0, 1201, 1201, v.data(), 1201, 1201, GDT_Int16, 0, 0), CE_None);
  const std::string name = fmt::format("{}{:02}{}{:03}.hgt", lat >= 0 ? 'N' : 'S', std::abs(lat),
                                       lon >= 0 ? 'E' : 'W', std::abs(lon));
  GDALDatasetH out = GDALCreateCopy(GDALGetDriverByName("SRTMHGT"), (dir / name).c_str(), mem, FALSE, nullptr,
                                    nullptr, nullptr);
  ASSERT_NE(out, nullptr) << name;
  GDALClose(out);
  GDALClose(mem);
}

TEST(GdalTilesTest, ADirectoryOfHgtTilesIsOneMosaic) {
  TempDir dir;
  // 2 × 2 tiles: N37W085 N37W084 above N36W085 N36W084; a void in N36W084.
  writeHgt(dir.path(), 37, -85, 0, 0, false);
  writeHgt(dir.path(), 37, -84, 1, 0, false);
  writeHgt(dir.path(), 36, -85, 0, 1, false);
  writeHgt(dir.path(), 36, -84, 1, 1, true);
  std::ofstream(dir.path() / "README.txt") << "not a tile";
  const auto before = std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator());

  auto source = open(dir.path().string(), 257);
  ASSERT_TRUE(source);
  EXPECT_EQ(source->info().width, 2401);
  EXPECT_EQ(source->info().height, 2401);
  EXPECT_EQ(source->info().sources, 4u);
  EXPECT_TRUE(contains(source->info().details, "geographic CRS")) << source->info().details;
  EXPECT_NEAR(source->layout().spacing_m, 92.5, 0.5);  // 3" N-S at 37° N
  // Nothing written beside the user's data.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), before);

  // Tiles across the .hgt seams hold the global samples exactly; the void is filled from around it.
  int differ = 0, checked = 0;
  for (const TileKey key : {TileKey{4, 4, 0}, TileKey{4, 5, 0}, TileKey{2, 5, 0}, TileKey{9, 9, 0}}) {
    auto tile = source->load(key);
    ASSERT_TRUE(tile) << tile.error().message;
    for (int j = -1; j <= 257; ++j) {
      for (int i = -1; i <= 257; ++i) {
        const int gi = std::clamp(int(key.x) * 256 + i, 0, 2400),
                  gj = std::clamp(int(key.z) * 256 + j, 0, 2400);
        const bool hole = gi >= 1700 && gi < 1720 && gj >= 1900 && gj < 1910;
        ASSERT_TRUE(std::isfinite(tile->at(i, j)));
        if (hole) {
          EXPECT_NEAR(tile->at(i, j), srtmHeight(gi, gj), 60.0);  // filled, near the surface around
        } else {
          differ += tile->at(i, j) != float(srtmHeight(gi, gj));
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(differ, 0) << "of " << checked;
}

// Ambient occlusion per tile (core/tile_bakes.h) on a mosaic of small tiles: a 250 × 230 crop of the DEM
// as a VRT of 9 pieces, tiles of 65 (4 × 4 hold it; the window is cut at its last sample), each tile's sky
// visibility baked over its tile and a border, against the bake of the same raster loaded whole. With a
// border wider than the raster (256) every horizon is inside each tile's patch, and the window's sky
// visibility is the whole bake's within the 16-bit storage's rounding (the world's edge is the patch's: cut
// at the raster's last sample, not its edge repeated). With --tiles' border (64 samples, 5.9 km here) the
// far horizons beyond it are missed: max 0.00067, mean 1.9e-5 measured, held to 0.002 and 1e-4. Without a
// border (each tile alone) max 0.029, mean 0.0009: the test's check that it can fail.
TEST(GdalTilesTest, SkyVisibilityBakedPerTileWithABorderIsTheWholeBakes) {
  TempDir dir;
  const std::string whole_tif = (dir.path() / "whole.tif").string();
  crop(kJacksboro, whole_tif, 70, 50, 250, 230);
  const std::string vrt = splitIntoMosaic(whole_tif, dir.path(), {0, 77, 160, 250}, {0, 100, 130, 230});
  auto whole = loadHeightmap(whole_tif);
  ASSERT_TRUE(whole) << whole.error().message;
  std::vector<float> whole_sky(whole->field.sampleCount());
  computeSkyVisibility(whole->field, {16, 0}, whole_sky);

  const auto window_sky = [&](int border) {
    GdalTileOptions o;
    o.samples = 65;
    o.border = border;
    auto raster = openGdalTileSource(vrt, o);
    EXPECT_TRUE(raster);
    auto baked = withSkyVisibility(std::shared_ptr<const TileSource>(std::move(*raster)), {border, 1, 16});
    EXPECT_TRUE(baked) << baked.error().message;
    TileCacheOptions co;
    co.capacityBytes = std::size_t(36) * (*baked)->layout().tileBytes();
    auto cache = TileCache::create(*baked, co);
    EXPECT_TRUE(cache);
    TileWindowOptions wo;
    wo.tiles = 4;
    wo.prefetch = 1;
    auto window = TileWindow::create(**cache, wo);
    EXPECT_TRUE(window);
    EXPECT_TRUE((*window)->fill({0.0, 0.0}));
    const WindowContents w = (*window)->current();
    EXPECT_EQ(w.field->width(), 250);
    EXPECT_EQ(w.field->height(), 230);
    EXPECT_TRUE(w.skyVisibility);
    double max = 0.0, mean = 0.0;
    for (std::size_t k = 0; k < whole_sky.size(); ++k) {
      const double e = std::abs(double((*w.skyVisibility)[k]) - double(whole_sky[k]));
      max = std::max(max, e);
      mean += e;
    }
    return std::pair(max, mean / double(whole_sky.size()));
  };
  const auto [wide_max, wide_mean] = window_sky(256);
  EXPECT_LE(wide_max, 1.0 / 65535.0) << wide_mean;
  const auto [max, mean] = window_sky(64);
  RecordProperty("border_64_max", std::to_string(max));
  RecordProperty("border_64_mean", std::to_string(mean));
  EXPECT_LT(max, 0.002);
  EXPECT_LT(mean, 1e-4);
  const auto [alone_max, alone_mean] = window_sky(1);
  std::fprintf(stderr, "border 256: max %.6f; 64: max %.5f mean %.6f; 1: max %.5f mean %.6f\n", wide_max, max,
               mean, alone_max, alone_mean);
  EXPECT_GT(alone_max, 0.01);
  EXPECT_GT(alone_mean, 10.0 * mean);
}

TEST(GdalTilesTest, BadInputIsOneClearError) {
  TempDir dir;
  const auto error = [](const std::string& path) {
    auto made = openGdalTileSource(path, {});
    EXPECT_FALSE(made) << path;
    return made ? std::string() : made.error().message;
  };
  const std::string missing = (dir.path() / "nope.vrt").string();
  EXPECT_TRUE(contains(error(missing), "nope.vrt: no such file")) << error(missing);

  const fs::path empty = dir.path() / "empty";
  fs::create_directory(empty);
  EXPECT_TRUE(contains(error(empty.string()), "no data at all")) << error(empty.string());

  // A VRT naming a piece that was deleted.
  const fs::path m = dir.path() / "m";
  fs::create_directory(m);
  const std::string vrt = splitIntoMosaic(kJacksboro, m, {0, 200, 403}, {0, 344});
  fs::remove(m / "piece_0_1.tif");
  const std::string e = error(vrt);
  EXPECT_TRUE(contains(e, "mosaic.vrt: the VRT names a source that does not exist")) << e;
  EXPECT_TRUE(contains(e, "piece_0_1.tif")) << e;

  // A directory of tiles with different pixel sizes.
  const fs::path mixed = dir.path() / "mixed";
  fs::create_directory(mixed);
  crop(kJacksboro, (mixed / "a.tif").string(), 0, 0, 100, 100);
  translate(kJacksboro, (mixed / "b.tif").string(),
            {"-srcwin", "100", "0", "100", "100", "-outsize", "50", "50"});
  const std::string mx = error(mixed.string());
  EXPECT_TRUE(contains(mx, "mismatched spacing")) << mx;
  EXPECT_TRUE(contains(mx, "a.tif") && contains(mx, "b.tif")) << mx;

  // A raster with every sample NoData.
  const std::string nodata = (dir.path() / "nodata.tif").string();
  translate(kJacksboro, nodata,
            {"-srcwin", "0", "0", "64", "64", "-scale", "0", "2000", "-7", "-7", "-a_nodata", "-7"});
  EXPECT_TRUE(contains(error(nodata), "no data at all")) << error(nodata);

  // Not a raster.
  const std::string text = (dir.path() / "notes.vrt").string();
  std::ofstream(text) << "hello";
  EXPECT_TRUE(contains(error(text), "notes.vrt: GDAL cannot open it")) << error(text);

  GdalTileOptions bad;
  bad.samples = 100;
  auto made = openGdalTileSource(kJacksboro, bad);
  ASSERT_FALSE(made);
  EXPECT_TRUE(contains(made.error().message, "2^n + 1")) << made.error().message;
}

}  // namespace
}  // namespace krajina

#endif  // KRAJINA_HAVE_GDAL
