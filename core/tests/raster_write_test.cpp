// raster_write.h: PNG through libspng (read back by krajina's own loader and, with GDAL, GDAL's PNG driver),
// GeoTIFF round trips (geotransform and CRS equal the input's, for the real DEM fixture, a flipped load and
// an .hgt tile), and bad arguments.
#include "krajina/core/raster_write.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#ifdef KRAJINA_HAVE_GDAL
#include <gdal/gdal.h>
#include <gdal/ogr_srs_api.h>
#endif

#include "krajina/core/heightmap_io.h"
#include "test_support.h"

namespace krajina {
namespace {

using testing::TempDir;

TEST(RasterWriteTest, Png16GreyRoundTripsThroughTheLoader) {
  TempDir dir;
  const int w = 37, h = 23;
  std::vector<std::uint16_t> codes(std::size_t(w) * h);
  for (std::size_t k = 0; k < codes.size(); ++k) codes[k] = std::uint16_t((k * 2741u) % 65536u);
  const std::string path = dir.file("grey16.png");
  ASSERT_TRUE(writePng(path, {w, h, 1, SampleType::UInt16, std::as_bytes(std::span(codes))}).ok());
  LoadOptions lo;
  lo.heightRange_m = 65535.0f;  // heights = the codes
  auto loaded = loadHeightmap(path, lo);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "png16");
  ASSERT_EQ(loaded->field.width(), w);
  ASSERT_EQ(loaded->field.height(), h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) ASSERT_FLOAT_EQ(loaded->field.at(i, j), float(codes[std::size_t(j) * w + i]));
}

TEST(RasterWriteTest, BadArgumentsAreErrorsNamingTheFile) {
  TempDir dir;
  std::vector<std::uint8_t> rgb(10 * 10 * 3);
  const auto bytes = std::as_bytes(std::span(rgb));
  const auto short_data = bytes.first(bytes.size() - 1);
  const std::string path = dir.file("x.png");
  for (const RasterView& bad :
       {RasterView{10, 10, 3, SampleType::UInt8, short_data},
        RasterView{10, 10, 3, SampleType::Float32, bytes}, RasterView{0, 10, 3, SampleType::UInt8, bytes},
        RasterView{10, 10, 2, SampleType::UInt8, bytes.first(200)}}) {
    const Status st = writePng(path, bad);
    ASSERT_FALSE(st.ok());
    EXPECT_NE(st.error().message.find(path), std::string::npos) << st.error().message;
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(writePng(dir.file("no/such/dir/x.png"), {10, 10, 3, SampleType::UInt8, bytes}).ok());
}

#ifdef KRAJINA_HAVE_GDAL

const std::string kFixture = std::string(KRAJINA_TEST_DATA_DIR) + "/jacksboro_3s.tif";

bool sameCrs(const std::string& a, const std::string& b) {
  OGRSpatialReferenceH sa = OSRNewSpatialReference(nullptr), sb = OSRNewSpatialReference(nullptr);
  const bool same = OSRSetFromUserInput(sa, a.c_str()) == OGRERR_NONE &&
                    OSRSetFromUserInput(sb, b.c_str()) == OGRERR_NONE && OSRIsSame(sa, sb) != 0;
  OSRDestroySpatialReference(sa);
  OSRDestroySpatialReference(sb);
  return same;
}

// Writes the loaded field's heights as a float32 GeoTIFF with its georeference and loads that back.
LoadedHeightmap roundTrip(const LoadedHeightmap& in, const std::string& path) {
  const RasterView view{in.field.width(), in.field.height(), 1, SampleType::Float32,
                        std::as_bytes(in.field.heights())};
  const Status st = writeGeoTiff(path, view, in.georeference ? &*in.georeference : nullptr);
  EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error().message);
  auto back = loadHeightmap(path);
  EXPECT_TRUE(back.ok()) << (back.ok() ? "" : back.error().message);
  return back.ok() ? std::move(*back) : LoadedHeightmap{};
}

TEST(RasterWriteTest, GeoTiffKeepsTheInputsGeotransformAndCrs) {
  TempDir dir;
  auto in = loadHeightmap(kFixture);
  ASSERT_TRUE(in.ok()) << in.error().message;
  ASSERT_TRUE(in->georeference.has_value());
  EXPECT_EQ(in->georeference->crsName, "WGS 84");
  EXPECT_EQ(in->georeference->horizontalUnit, "degree");
  const LoadedHeightmap back = roundTrip(*in, dir.file("out.tif"));
  ASSERT_TRUE(back.georeference.has_value());
  EXPECT_EQ(back.georeference->geoTransform, in->georeference->geoTransform);  // bit-exact
  EXPECT_TRUE(sameCrs(back.georeference->crs, in->georeference->crs));
  EXPECT_EQ(back.field.spacing(), in->field.spacing());
  ASSERT_EQ(back.field.sampleCount(), in->field.sampleCount());
  for (std::size_t k = 0; k < back.field.sampleCount(); ++k)
    ASSERT_EQ(back.field.heights()[k], in->field.heights()[k]);
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.tif") + ".partial.tif"));

  // Flipped on load: row 0 is the file's last row, and the written file says so (the same map, upside down
  // in the file, at the same place on the Earth).
  LoadOptions flip;
  flip.flipVertical = true;
  auto flipped = loadHeightmap(kFixture, flip);
  ASSERT_TRUE(flipped.ok());
  const auto& g = in->georeference->geoTransform;
  const auto& f = flipped->georeference->geoTransform;
  EXPECT_DOUBLE_EQ(f[3], g[3] + double(in->field.height()) * g[5]);
  EXPECT_DOUBLE_EQ(f[5], -g[5]);
  const LoadedHeightmap back_flipped = roundTrip(*flipped, dir.file("flipped.tif"));
  EXPECT_EQ(back_flipped.georeference->geoTransform, f);
  EXPECT_EQ(back_flipped.latitude_deg, in->latitude_deg);  // the same south-west corner
}

TEST(RasterWriteTest, HgtTilesAreGeoreferencedByTheirName) {
  TempDir dir;
  const std::string path = dir.file("N45E006.hgt");
  {
    std::ofstream out(path, std::ios::binary);
    const std::vector<char> zeros(std::size_t(1201) * 1201 * 2, 0);
    out.write(zeros.data(), std::streamsize(zeros.size()));
  }
  auto in = loadHeightmap(path);
  ASSERT_TRUE(in.ok()) << in.error().message;
  ASSERT_TRUE(in->georeference.has_value());
  const auto& gt = in->georeference->geoTransform;
  EXPECT_DOUBLE_EQ(gt[1], 1.0 / 1200.0);
  EXPECT_DOUBLE_EQ(gt[0] + 0.5 * gt[1], 6.0);   // the first sample's centre on the named corner's meridian
  EXPECT_DOUBLE_EQ(gt[3] + 0.5 * gt[5], 46.0);  // the first (northern) row on 46° N
  const LoadedHeightmap back = roundTrip(*in, dir.file("tile.tif"));
  ASSERT_TRUE(back.georeference.has_value());
  EXPECT_TRUE(sameCrs(back.georeference->crs, "EPSG:4326"));
  EXPECT_NEAR(*back.latitude_deg, 45.0, 1e-9);
  EXPECT_NEAR(*back.longitude_deg, 6.0, 1e-9);
}

TEST(RasterWriteTest, RgbPngReadsBackThroughGdal) {
  TempDir dir;
  const int w = 31, h = 17;
  std::vector<std::uint8_t> rgb(std::size_t(w) * h * 3);
  for (std::size_t k = 0; k < rgb.size(); ++k) rgb[k] = std::uint8_t(k * 37u);
  const std::string path = dir.file("rgb.png");
  ASSERT_TRUE(writePng(path, {w, h, 3, SampleType::UInt8, std::as_bytes(std::span(rgb))}).ok());
  GDALAllRegister();
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  ASSERT_NE(ds, nullptr);
  ASSERT_EQ(GDALGetRasterCount(ds), 3);
  std::vector<std::uint8_t> back(rgb.size());
  ASSERT_EQ(
      GDALDatasetRasterIO(ds, GF_Read, 0, 0, w, h, back.data(), w, h, GDT_Byte, 3, nullptr, 3, 3 * w, 1),
      CE_None);
  GDALClose(ds);
  EXPECT_EQ(back, rgb);
}

TEST(RasterWriteTest, GeoTiffBadArgumentsAreErrors) {
  TempDir dir;
  std::vector<float> v(12);
  EXPECT_FALSE(
      writeGeoTiff(dir.file("a.tif"), {4, 4, 1, SampleType::Float32, std::as_bytes(std::span(v))}, nullptr)
          .ok());
  const Status st = writeGeoTiff(dir.file("no/such/dir/a.tif"),
                                 {4, 3, 1, SampleType::Float32, std::as_bytes(std::span(v))}, nullptr);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("no/such/dir/a.tif"), std::string::npos) << st.error().message;
}

#endif

}  // namespace
}  // namespace krajina
