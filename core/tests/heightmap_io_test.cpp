// Heightmap I/O: file checks, format detection and names, statistics, void filling.
// Format-specific tests: heightmap_io_raw_test.cpp (RAW, HGT), heightmap_io_png_test.cpp,
// heightmap_io_gdal_test.cpp.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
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
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A directory per test under /tmp, removed afterwards.
// ---- files and formats ----------------------------------------------------------------------------------

TEST(HeightmapIoTest, MissingFileIsNamed) {
  TempDir dir;
  const std::string path = dir.file("does_not_exist.png");
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find(path), std::string::npos) << loaded.error().message;
  EXPECT_NE(loaded.error().message.find("no such file"), std::string::npos) << loaded.error().message;
}

TEST(HeightmapIoTest, DirectoryIsRefused) {
  TempDir dir;
  const std::string path = dir.file("tiles.hgt");
  fs::create_directories(path);
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find(path), std::string::npos) << loaded.error().message;
  EXPECT_NE(loaded.error().message.find("directory"), std::string::npos) << loaded.error().message;
}

TEST(HeightmapIoTest, EmptyFileIsRefused) {
  TempDir dir;
  const std::string path = dir.file("empty.r16");
  writeBytes(path, {});
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find(path), std::string::npos) << loaded.error().message;
  EXPECT_NE(loaded.error().message.find("empty"), std::string::npos) << loaded.error().message;
}

TEST(HeightmapIoTest, RandomBytesWithUnknownExtensionAreUnknownFormat) {
  TempDir dir;
  const std::string path = dir.file("mystery.xyz");
  std::mt19937 rng(1234);
  std::vector<std::uint8_t> bytes(4096);
  for (auto& b : bytes) b = std::uint8_t(rng());
  writeBytes(path, bytes);
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find(path), std::string::npos) << loaded.error().message;
  EXPECT_NE(loaded.error().message.find("unknown or unsupported format"), std::string::npos)
      << loaded.error().message;
}

TEST(HeightmapIoTest, RandomBytesWithNoExtensionAreUnknownFormat) {
  TempDir dir;
  const std::string path = dir.file("noise");
  std::mt19937 rng(99);
  std::vector<std::uint8_t> bytes(1000);
  for (auto& b : bytes) b = std::uint8_t(rng());
  writeBytes(path, bytes);
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find(path), std::string::npos) << loaded.error().message;
  EXPECT_NE(loaded.error().message.find("unknown or unsupported format"), std::string::npos)
      << loaded.error().message;
}

// Sparse files: many GB on paper, nothing on disk. Refused from the file size alone, before any read (a read
// would take minutes and the allocation would fail).
TEST(HeightmapIoTest, HugeFilesAreRefusedBeforeReading) {
  TempDir dir;
  const std::string raw = dir.file("huge.r16");
  writeBytes(raw, {});
  fs::resize_file(raw, std::uintmax_t(46341) * 46341 * 2);  // 4.3 GB: 8.6 GB of floats
  LoadOptions options;
  options.raw.width = options.raw.height = 46341;
  auto loaded = loadHeightmap(raw, options);
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find(raw), std::string::npos) << loaded.error().message;
  EXPECT_NE(loaded.error().message.find("maxBytes"), std::string::npos) << loaded.error().message;

  // A PNG header for a small image followed by 3 GB of nothing: the file itself is over the PNG file limit.
  // Signature, IHDR for 4 x 4 16-bit greyscale, and the CRC-32 of "IHDR" + its data.
  const std::string png = dir.file("padded.png");
  const std::vector<std::uint8_t> header = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0,    0,    0,
                                            13,   'I', 'H', 'D', 'R',  0,    0,    0,    4,    0,    0,
                                            0,    4,   16,  0,   0,    0,    0,    0xdc, 0x0a, 0x1d, 0xe1};
  writeBytes(png, header);
  fs::resize_file(png, std::uintmax_t(3) << 30);
  auto padded = loadHeightmap(png);
  ASSERT_FALSE(padded.ok());
  EXPECT_NE(padded.error().message.find("bytes, over the"), std::string::npos) << padded.error().message;
}

TEST(HeightmapIoTest, BadOptionsAreRefused) {
  TempDir dir;
  const std::string path = dir.file("ok.r8");
  writeBytes(path, {0, 1, 2, 3});
  LoadOptions options;
  options.spacing_m = -1.0f;
  auto loaded = loadHeightmap(path, options);
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find("spacing"), std::string::npos) << loaded.error().message;

  options = {};
  options.heightScale = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(loadHeightmap(path, options).ok());

  options = {};
  options.raw.bits = 12;
  options.raw.bitsFromExtension = false;
  auto bad_bits = loadHeightmap(path, options);
  ASSERT_FALSE(bad_bits.ok());
  EXPECT_NE(bad_bits.error().message.find("12"), std::string::npos) << bad_bits.error().message;
}

TEST(HeightmapIoTest, ParsesFormatNames) {
  struct Case {
    const char* name;
    HeightmapFormat format;
  };
  const Case cases[] = {{"auto", HeightmapFormat::Auto},
                        {"png", HeightmapFormat::Png},
                        {"terrain-rgb", HeightmapFormat::TerrainRgb},
                        {"terrarium", HeightmapFormat::Terrarium},
                        {"raw", HeightmapFormat::Raw},
                        {"hgt", HeightmapFormat::Hgt},
                        {"gdal", HeightmapFormat::Gdal},
                        {"PNG", HeightmapFormat::Png},
                        {"Terrain-RGB", HeightmapFormat::TerrainRgb}};
  for (const Case& c : cases) {
    bool ok = false;
    EXPECT_EQ(parseHeightmapFormat(c.name, &ok), c.format) << c.name;
    EXPECT_TRUE(ok) << c.name;
  }
  bool ok = true;
  EXPECT_EQ(parseHeightmapFormat("tiff", &ok), HeightmapFormat::Auto);
  EXPECT_FALSE(ok);
  EXPECT_EQ(parseHeightmapFormat("", nullptr), HeightmapFormat::Auto);
}

TEST(HeightmapIoTest, ComputesStats) {
  const Heightfield field(3, 2, 1.0f, {1.0f, -2.0f, 3.0f, 4.0f, 10.0f, 0.5f});
  const HeightStats stats = computeStats(field);
  EXPECT_FLOAT_EQ(stats.min_m, -2.0f);
  EXPECT_FLOAT_EQ(stats.max_m, 10.0f);
  EXPECT_DOUBLE_EQ(stats.mean_m, 16.5 / 6.0);
  const HeightStats empty = computeStats(Heightfield());
  EXPECT_EQ(empty.min_m, 0.0f);
  EXPECT_EQ(empty.mean_m, 0.0);
}

TEST(HeightmapIoTest, StatsMeanIsAccumulatedInDouble) {
  // 2^24 + 1 is not a float: a float accumulator of many 1.0s stalls at 2^24.
  const int side = 4097;
  const Heightfield field(side, side, 1.0f, std::vector<float>(std::size_t(side) * side, 1.0f));
  EXPECT_DOUBLE_EQ(computeStats(field).mean_m, 1.0);
}

// ---- void filling ---------------------------------------------------------------------------------------

std::vector<float> plane(int w, int h) {
  std::vector<float> v(std::size_t(w) * h);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) v[std::size_t(j) * w + i] = 2.0f * float(i) + 3.0f * float(j) + 1.0f;
  }
  return v;
}

TEST(HeightmapIoVoidsTest, NoVoidsLeavesDataUnchanged) {
  std::vector<float> h = plane(4, 3);
  const std::vector<float> before = h;
  auto filled = fillVoids(h, 4, 3);
  ASSERT_TRUE(filled.ok());
  EXPECT_EQ(*filled, 0u);
  EXPECT_EQ(h, before);
}

TEST(HeightmapIoVoidsTest, PlaneIsReproducedExactly) {
  // Linear interpolation along rows and columns is exact on a plane, whatever the weights.
  const int w = 7, ht = 6;
  std::vector<float> h = plane(w, ht);
  const std::vector<float> expected = h;
  const int voids[][2] = {{2, 2}, {3, 2}, {2, 3}, {3, 3}, {4, 3}, {0, 2}, {5, 0}, {6, 4}};
  for (const auto& v : voids) h[std::size_t(v[1]) * w + v[0]] = kNaN;
  auto filled = fillVoids(h, w, ht);
  ASSERT_TRUE(filled.ok());
  EXPECT_EQ(*filled, std::size(voids));
  for (std::size_t k = 0; k < h.size(); ++k) EXPECT_NEAR(h[k], expected[k], 1e-4f) << "sample " << k;
}

TEST(HeightmapIoVoidsTest, RowAndColumnEstimatesAreAveraged) {
  // Void at (2,2): the row says 15 (between 10 and 20), the column 50 (between 0 and 100); equal gaps.
  std::vector<float> h(25, 7.0f);
  const auto at = [&](int i, int j) -> float& {
    return h[std::size_t(j) * 5 + i];
  };
  at(1, 2) = 10.0f;
  at(3, 2) = 20.0f;
  at(2, 1) = 0.0f;
  at(2, 3) = 100.0f;
  at(2, 2) = kNaN;
  auto filled = fillVoids(h, 5, 5);
  ASSERT_TRUE(filled.ok());
  EXPECT_EQ(*filled, 1u);
  EXPECT_FLOAT_EQ(at(2, 2), 32.5f);
}

TEST(HeightmapIoVoidsTest, ShorterGapWeighsMore) {
  // Row run (1..3, 2) between 0 and 40: at (2,2) the row says 20 over a gap of 4 (weight 1/4); the column
  // says 100 over a gap of 2 (weight 1/2): (20/4 + 100/2) / (3/4) = 73.33.
  std::vector<float> h(25, 100.0f);
  const auto at = [&](int i, int j) -> float& {
    return h[std::size_t(j) * 5 + i];
  };
  at(0, 2) = 0.0f;
  at(4, 2) = 40.0f;
  at(1, 2) = at(2, 2) = at(3, 2) = kNaN;
  auto filled = fillVoids(h, 5, 5);
  ASSERT_TRUE(filled.ok());
  EXPECT_EQ(*filled, 3u);
  EXPECT_NEAR(at(2, 2), 220.0f / 3.0f, 1e-3f);
  // (1,2): row 10 (gap 4), column 100 (gap 2): (10/4 + 50) / 0.75 = 70.
  EXPECT_NEAR(at(1, 2), 70.0f, 1e-3f);
}

TEST(HeightmapIoVoidsTest, BorderVoidsTakeTheNearestValue) {
  // Corner (0,0): the row run and column run both reach the border; nearest are (1,0) = 4 and (0,1) = 8.
  std::vector<float> h = {kNaN, 4.0f, 5.0f, 8.0f, 1.0f, 1.0f, 9.0f, 1.0f, 1.0f};
  auto filled = fillVoids(h, 3, 3);
  ASSERT_TRUE(filled.ok());
  EXPECT_EQ(*filled, 1u);
  EXPECT_FLOAT_EQ(h[0], 6.0f);
}

TEST(HeightmapIoVoidsTest, TwoSidedBeatsOneSided) {
  // (0,1) on the left border: its row only has a right neighbour, its column has both (2 above, 6 below).
  std::vector<float> h = {2.0f, 0.0f, 0.0f, kNaN, 50.0f, 50.0f, 6.0f, 0.0f, 0.0f};
  auto filled = fillVoids(h, 3, 3);
  ASSERT_TRUE(filled.ok());
  EXPECT_FLOAT_EQ(h[3], 4.0f);
}

TEST(HeightmapIoVoidsTest, VoidRowsAndColumnsGetASecondPass) {
  // Valid: (0,0) = 0 and (1,1) = 6. (2,2) has an all-void row and column: filled from the first pass's
  // fills (2,1) = 6 and (1,2) = 6. Hand-computed values for the others (see voids.cpp's rules).
  std::vector<float> h(9, kNaN);
  h[0] = 0.0f;
  h[4] = 6.0f;
  auto filled = fillVoids(h, 3, 3);
  ASSERT_TRUE(filled.ok());
  EXPECT_EQ(*filled, 7u);
  const std::vector<float> expected = {0.0f, 3.0f, 0.0f, 3.0f, 6.0f, 6.0f, 0.0f, 6.0f, 6.0f};
  for (std::size_t k = 0; k < h.size(); ++k) EXPECT_FLOAT_EQ(h[k], expected[k]) << "sample " << k;
}

TEST(HeightmapIoVoidsTest, SingleValidSampleFillsEverything) {
  std::vector<float> h(20, kNaN);
  h[13] = 4.5f;
  auto filled = fillVoids(h, 5, 4);
  ASSERT_TRUE(filled.ok());
  EXPECT_EQ(*filled, 19u);
  for (float v : h) EXPECT_FLOAT_EQ(v, 4.5f);
}

TEST(HeightmapIoVoidsTest, InfinitiesAreVoids) {
  std::vector<float> h = {1.0f, std::numeric_limits<float>::infinity(),  3.0f,
                          1.0f, -std::numeric_limits<float>::infinity(), 3.0f};
  auto filled = fillVoids(h, 3, 2);
  ASSERT_TRUE(filled.ok());
  EXPECT_EQ(*filled, 2u);
  EXPECT_FLOAT_EQ(h[1], 2.0f);
  EXPECT_FLOAT_EQ(h[4], 2.0f);
}

TEST(HeightmapIoVoidsTest, AllVoidIsAnError) {
  std::vector<float> h(12, kNaN);
  auto filled = fillVoids(h, 4, 3);
  ASSERT_FALSE(filled.ok());
  EXPECT_NE(filled.error().message.find("void"), std::string::npos) << filled.error().message;
}

TEST(HeightmapIoVoidsTest, IsDeterministicAndStaysWithinTheValidRange) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> height(-50.0f, 300.0f);
  const int w = 64, ht = 48;
  std::vector<float> h(std::size_t(w) * ht);
  for (float& v : h) v = height(rng);
  for (int k = 0; k < 1500; ++k) h[rng() % h.size()] = kNaN;
  std::vector<float> again = h;
  auto first = fillVoids(h, w, ht);
  auto second = fillVoids(again, w, ht);
  ASSERT_TRUE(first.ok());
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(*first, *second);
  EXPECT_GT(*first, 1000u);
  EXPECT_EQ(h, again);
  for (float v : h) {
    ASSERT_TRUE(std::isfinite(v));
    EXPECT_GE(v, -50.0f);
    EXPECT_LE(v, 300.0f);
  }
}

}  // namespace
}  // namespace krajina
