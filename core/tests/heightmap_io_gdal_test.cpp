// Heightmap I/O through GDAL: GeoTIFFs made at test time with the GDAL API (projected EPSG:32633 and
// geographic EPSG:4326, NoData), an Esri ASCII grid, bad files; and GDAL's libpng reading
// saveHeightmapPng16's output. Only built with KRAJINA_HAVE_GDAL. The test target has no GDAL include path of
// its own, hence <gdal/...>.
#ifdef KRAJINA_HAVE_GDAL

#include <fmt/format.h>
#include <gdal/cpl_conv.h>
#include <gdal/gdal.h>
#include <gdal/ogr_srs_api.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "krajina/core/heightmap_io.h"
#include "test_support.h"

namespace krajina {
namespace {

using testing::Bytes;
using testing::TempDir;
using testing::writeBytes;

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct TiffSpec {
  int width = 0;
  int height = 0;
  GDALDataType type = GDT_Float32;
  std::vector<double> values;  // row-major
  std::optional<std::array<double, 6>> geotransform;
  int epsg = 0;  // 0: no CRS
  std::optional<double> nodata;
  std::optional<double> scale;
};

void writeGeoTiff(const std::string& path, const TiffSpec& spec) {
  GDALAllRegister();
  GDALDriverH driver = GDALGetDriverByName("GTiff");
  ASSERT_NE(driver, nullptr);
  GDALDatasetH ds = GDALCreate(driver, path.c_str(), spec.width, spec.height, 1, spec.type, nullptr);
  ASSERT_NE(ds, nullptr) << path;
  if (spec.geotransform) {
    std::array<double, 6> gt = *spec.geotransform;
    ASSERT_EQ(GDALSetGeoTransform(ds, gt.data()), CE_None);
  }
  if (spec.epsg != 0) {
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    ASSERT_EQ(OSRImportFromEPSG(srs, spec.epsg), OGRERR_NONE);
    ASSERT_EQ(GDALSetSpatialRef(ds, srs), CE_None);
    OSRDestroySpatialReference(srs);
  }
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  if (spec.nodata) {
    ASSERT_EQ(GDALSetRasterNoDataValue(band, *spec.nodata), CE_None);
  }
  if (spec.scale) {
    ASSERT_EQ(GDALSetRasterScale(band, *spec.scale), CE_None);
  }
  std::vector<double> values = spec.values;
  ASSERT_EQ(values.size(), std::size_t(spec.width) * std::size_t(spec.height));
  ASSERT_EQ(GDALRasterIO(band, GF_Write, 0, 0, spec.width, spec.height, values.data(), spec.width,
                         spec.height, GDT_Float64, 0, 0),
            CE_None);
  GDALClose(ds);
}

std::vector<double> planeValues(int w, int h) {
  std::vector<double> v;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) v.push_back(100.0 + i + 10.0 * j);
  }
  return v;
}

TEST(HeightmapIoGdalTest, ProjectedGeoTiffWithNoData) {
  TempDir dir;
  const std::string path = dir.file("utm33.tif");
  TiffSpec spec;
  spec.width = 5;
  spec.height = 4;
  spec.values = planeValues(5, 4);
  spec.values[1 * 5 + 2] = -9999.0;  // (2, 1)
  spec.geotransform = std::array<double, 6>{500000.0, 30.0, 0.0, 5000000.0, 0.0, -30.0};
  spec.epsg = 32633;
  spec.nodata = -9999.0;
  writeGeoTiff(path, spec);

  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "gdal:GTiff");
  EXPECT_EQ(loaded->field.width(), 5);
  EXPECT_EQ(loaded->field.height(), 4);
  EXPECT_FLOAT_EQ(loaded->field.spacing(), 30.0f);
  EXPECT_EQ(loaded->voidCount, 1u);
  EXPECT_NEAR(loaded->field.at(2, 1), 112.0f, 1e-4f);  // interpolated on the plane
  EXPECT_FLOAT_EQ(loaded->field.at(4, 3), 134.0f);
  // South-west sample centre (500015 E, 4999895 N in UTM 33N): just east of 15° E, about 45.15° N.
  ASSERT_TRUE(loaded->latitude_deg.has_value());
  EXPECT_NEAR(*loaded->longitude_deg, 15.0002, 0.001);
  EXPECT_NEAR(*loaded->latitude_deg, 45.15, 0.02);
  EXPECT_TRUE(contains(loaded->details, "UTM zone 33N")) << loaded->details;
}

// --nodata hole: the loader says where the voids were (a NoData block) and still fills the heights there.
TEST(HeightmapIoGdalTest, TheVoidMaskIsTheNoDataBlock) {
  TempDir dir;
  const std::string path = dir.file("block.tif");
  TiffSpec spec;
  spec.width = 40;
  spec.height = 30;
  spec.values = planeValues(40, 30);
  for (int j = 10; j < 20; ++j)
    for (int i = 15; i < 25; ++i) spec.values[std::size_t(j * 40 + i)] = -9999.0;
  spec.nodata = -9999.0;
  writeGeoTiff(path, spec);
  LoadOptions o;
  o.keepVoidMask = true;
  auto loaded = loadHeightmap(path, o);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->voidCount, 100u);
  ASSERT_EQ(loaded->voidMask.size(), loaded->field.sampleCount());
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < 40; ++i) {
      const bool in_block = i >= 15 && i < 25 && j >= 10 && j < 20;
      ASSERT_EQ(loaded->voidMask[std::size_t(j * 40 + i)], in_block ? 1 : 0) << i << "," << j;
      ASSERT_TRUE(std::isfinite(loaded->field.at(i, j)));  // filled for the geometry
    }
  // Not asked for, or no voids: no mask.
  EXPECT_TRUE(loadHeightmap(path)->voidMask.empty());
  spec.nodata.reset();
  spec.values = planeValues(40, 30);
  writeGeoTiff(dir.file("full.tif"), spec);
  EXPECT_TRUE(loadHeightmap(dir.file("full.tif"), o)->voidMask.empty());
}

TEST(HeightmapIoGdalTest, GeographicInt16GeoTiff) {
  TempDir dir;
  const std::string path = dir.file("wgs84.tiff");
  TiffSpec spec;
  spec.width = 6;
  spec.height = 5;
  spec.type = GDT_Int16;
  spec.values = planeValues(6, 5);
  spec.values[0] = -32768.0;
  spec.values[2 * 6 + 3] = -32768.0;                                                            // (3, 2)
  spec.geotransform = std::array<double, 6>{6.0, 1.0 / 1200.0, 0.0, 46.0, 0.0, -1.0 / 1200.0};  // 3" pixels
  spec.epsg = 4326;
  spec.nodata = -32768.0;
  writeGeoTiff(path, spec);

  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->voidCount, 2u);
  EXPECT_NEAR(loaded->field.at(3, 2), 123.0f, 1e-4f);
  // The corner (0,0) is one-sided both ways: row → (1,0) = 101, column → (0,1) = 110; their mean.
  EXPECT_NEAR(loaded->field.at(0, 0), 105.5f, 1e-4f);
  // 3" of latitude near 46° N on WGS 84: 92.62 m; E-W is 64.4 m there, so details say N-S was used.
  EXPECT_NEAR(loaded->field.spacing(), 92.62f, 0.05f);
  EXPECT_TRUE(contains(loaded->details, "using N-S")) << loaded->details;
  ASSERT_TRUE(loaded->latitude_deg.has_value());
  EXPECT_NEAR(*loaded->latitude_deg, 46.0 - 4.5 / 1200.0, 1e-9);
  EXPECT_NEAR(*loaded->longitude_deg, 6.0 + 0.5 / 1200.0, 1e-9);
}

// A US State Plane GeoTIFF in US survey feet with heights in feet: 100 ft pixels become 30.48 m, heights
// become metres, and the georeference names both units and the CRS (krajina info prints them).
TEST(HeightmapIoGdalTest, UsFeetAreConvertedAndTheUnitsReported) {
  TempDir dir;
  const std::string path = dir.file("tn_ftus.tif");
  const std::array<double, 6> gt{2000000.0, 100.0, 0.0, 600000.0, 0.0, -100.0};
  writeGeoTiff(path, {5, 4, GDT_Float32, planeValues(5, 4), gt, 2274, {}, {}});  // NAD83 / Tennessee (ftUS)
  {
    GDALDatasetH ds = GDALOpen(path.c_str(), GA_Update);
    ASSERT_NE(ds, nullptr);
    ASSERT_EQ(GDALSetRasterUnitType(GDALGetRasterBand(ds, 1), "ft"), CE_None);
    GDALClose(ds);
  }
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_NEAR(loaded->field.spacing(), 100.0 * 1200.0 / 3937.0, 1e-3);
  EXPECT_NEAR(loaded->field.at(4, 3), 134.0 * 0.3048, 1e-4);
  ASSERT_TRUE(loaded->georeference.has_value());
  EXPECT_TRUE(contains(loaded->georeference->crsName, "Tennessee")) << loaded->georeference->crsName;
  EXPECT_EQ(loaded->georeference->horizontalUnit, "US survey foot");
  EXPECT_NEAR(loaded->georeference->horizontalUnit_m, 1200.0 / 3937.0, 1e-12);
  EXPECT_EQ(loaded->georeference->verticalUnit, "ft");
  EXPECT_EQ(loaded->georeference->geoTransform, gt);
}

// An SRTM-like GeoTIFF saved without its CRS: the geotransform is in degrees, which as metres would make 3"
// samples 0.00083 m apart. The load warns once, naming the file, the spacing it assumed and --spacing with
// the value that fits; a spacing given in the options silences it, and a metric geotransform never warns.
TEST(HeightmapIoGdalTest, NoCrsWithADegreeLikeGeotransformWarns) {
  TempDir dir;
  const std::string path = dir.file("degrees.tif");
  TiffSpec spec;
  spec.width = 6;
  spec.height = 5;
  spec.values = planeValues(6, 5);
  spec.geotransform = std::array<double, 6>{86.9, 1.0 / 1200.0, 0.0, 28.0, 0.0, -1.0 / 1200.0};  // no epsg
  writeGeoTiff(path, spec);
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  ASSERT_EQ(loaded->warnings.size(), 1u);
  const std::string& w = loaded->warnings[0];
  EXPECT_TRUE(contains(w, path)) << w;
  EXPECT_TRUE(contains(w, "--spacing 92.8")) << w;
  EXPECT_TRUE(contains(w, "assumed 0.000833333 m")) << w;
  LoadOptions given;
  given.spacing_m = 92.8f;
  auto with_spacing = loadHeightmap(path, given);
  ASSERT_TRUE(with_spacing.ok());
  EXPECT_TRUE(with_spacing->warnings.empty());
  EXPECT_EQ(with_spacing->field.spacing(), 92.8f);

  const std::string metric = dir.file("metres.tif");
  spec.geotransform = std::array<double, 6>{500000.0, 30.0, 0.0, 4100000.0, 0.0, -30.0};
  writeGeoTiff(metric, spec);
  auto metres = loadHeightmap(metric);
  ASSERT_TRUE(metres.ok());
  EXPECT_TRUE(metres->warnings.empty());
  EXPECT_EQ(metres->field.spacing(), 30.0f);
}

TEST(HeightmapIoGdalTest, NoGeotransformGivesDefaultSpacing) {
  TempDir dir;
  const std::string path = dir.file("plain.tif");
  TiffSpec spec;
  spec.width = 3;
  spec.height = 3;
  spec.values = planeValues(3, 3);
  writeGeoTiff(path, spec);
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->field.spacing(), 10.0f);
  EXPECT_FALSE(loaded->latitude_deg.has_value());
  EXPECT_TRUE(contains(loaded->details, "no geotransform")) << loaded->details;
}

TEST(HeightmapIoGdalTest, BandScaleIsApplied) {
  TempDir dir;
  const std::string path = dir.file("decimetres.tif");
  TiffSpec spec;
  spec.width = 2;
  spec.height = 2;
  spec.type = GDT_Int16;
  spec.values = {10.0, 25.0, -5.0, 12345.0};
  spec.scale = 0.1;
  writeGeoTiff(path, spec);
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_NEAR(loaded->field.at(1, 0), 2.5f, 1e-5f);
  EXPECT_NEAR(loaded->field.at(1, 1), 1234.5f, 1e-3f);
}

TEST(HeightmapIoGdalTest, AsciiGridWithoutCrs) {
  TempDir dir;
  const std::string path = dir.file("grid.asc");
  std::ofstream(path) << "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 5\nNODATA_value -9999\n"
                         "1 2 3\n4 -9999 6\n";
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "gdal:AAIGrid");
  EXPECT_EQ(loaded->field.spacing(), 5.0f);
  EXPECT_EQ(loaded->voidCount, 1u);
  EXPECT_FLOAT_EQ(loaded->field.at(1, 1), 5.0f);  // row: between 4 and 6 (the column is one-sided)
}

TEST(HeightmapIoGdalTest, OverTheMemoryLimitIsRefused) {
  TempDir dir;
  const std::string path = dir.file("big.tif");
  TiffSpec spec;
  spec.width = 50;
  spec.height = 40;
  spec.values = planeValues(50, 40);
  writeGeoTiff(path, spec);
  LoadOptions options;
  options.maxBytes = 50 * 40 * 4 - 1;
  auto loaded = loadHeightmap(path, options);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, path)) << loaded.error().message;
  EXPECT_TRUE(contains(loaded.error().message, "maxBytes")) << loaded.error().message;
}

TEST(HeightmapIoGdalTest, AllVoidIsAnError) {
  TempDir dir;
  const std::string path = dir.file("void.tif");
  TiffSpec spec;
  spec.width = 3;
  spec.height = 3;
  spec.values = std::vector<double>(9, -9999.0);
  spec.nodata = -9999.0;
  writeGeoTiff(path, spec);
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, path)) << loaded.error().message;
  EXPECT_TRUE(contains(loaded.error().message, "void")) << loaded.error().message;
}

TEST(HeightmapIoGdalTest, TruncatedGeoTiffIsAnErrorAndStderrStaysQuiet) {
  TempDir dir;
  const std::string path = dir.file("cut.tif");
  TiffSpec spec;
  spec.width = 64;
  spec.height = 64;
  spec.values = planeValues(64, 64);
  spec.geotransform = std::array<double, 6>{0.0, 1.0, 0.0, 0.0, 0.0, -1.0};
  writeGeoTiff(path, spec);
  const auto size = fs::file_size(path);
  fs::resize_file(path, size / 2);

  ::testing::internal::CaptureStderr();
  auto loaded = loadHeightmap(path);
  const std::string stderr_text = ::testing::internal::GetCapturedStderr();
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, path)) << loaded.error().message;
  EXPECT_EQ(stderr_text, "");
}

TEST(HeightmapIoGdalTest, ExplicitGdalOnGarbageIsUnknownFormat) {
  TempDir dir;
  const std::string path = dir.file("garbage.tif");
  std::ofstream(path) << "not a raster at all, just some words";
  ::testing::internal::CaptureStderr();
  auto loaded = loadHeightmap(path);
  const std::string stderr_text = ::testing::internal::GetCapturedStderr();
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, path)) << loaded.error().message;
  EXPECT_TRUE(contains(loaded.error().message, "unknown or unsupported format")) << loaded.error().message;
  EXPECT_EQ(stderr_text, "");
}

TEST(HeightmapIoGdalTest, LibpngReadsSavedPng16) {
  // An independent decoder (GDAL's PNG driver is libpng, which checks every CRC and filter) agrees with the
  // codes saveHeightmapPng16 meant to write.
  TempDir dir;
  const std::string path = dir.file("saved.png");
  const int w = 40, h = 30;
  std::vector<float> heights(std::size_t(w) * h);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) heights[std::size_t(j) * w + i] = float((i * 37 + j * 101) % 500) - 100.0f;
  }
  heights[0] = -100.0f;
  heights[1] = 399.0f;
  ASSERT_TRUE(saveHeightmapPng16(path, Heightfield(w, h, 1.0f, heights)).ok());

  GDALAllRegister();
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  ASSERT_NE(ds, nullptr);
  EXPECT_STREQ(GDALGetDriverShortName(GDALGetDatasetDriver(ds)), "PNG");
  std::vector<std::uint16_t> codes(heights.size());
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Read, 0, 0, w, h, codes.data(), w, h, GDT_UInt16, 0, 0),
            CE_None);
  GDALClose(ds);
  for (std::size_t k = 0; k < heights.size(); ++k) {
    const double expected = std::round((double(heights[k]) + 100.0) / 499.0 * 65535.0);
    ASSERT_EQ(double(codes[k]), expected) << "sample " << k;
  }
}

}  // namespace
}  // namespace krajina

#endif  // KRAJINA_HAVE_GDAL
