// Heightmap I/O: headerless RAW (8/16-bit integer, 32-bit float) and SRTM .hgt.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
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

std::vector<std::uint8_t> u16Bytes(const std::vector<std::uint16_t>& codes, bool big_endian) {
  std::vector<std::uint8_t> out;
  for (std::uint16_t c : codes) {
    const auto hi = std::uint8_t(c >> 8), lo = std::uint8_t(c & 0xff);
    out.push_back(big_endian ? hi : lo);
    out.push_back(big_endian ? lo : hi);
  }
  return out;
}

std::vector<std::uint8_t> f32Bytes(const std::vector<float>& values, bool big_endian) {
  std::vector<std::uint8_t> out;
  for (float v : values) {
    const auto bits = std::bit_cast<std::uint32_t>(v);
    for (int k = 0; k < 4; ++k) {
      const int shift = big_endian ? 24 - 8 * k : 8 * k;
      out.push_back(std::uint8_t(bits >> shift));
    }
  }
  return out;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---- RAW ------------------------------------------------------------------------------------------------

TEST(HeightmapIoRawTest, R16LittleEndianSquareIsInferred) {
  TempDir dir;
  const std::string path = dir.file("unity.r16");
  const std::vector<std::uint16_t> codes = {0, 65535, 1000, 2000, 3000, 4000, 5000, 6000, 32768};
  writeBytes(path, u16Bytes(codes, false));
  LoadOptions options;
  options.heightRange_m = 600.0f;
  auto loaded = loadHeightmap(path, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "raw16le");
  EXPECT_EQ(loaded->field.width(), 3);
  EXPECT_EQ(loaded->field.height(), 3);
  EXPECT_EQ(loaded->field.spacing(), 10.0f);  // the default
  EXPECT_EQ(loaded->voidCount, 0u);
  for (int k = 0; k < 9; ++k) {
    EXPECT_NEAR(loaded->field.at(k % 3, k / 3), float(codes[std::size_t(k)]) / 65535.0f * 600.0f, 1e-3f) << k;
  }
}

TEST(HeightmapIoRawTest, R16BigEndianWithExplicitSize) {
  TempDir dir;
  const std::string path = dir.file("wm.raw");
  const std::vector<std::uint16_t> codes = {1, 2, 3, 4, 5, 6, 7, 0x1234};
  writeBytes(path, u16Bytes(codes, true));
  LoadOptions options;
  options.raw = {.width = 4, .height = 2, .bits = 16, .bigEndian = true};
  options.heightRange_m = 65535.0f;  // 1 m per code
  options.spacing_m = 2.0f;
  options.heightScale = 0.5f;
  auto loaded = loadHeightmap(path, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "raw16be");
  EXPECT_EQ(loaded->field.width(), 4);
  EXPECT_EQ(loaded->field.height(), 2);
  EXPECT_EQ(loaded->field.spacing(), 2.0f);
  EXPECT_NEAR(loaded->field.at(0, 0), 0.5f, 1e-4f);
  EXPECT_NEAR(loaded->field.at(3, 1), float(0x1234) * 0.5f, 1e-2f);
}

TEST(HeightmapIoRawTest, WidthAloneGivesTheHeight) {
  TempDir dir;
  const std::string path = dir.file("strip.r8");
  writeBytes(path, {0, 51, 102, 153, 204, 255});
  LoadOptions options;
  options.raw.width = 2;
  options.heightRange_m = 255.0f;
  auto loaded = loadHeightmap(path, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "raw8");
  EXPECT_EQ(loaded->field.width(), 2);
  EXPECT_EQ(loaded->field.height(), 3);
  EXPECT_NEAR(loaded->field.at(1, 2), 255.0f, 1e-3f);
}

TEST(HeightmapIoRawTest, ExtensionGivesTheBits) {
  TempDir dir;
  // 16 bytes: .r8 → 4 x 4 of 8 bits, .r16 → square of 8 samples fails, .r32 → 2 x 2 floats.
  const std::vector<float> values = {1.5f, -2.25f, 1000.0f, 0.0f};
  const std::string r32 = dir.file("gaea.r32");
  writeBytes(r32, f32Bytes(values, false));
  auto loaded = loadHeightmap(r32);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "raw32le");
  EXPECT_EQ(loaded->field.width(), 2);
  EXPECT_EQ(loaded->field.at(1, 0), -2.25f);  // float RAW is metres, not scaled by heightRange_m
  EXPECT_EQ(loaded->field.at(0, 1), 1000.0f);

  const std::string r8 = dir.file("same.r8");
  writeBytes(r8, f32Bytes(values, false));
  auto as8 = loadHeightmap(r8);
  ASSERT_TRUE(as8.ok()) << as8.error().message;
  EXPECT_EQ(as8->field.width(), 4);

  // .raw uses options.raw.bits; bitsFromExtension = false makes .r32 do the same.
  const std::string raw = dir.file("same.raw");
  writeBytes(raw, f32Bytes(values, false));
  LoadOptions options;
  options.raw.bits = 32;
  auto as32 = loadHeightmap(raw, options);
  ASSERT_TRUE(as32.ok()) << as32.error().message;
  EXPECT_EQ(as32->field.at(0, 0), 1.5f);
  options.raw.bits = 8;
  options.raw.bitsFromExtension = false;
  auto forced = loadHeightmap(r32, options);
  ASSERT_TRUE(forced.ok()) << forced.error().message;
  EXPECT_EQ(forced->format, "raw8");
}

TEST(HeightmapIoRawTest, FloatBigEndian) {
  TempDir dir;
  const std::string path = dir.file("be.r32");
  writeBytes(path, f32Bytes({10.0f, 20.0f, 30.0f, 40.0f, 50.0f, 60.0f}, true));
  LoadOptions options;
  options.raw = {.width = 3, .height = 2, .bits = 32, .bigEndian = true};
  auto loaded = loadHeightmap(path, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "raw32be");
  EXPECT_EQ(loaded->field.at(2, 1), 60.0f);
}

TEST(HeightmapIoRawTest, NaNAndInfSamplesAreFilledAndCounted) {
  TempDir dir;
  const std::string path = dir.file("holes.r32");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // 4 x 4 plane h = 10 i + j, with three voids.
  std::vector<float> values(16);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) values[std::size_t(j) * 4 + i] = 10.0f * float(i) + float(j);
  }
  values[5] = nan;    // (1,1)
  values[6] = inf;    // (2,1)
  values[15] = -inf;  // (3,3)
  writeBytes(path, f32Bytes(values, false));
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->voidCount, 3u);
  EXPECT_NEAR(loaded->field.at(1, 1), 11.0f, 1e-4f);
  EXPECT_NEAR(loaded->field.at(2, 1), 21.0f, 1e-4f);
  // Corner (3,3): nearest valid in row (2,3) = 23 and column (3,2) = 32, one-sided each: 27.5.
  EXPECT_NEAR(loaded->field.at(3, 3), 27.5f, 1e-4f);
}

TEST(HeightmapIoRawTest, VoidsTakeAGivenHeightWhenAsked) {
  TempDir dir;
  const std::string path = dir.file("voids.r32");
  std::vector<float> values(16, 50.0f);
  values[5] = std::numeric_limits<float>::quiet_NaN();
  values[15] = std::numeric_limits<float>::infinity();
  writeBytes(path, f32Bytes(values, false));
  LoadOptions lo;
  lo.voidHeight_m = -1.0f;
  lo.heightScale = 2.0f;
  auto loaded = loadHeightmap(path, lo);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->voidCount, 2u);
  EXPECT_FLOAT_EQ(loaded->field.at(1, 1), -2.0f);  // the height, then the scale like every height
  EXPECT_FLOAT_EQ(loaded->field.at(3, 3), -2.0f);
  EXPECT_FLOAT_EQ(loaded->field.at(0, 0), 100.0f);
  // All void is no error then: every sample has the given height.
  std::vector<float> all(16, std::numeric_limits<float>::quiet_NaN());
  writeBytes(path, f32Bytes(all, false));
  auto flat = loadHeightmap(path, lo);
  ASSERT_TRUE(flat.ok()) << flat.error().message;
  EXPECT_EQ(flat->voidCount, 16u);
}

// Found by fuzzing (core/fuzz/regressions/gdal/): two huge finite heights around a void made the
// interpolation overflow to infinity. Heights beyond ±10 000 km are refused, naming the sample.
TEST(HeightmapIoRawTest, AbsurdFiniteHeightsAreRefusedBeforeVoidsAreFilled) {
  TempDir dir;
  const std::string path = dir.file("huge.r32");
  std::vector<float> values(16, 10.0f);
  values[4] = 3.0e38f;
  values[5] = std::numeric_limits<float>::quiet_NaN();
  values[6] = 3.0e38f;
  writeBytes(path, f32Bytes(values, false));
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().message.find(path), std::string::npos) << loaded.error().message;
  EXPECT_NE(loaded.error().message.find("sample (0, 1)"), std::string::npos) << loaded.error().message;
  values[4] = values[6] = 9.9e6f;  // 9900 km: absurd for the Earth, but finite all the way: loads
  writeBytes(path, f32Bytes(values, false));
  EXPECT_TRUE(loadHeightmap(path).ok());
}

TEST(HeightmapIoRawTest, AllVoidFloatRawIsAnErrorNamingTheFile) {
  TempDir dir;
  const std::string path = dir.file("void.r32");
  writeBytes(path, f32Bytes(std::vector<float>(9, std::numeric_limits<float>::quiet_NaN()), false));
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, path)) << loaded.error().message;
  EXPECT_TRUE(contains(loaded.error().message, "void")) << loaded.error().message;
}

TEST(HeightmapIoRawTest, FlipVerticalReversesRows) {
  TempDir dir;
  const std::string path = dir.file("flip.r8");
  writeBytes(path, {0, 1, 2, 3, 4, 5, 6, 7, 8});
  LoadOptions options;
  options.flipVertical = true;
  options.heightRange_m = 255.0f;
  auto loaded = loadHeightmap(path, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_NEAR(loaded->field.at(0, 0), 6.0f, 1e-4f);
  EXPECT_NEAR(loaded->field.at(2, 2), 2.0f, 1e-4f);
  EXPECT_NEAR(loaded->field.at(1, 1), 4.0f, 1e-4f);
}

TEST(HeightmapIoRawTest, WrongSizeNamesExpectedAndActualBytes) {
  TempDir dir;
  const std::string path = dir.file("short.r16");
  writeBytes(path, std::vector<std::uint8_t>(30, 0));
  LoadOptions options;
  options.raw.width = 4;
  options.raw.height = 4;
  auto loaded = loadHeightmap(path, options);
  ASSERT_FALSE(loaded.ok());
  const std::string& message = loaded.error().message;
  EXPECT_TRUE(contains(message, path)) << message;
  EXPECT_TRUE(contains(message, "expected 32 bytes")) << message;
  EXPECT_TRUE(contains(message, "30")) << message;
}

TEST(HeightmapIoRawTest, NonSquareByteCountIsExplained) {
  TempDir dir;
  const std::string path = dir.file("rect.r16");
  writeBytes(path, std::vector<std::uint8_t>(12, 0));  // 6 samples
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  const std::string& message = loaded.error().message;
  EXPECT_TRUE(contains(message, path)) << message;
  EXPECT_TRUE(contains(message, "12 bytes")) << message;
  EXPECT_TRUE(contains(message, "square")) << message;
}

TEST(HeightmapIoRawTest, OddByteCountAndTinyFilesAreRefused) {
  TempDir dir;
  const std::string odd = dir.file("odd.r16");
  writeBytes(odd, std::vector<std::uint8_t>(7, 0));
  auto loaded = loadHeightmap(odd);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, "7 bytes")) << loaded.error().message;

  const std::string one = dir.file("one.r16");  // a single sample: a 1 x 1 "square"
  writeBytes(one, {1, 2});
  auto tiny = loadHeightmap(one);
  ASSERT_FALSE(tiny.ok());
  EXPECT_TRUE(contains(tiny.error().message, "square")) << tiny.error().message;

  const std::string strip = dir.file("strip.r8");  // explicit 3 x 1
  writeBytes(strip, {1, 2, 3});
  LoadOptions options;
  options.raw.width = 3;
  options.raw.height = 1;
  auto thin = loadHeightmap(strip, options);
  ASSERT_FALSE(thin.ok());
  EXPECT_TRUE(contains(thin.error().message, "at least 2 x 2")) << thin.error().message;
}

TEST(HeightmapIoRawTest, OverTheMemoryLimitIsRefused) {
  TempDir dir;
  const std::string path = dir.file("big.r8");
  writeBytes(path, std::vector<std::uint8_t>(64 * 64, 7));
  LoadOptions options;
  options.maxBytes = 64 * 64 * 4 - 1;  // one byte short of the float heights
  auto loaded = loadHeightmap(path, options);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, path)) << loaded.error().message;
  EXPECT_TRUE(contains(loaded.error().message, "limit")) << loaded.error().message;
  options.maxBytes = 64 * 64 * 4;
  EXPECT_TRUE(loadHeightmap(path, options).ok());
}

// ---- SRTM .hgt ------------------------------------------------------------------------------------------

// A tile with h = (row + col) % 1000 and optional voids (as (col, row)).
std::vector<std::uint8_t> hgtTile(int side, const std::vector<std::pair<int, int>>& voids = {}) {
  std::vector<std::int16_t> samples(std::size_t(side) * side);
  for (int j = 0; j < side; ++j) {
    for (int i = 0; i < side; ++i) samples[std::size_t(j) * side + i] = std::int16_t((i + j) % 1000);
  }
  for (const auto& [i, j] : voids) samples[std::size_t(j) * side + i] = -32768;
  std::vector<std::uint8_t> bytes;
  bytes.reserve(samples.size() * 2);
  for (std::int16_t s : samples) {
    const auto u = std::uint16_t(s);
    bytes.push_back(std::uint8_t(u >> 8));
    bytes.push_back(std::uint8_t(u & 0xff));
  }
  return bytes;
}

TEST(HeightmapIoHgtTest, ThreeArcSecondTileWithVoid) {
  TempDir dir;
  const std::string path = dir.file("N45E006.hgt");
  writeBytes(path, hgtTile(1201, {{10, 20}, {11, 20}}));
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "hgt");
  EXPECT_EQ(loaded->field.width(), 1201);
  EXPECT_EQ(loaded->field.height(), 1201);
  EXPECT_EQ(loaded->voidCount, 2u);
  // Interpolated on the plane h = i + j (no wrap near the corner).
  EXPECT_NEAR(loaded->field.at(10, 20), 30.0f, 1e-3f);
  EXPECT_NEAR(loaded->field.at(11, 20), 31.0f, 1e-3f);
  EXPECT_EQ(loaded->field.at(100, 200), 300.0f);
  ASSERT_TRUE(loaded->latitude_deg.has_value());
  ASSERT_TRUE(loaded->longitude_deg.has_value());
  EXPECT_EQ(*loaded->latitude_deg, 45.0);
  EXPECT_EQ(*loaded->longitude_deg, 6.0);
  // 3" along the meridian near 45° N: 3 x 30.87 m (WGS 84).
  EXPECT_NEAR(loaded->field.spacing(), 3.0f * 30.87f, 0.05f);
}

TEST(HeightmapIoHgtTest, OneArcSecondTileSouthWestLowerCase) {
  TempDir dir;
  const std::string path = dir.file("s12w077.hgt");
  writeBytes(path, hgtTile(3601));
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->field.width(), 3601);
  EXPECT_EQ(*loaded->latitude_deg, -12.0);
  EXPECT_EQ(*loaded->longitude_deg, -77.0);
  EXPECT_NEAR(loaded->field.spacing(), 30.73f, 0.01f);  // 1" of latitude at 11.5° S
  EXPECT_EQ(loaded->field.at(3600, 0), 600.0f);         // (3600 + 0) % 1000
}

TEST(HeightmapIoHgtTest, OtherNamesHaveNoPositionButLoad) {
  TempDir dir;
  const std::string path = dir.file("alps.hgt");
  writeBytes(path, hgtTile(1201));
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_FALSE(loaded->latitude_deg.has_value());
  LoadOptions options;
  options.spacing_m = 90.0f;
  auto overridden = loadHeightmap(path, options);
  ASSERT_TRUE(overridden.ok());
  EXPECT_EQ(overridden->field.spacing(), 90.0f);
}

TEST(HeightmapIoHgtTest, WrongSizeGivesTheByteCount) {
  TempDir dir;
  const std::string path = dir.file("N00E000.hgt");
  std::vector<std::uint8_t> bytes = hgtTile(1201);
  bytes.resize(bytes.size() - 2);  // truncated by one sample
  writeBytes(path, bytes);
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  const std::string& message = loaded.error().message;
  EXPECT_TRUE(contains(message, path)) << message;
  EXPECT_TRUE(contains(message, "2884800 bytes")) << message;
  EXPECT_TRUE(contains(message, "1201")) << message;
}

TEST(HeightmapIoHgtTest, AllVoidTileIsAnError) {
  TempDir dir;
  const std::string path = dir.file("N10E010.hgt");
  // Every sample 0x8000 = -32768, the void value.
  std::vector<std::uint8_t> bytes(std::size_t(1201) * 1201 * 2, 0);
  for (std::size_t k = 0; k < bytes.size(); k += 2) bytes[k] = 0x80;
  writeBytes(path, bytes);
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, path)) << loaded.error().message;
  EXPECT_TRUE(contains(loaded.error().message, "void")) << loaded.error().message;
}

TEST(HeightmapIoHgtTest, ExplicitFormatReadsAnyName) {
  TempDir dir;
  const std::string path = dir.file("tile.bin");
  writeBytes(path, hgtTile(1201));
  LoadOptions options;
  options.format = HeightmapFormat::Hgt;
  auto loaded = loadHeightmap(path, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "hgt");
}

}  // namespace
}  // namespace krajina
