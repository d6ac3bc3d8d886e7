// Heightmap I/O: PNG (greyscale 8/16-bit, terrain-RGB, Terrarium, krajina metadata) and saveHeightmapPng16.
// The test PNGs come from a small encoder here (zlib, filter 0), independent of the writer under test, so bad
// files can be made chunk by chunk.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "krajina/core/heightmap_io.h"
#include "test_support.h"

namespace krajina {
namespace {

using testing::Bytes;
using testing::TempDir;
using testing::writeBytes;

namespace fs = std::filesystem;

Bytes readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---- a minimal PNG encoder ------------------------------------------------------------------------------

void put32(Bytes& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(std::uint8_t(v >> shift));
}

void addChunk(Bytes& png, const char* type, const Bytes& data) {
  put32(png, std::uint32_t(data.size()));
  const std::size_t start = png.size();
  png.insert(png.end(), type, type + 4);
  png.insert(png.end(), data.begin(), data.end());
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), png.data() + start, uInt(data.size() + 4));
  put32(png, std::uint32_t(crc));
}

const Bytes kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

Bytes ihdr(std::uint32_t w, std::uint32_t h, int depth, int colour) {
  Bytes data;
  put32(data, w);
  put32(data, h);
  data.insert(data.end(), {std::uint8_t(depth), std::uint8_t(colour), 0, 0, 0});
  return data;
}

Bytes deflateBytes(const Bytes& raw) {
  uLongf size = compressBound(uLong(raw.size()));
  Bytes out(size);
  EXPECT_EQ(compress2(out.data(), &size, raw.data(), uLong(raw.size()), 6), Z_OK);
  out.resize(size);
  return out;
}

int channelsOf(int colour) {
  return colour == 0 ? 1 : colour == 4 ? 2 : colour == 2 ? 3 : colour == 6 ? 4 : 1;
}

// samples: rows of packed big-endian samples, no filter bytes.
Bytes makePng(std::uint32_t w, std::uint32_t h, int depth, int colour, const Bytes& samples,
              const std::vector<std::pair<std::string, std::string>>& texts = {}, const Bytes& palette = {}) {
  const std::size_t row_bytes = std::size_t(w) * std::size_t(channelsOf(colour)) * std::size_t(depth) / 8;
  EXPECT_EQ(samples.size(), row_bytes * h);
  Bytes raw;
  for (std::uint32_t j = 0; j < h; ++j) {
    raw.push_back(0);
    raw.insert(raw.end(), samples.begin() + std::ptrdiff_t(j * row_bytes),
               samples.begin() + std::ptrdiff_t((j + 1) * row_bytes));
  }
  Bytes png = kSignature;
  addChunk(png, "IHDR", ihdr(w, h, depth, colour));
  if (!palette.empty()) addChunk(png, "PLTE", palette);
  for (const auto& [key, text] : texts) {
    Bytes data(key.begin(), key.end());
    data.push_back(0);
    data.insert(data.end(), text.begin(), text.end());
    addChunk(png, "tEXt", data);
  }
  addChunk(png, "IDAT", deflateBytes(raw));
  addChunk(png, "IEND", {});
  return png;
}

Bytes grey16(const std::vector<std::uint16_t>& codes) {
  Bytes out;
  for (std::uint16_t c : codes) {
    out.push_back(std::uint8_t(c >> 8));
    out.push_back(std::uint8_t(c & 0xff));
  }
  return out;
}

// ---- greyscale ------------------------------------------------------------------------------------------

TEST(HeightmapIoPngTest, Greyscale16) {
  TempDir dir;
  const std::string path = dir.file("unreal.png");
  const std::vector<std::uint16_t> codes = {0, 1, 65535, 30000, 40000, 12345};
  writeBytes(path, makePng(3, 2, 16, 0, grey16(codes)));
  LoadOptions options;
  options.heightRange_m = 2000.0f;
  auto loaded = loadHeightmap(path, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "png16");
  EXPECT_EQ(loaded->field.width(), 3);
  EXPECT_EQ(loaded->field.height(), 2);
  EXPECT_EQ(loaded->field.spacing(), 10.0f);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(loaded->field.at(k % 3, k / 3), float(codes[std::size_t(k)]) / 65535.0f * 2000.0f, 1e-3f)
        << k;
  }
}

TEST(HeightmapIoPngTest, Greyscale8AndSignatureWinsOverExtension) {
  TempDir dir;
  const std::string path = dir.file("height.dat");  // no .png: the signature says PNG
  writeBytes(path, makePng(2, 2, 8, 0, {0, 51, 204, 255}));
  LoadOptions options;
  options.heightRange_m = 255.0f;
  options.heightScale = 2.0f;
  options.flipVertical = true;
  auto loaded = loadHeightmap(path, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "png8");
  EXPECT_NEAR(loaded->field.at(0, 0), 408.0f, 1e-3f);  // flipped: file row 1 first
  EXPECT_NEAR(loaded->field.at(1, 1), 102.0f, 1e-3f);
}

TEST(HeightmapIoPngTest, GreyscaleWithAlphaUsesTheGrey) {
  TempDir dir;
  const std::string path = dir.file("ga.png");
  writeBytes(path, makePng(2, 2, 8, 4, {10, 255, 20, 0, 30, 128, 40, 255}));
  LoadOptions options;
  options.heightRange_m = 255.0f;
  auto loaded = loadHeightmap(path, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_NEAR(loaded->field.at(1, 0), 20.0f, 1e-3f);
  EXPECT_NEAR(loaded->field.at(0, 1), 30.0f, 1e-3f);
}

TEST(HeightmapIoPngTest, KrajinaMetadataGivesRangeAndSpacing) {
  TempDir dir;
  const std::string path = dir.file("meta.png");
  writeBytes(path,
             makePng(2, 2, 16, 0, grey16({0, 65535, 32768, 16384}),
                     {{"krajina:spacing_m", "2.5"}, {"krajina:min_m", "-100"}, {"krajina:max_m", "900"}}));
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->field.spacing(), 2.5f);
  EXPECT_FLOAT_EQ(loaded->field.at(0, 0), -100.0f);
  EXPECT_FLOAT_EQ(loaded->field.at(1, 0), 900.0f);
  EXPECT_NEAR(loaded->field.at(0, 1), -100.0f + 32768.0f / 65535.0f * 1000.0f, 1e-3f);
}

TEST(HeightmapIoPngTest, BadMetadataIsAnError) {
  TempDir dir;
  const std::string path = dir.file("badmeta.png");
  writeBytes(path,
             makePng(2, 2, 16, 0, grey16({0, 1, 2, 3}), {{"krajina:min_m", "low"}, {"krajina:max_m", "9"}}));
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, path)) << loaded.error().message;
  EXPECT_TRUE(contains(loaded.error().message, "krajina:min_m")) << loaded.error().message;
}

// ---- terrain-RGB and Terrarium --------------------------------------------------------------------------

TEST(HeightmapIoPngTest, ColourPngInAutoModeAsksForTheEncoding) {
  TempDir dir;
  const std::string path = dir.file("tile.png");
  writeBytes(path, makePng(2, 2, 8, 2, Bytes(12, 100)));
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  const std::string& message = loaded.error().message;
  EXPECT_TRUE(contains(message, path)) << message;
  EXPECT_TRUE(contains(message, "terrain-rgb")) << message;
  EXPECT_TRUE(contains(message, "terrarium")) << message;
}

TEST(HeightmapIoPngTest, TerrainRgbDecodes) {
  TempDir dir;
  const std::string path = dir.file("mapbox.png");
  // (1, 134, 160) → 0 m; (0, 0, 0) → -10000 m; (1, 135, 0) → 0.0 + (256 - 160)·0.1 = 9.6 m; RGBA.
  const Bytes pixels = {1, 134, 160, 255, 0, 0, 0, 255, 1, 135, 0, 255, 255, 255, 255, 255};
  writeBytes(path, makePng(2, 2, 8, 6, pixels));
  LoadOptions options;
  options.format = HeightmapFormat::TerrainRgb;
  auto loaded = loadHeightmap(path, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "terrain-rgb");
  EXPECT_NEAR(loaded->field.at(0, 0), 0.0f, 1e-3f);
  EXPECT_NEAR(loaded->field.at(1, 0), -10000.0f, 1e-3f);
  EXPECT_NEAR(loaded->field.at(0, 1), 9.6f, 1e-3f);
  EXPECT_NEAR(loaded->field.at(1, 1), -10000.0f + 16777215.0f * 0.1f, 1.0f);
}

TEST(HeightmapIoPngTest, TerrariumDecodes) {
  TempDir dir;
  const std::string path = dir.file("terrarium.png");
  // (128, 0, 0) → 0; (127, 255, 128) → -0.5; (136, 184, 0) → 2232 (Mont Blanc-ish region); (0,0,0) → -32768.
  const Bytes pixels = {128, 0, 0, 127, 255, 128, 136, 184, 0, 0, 0, 0};
  writeBytes(path, makePng(2, 2, 8, 2, pixels));
  LoadOptions options;
  options.format = HeightmapFormat::Terrarium;
  auto loaded = loadHeightmap(path, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "terrarium");
  EXPECT_FLOAT_EQ(loaded->field.at(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(loaded->field.at(1, 0), -0.5f);
  EXPECT_FLOAT_EQ(loaded->field.at(0, 1), 2232.0f);
  EXPECT_FLOAT_EQ(loaded->field.at(1, 1), -32768.0f);
}

TEST(HeightmapIoPngTest, GreyscaleIsNotTerrainRgb) {
  TempDir dir;
  const std::string path = dir.file("grey.png");
  writeBytes(path, makePng(2, 2, 8, 0, {1, 2, 3, 4}));
  LoadOptions options;
  options.format = HeightmapFormat::TerrainRgb;
  auto loaded = loadHeightmap(path, options);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, "greyscale")) << loaded.error().message;
}

TEST(HeightmapIoPngTest, PalettePngNeedsAnEncoding) {
  TempDir dir;
  const std::string path = dir.file("palette.png");
  writeBytes(path, makePng(2, 2, 8, 3, {0, 1, 1, 0}, {}, {128, 0, 0, 128, 1, 0}));
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, "colour type 3")) << loaded.error().message;
  LoadOptions options;
  options.format = HeightmapFormat::Terrarium;
  auto decoded = loadHeightmap(path, options);
  ASSERT_TRUE(decoded.ok()) << decoded.error().message;
  EXPECT_FLOAT_EQ(decoded->field.at(1, 0), 1.0f);
}

// ---- bad files ------------------------------------------------------------------------------------------

TEST(HeightmapIoPngTest, NonPngWithPngExtensionIsRefused) {
  TempDir dir;
  const std::string path = dir.file("fake.png");
  const std::string text = "this is a text file pretending to be a PNG\n";
  writeBytes(path, Bytes(text.begin(), text.end()));
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, path)) << loaded.error().message;
  EXPECT_TRUE(contains(loaded.error().message, "not a PNG")) << loaded.error().message;
}

TEST(HeightmapIoPngTest, TruncatedFileIsAnError) {
  TempDir dir;
  std::mt19937 rng(3);
  std::vector<std::uint16_t> codes(64 * 64);
  for (auto& c : codes) c = std::uint16_t(rng());  // incompressible: the IDAT is long
  Bytes png = makePng(64, 64, 16, 0, grey16(codes));
  const std::string half = dir.file("half.png");
  writeBytes(half, Bytes(png.begin(), png.begin() + std::ptrdiff_t(png.size() / 2)));
  auto loaded = loadHeightmap(half);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, half)) << loaded.error().message;
  EXPECT_TRUE(contains(loaded.error().message, "truncated")) << loaded.error().message;

  const std::string header_only = dir.file("header_only.png");  // cut inside IHDR
  writeBytes(header_only, Bytes(png.begin(), png.begin() + 20));
  auto cut = loadHeightmap(header_only);
  ASSERT_FALSE(cut.ok());
  EXPECT_TRUE(contains(cut.error().message, "truncated")) << cut.error().message;

  const std::string no_end = dir.file("no_iend.png");  // every chunk whole, IEND missing
  writeBytes(no_end, Bytes(png.begin(), png.end() - 12));
  auto no_iend = loadHeightmap(no_end);
  ASSERT_FALSE(no_iend.ok());
  EXPECT_TRUE(contains(no_iend.error().message, "IEND")) << no_iend.error().message;
}

TEST(HeightmapIoPngTest, CorruptImageDataReportsStb) {
  TempDir dir;
  const std::string path = dir.file("corrupt.png");
  Bytes png = makePng(4, 4, 16, 0, grey16(std::vector<std::uint16_t>(16, 500)));
  // The IDAT data starts after signature (8), IHDR (25) and IDAT's length + type (8): break its zlib header.
  png[8 + 25 + 8] = 0xff;
  png[8 + 25 + 9] = 0xff;
  writeBytes(path, png);
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, path)) << loaded.error().message;
  EXPECT_TRUE(contains(loaded.error().message, "stb_image")) << loaded.error().message;
}

TEST(HeightmapIoPngTest, ZeroDimensionsAreRefused) {
  TempDir dir;
  const std::string path = dir.file("zero.png");
  Bytes png = kSignature;
  addChunk(png, "IHDR", ihdr(0, 16, 16, 0));
  addChunk(png, "IDAT", deflateBytes({}));
  addChunk(png, "IEND", {});
  writeBytes(path, png);
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, path)) << loaded.error().message;
  EXPECT_TRUE(contains(loaded.error().message, "zero dimensions")) << loaded.error().message;
}

TEST(HeightmapIoPngTest, AbsurdDimensionsAreRefusedBeforeDecoding) {
  TempDir dir;
  const std::string path = dir.file("huge.png");
  // A 45-byte file claiming 100000 x 100000 16-bit samples (40 GB of floats); a short valid zlib stream
  // follows, so only the size check can stop it before stb allocates.
  Bytes png = kSignature;
  addChunk(png, "IHDR", ihdr(100000, 100000, 16, 0));
  addChunk(png, "IDAT", deflateBytes(Bytes(100, 0)));
  addChunk(png, "IEND", {});
  writeBytes(path, png);
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  const std::string& message = loaded.error().message;
  EXPECT_TRUE(contains(message, path)) << message;
  EXPECT_TRUE(contains(message, "100000 x 100000")) << message;
  EXPECT_TRUE(contains(message, "maxBytes")) << message;
}

TEST(HeightmapIoPngTest, MaxBytesAppliesToOrdinaryPngs) {
  TempDir dir;
  const std::string path = dir.file("small.png");
  writeBytes(path, makePng(8, 8, 8, 0, Bytes(64, 9)));
  LoadOptions options;
  options.maxBytes = 8 * 8 * 4 - 1;
  EXPECT_FALSE(loadHeightmap(path, options).ok());
  options.maxBytes = 8 * 8 * 4;
  EXPECT_TRUE(loadHeightmap(path, options).ok());
}

TEST(HeightmapIoPngTest, ThinImagesAreRefused) {
  TempDir dir;
  const std::string path = dir.file("line.png");
  writeBytes(path, makePng(5, 1, 8, 0, Bytes(5, 1)));
  auto loaded = loadHeightmap(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_TRUE(contains(loaded.error().message, "at least 2 x 2")) << loaded.error().message;
}

TEST(HeightmapIoPngTest, CorruptHeaderIsRefused) {
  TempDir dir;
  Bytes png = makePng(2, 2, 8, 0, {1, 2, 3, 4});
  Bytes bad_crc = png;
  bad_crc[8 + 8 + 12] ^= 0x01;  // IHDR's interlace byte: the CRC no longer matches
  const std::string crc_path = dir.file("crc.png");
  writeBytes(crc_path, bad_crc);
  auto crc = loadHeightmap(crc_path);
  ASSERT_FALSE(crc.ok());
  EXPECT_TRUE(contains(crc.error().message, "CRC")) << crc.error().message;

  Bytes bad_type = kSignature;
  addChunk(bad_type, "IHDR", ihdr(2, 2, 8, 5));  // colour type 5 does not exist
  addChunk(bad_type, "IEND", {});
  const std::string type_path = dir.file("type.png");
  writeBytes(type_path, bad_type);
  auto type = loadHeightmap(type_path);
  ASSERT_FALSE(type.ok());
  EXPECT_TRUE(contains(type.error().message, "colour type 5")) << type.error().message;
}

// ---- saveHeightmapPng16 ---------------------------------------------------------------------------------

TEST(HeightmapIoPngTest, SaveAndLoadRoundTrip) {
  TempDir dir;
  const std::string path = dir.file("roundtrip.png");
  const int w = 37, h = 23;
  std::vector<float> heights(std::size_t(w) * h);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> noise(-3.0f, 3.0f);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      heights[std::size_t(j) * w + i] =
          800.0f * std::sin(0.2f * float(i)) * std::cos(0.3f * float(j)) + noise(rng);
    }
  }
  heights[5] = -1234.567f;
  heights[77] = 3456.789f;
  const Heightfield field(w, h, 1.75f, heights);
  ASSERT_TRUE(saveHeightmapPng16(path, field).ok());
  EXPECT_FALSE(fs::exists(path + ".krajina-tmp"));

  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->format, "png16");
  EXPECT_EQ(loaded->field.width(), w);
  EXPECT_EQ(loaded->field.height(), h);
  EXPECT_EQ(loaded->field.spacing(), 1.75f);
  EXPECT_EQ(loaded->field.minHeight(), -1234.567f);  // min and max are stored exactly
  EXPECT_EQ(loaded->field.maxHeight(), 3456.789f);
  // Half a code step, plus float rounding of values up to ~3500 m.
  const float tolerance = (3456.789f + 1234.567f) / 65535.0f / 2.0f + 1e-3f;
  float worst = 0.0f;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) worst = std::max(worst, std::abs(loaded->field.at(i, j) - field.at(i, j)));
  }
  EXPECT_LE(worst, tolerance);
  EXPECT_GT(worst, 0.0f);  // the quantisation is real: the test can tell
}

TEST(HeightmapIoPngTest, SavedFileIsPlainPng) {
  TempDir dir;
  const std::string path = dir.file("plain.png");
  const Heightfield field(3, 2, 5.0f, {0.0f, 50.0f, 100.0f, 25.0f, 75.0f, 100.0f});
  ASSERT_TRUE(saveHeightmapPng16(path, field).ok());
  const Bytes bytes = readBytes(path);
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(Bytes(bytes.begin(), bytes.begin() + 8), kSignature);
  EXPECT_EQ(bytes[8 + 8 + 8], 16);  // bit depth
  EXPECT_EQ(bytes[8 + 8 + 9], 0);   // greyscale
  // Without its metadata (format png, heightRange 65535: 1 m per code) the codes are min..max over 0..65535.
  std::string all(bytes.begin(), bytes.end());
  EXPECT_TRUE(contains(all, "krajina:spacing_m")) << "tEXt missing";
  const std::string stripped = dir.file("stripped.png");
  Bytes no_text = kSignature;
  std::size_t offset = 8;
  while (offset + 12 <= bytes.size()) {
    const std::uint32_t length = (std::uint32_t(bytes[offset]) << 24) |
                                 (std::uint32_t(bytes[offset + 1]) << 16) |
                                 (std::uint32_t(bytes[offset + 2]) << 8) | std::uint32_t(bytes[offset + 3]);
    const bool text = std::memcmp(&bytes[offset + 4], "tEXt", 4) == 0;
    if (!text)
      no_text.insert(no_text.end(), bytes.begin() + std::ptrdiff_t(offset),
                     bytes.begin() + std::ptrdiff_t(offset + 12 + length));
    offset += 12 + length;
  }
  writeBytes(stripped, no_text);
  LoadOptions options;
  options.heightRange_m = 65535.0f;
  auto codes = loadHeightmap(stripped, options);
  ASSERT_TRUE(codes.ok()) << codes.error().message;
  EXPECT_EQ(codes->field.spacing(), 10.0f);
  EXPECT_FLOAT_EQ(codes->field.at(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(codes->field.at(1, 0), 32768.0f);  // 50/100 · 65535 = 32767.5, rounded half away from zero
  EXPECT_FLOAT_EQ(codes->field.at(2, 0), 65535.0f);
  EXPECT_FLOAT_EQ(codes->field.at(0, 1), 16384.0f);  // 16383.75
}

TEST(HeightmapIoPngTest, SaveFlatFieldRoundTripsExactly) {
  TempDir dir;
  const std::string path = dir.file("flat.png");
  const Heightfield field(4, 4, 0.5f, std::vector<float>(16, 123.25f));
  ASSERT_TRUE(saveHeightmapPng16(path, field).ok());
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  for (float v : loaded->field.heights()) EXPECT_EQ(v, 123.25f);
  EXPECT_EQ(loaded->field.spacing(), 0.5f);
}

TEST(HeightmapIoPngTest, SaveLargeFieldUsesSeveralIdatChunks) {
  // 600 x 600 noise is > 256 KiB compressed: the writer's chunking and zlib streaming are exercised.
  TempDir dir;
  const std::string path = dir.file("large.png");
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> noise(0.0f, 1000.0f);
  std::vector<float> heights(600 * 600);
  for (float& v : heights) v = noise(rng);
  const Heightfield field(600, 600, 3.0f, heights);
  ASSERT_TRUE(saveHeightmapPng16(path, field).ok());
  auto loaded = loadHeightmap(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  float worst = 0.0f;
  for (std::size_t k = 0; k < heights.size(); ++k) {
    worst = std::max(worst, std::abs(loaded->field.heights()[k] - heights[k]));
  }
  EXPECT_LE(worst, 1000.0f / 65535.0f / 2.0f + 1e-4f);
}

TEST(HeightmapIoPngTest, SaveRefusesBadFieldsAndPaths) {
  TempDir dir;
  Heightfield field(2, 2, 1.0f, {0.0f, 1.0f, 2.0f, 3.0f});
  const std::string missing_dir = dir.file("no/such/dir/out.png");
  auto no_dir = saveHeightmapPng16(missing_dir, field);
  ASSERT_FALSE(no_dir.ok());
  EXPECT_TRUE(contains(no_dir.error().message, missing_dir)) << no_dir.error().message;

  field.at(1, 1) = std::numeric_limits<float>::quiet_NaN();
  const std::string path = dir.file("nan.png");
  auto nan = saveHeightmapPng16(path, field);
  ASSERT_FALSE(nan.ok());
  EXPECT_TRUE(contains(nan.error().message, "(1, 1)")) << nan.error().message;
  EXPECT_FALSE(fs::exists(path));

  EXPECT_FALSE(saveHeightmapPng16(dir.file("empty.png"), Heightfield()).ok());
}

}  // namespace
}  // namespace krajina
