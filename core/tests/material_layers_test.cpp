#include <gtest/gtest.h>

#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <glm/vec3.hpp>

#include "krajina/core/material_layers.h"

namespace krajina {
namespace {

glm::vec3 texel(std::uint32_t t) {
  return {srgb8ToLinear(std::uint8_t(t & 0xFF)), srgb8ToLinear(std::uint8_t((t >> 8) & 0xFF)),
          srgb8ToLinear(std::uint8_t((t >> 16) & 0xFF))};
}
float luminance(const glm::vec3& c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

TEST(MaterialLayersTest, DeterministicBySeed) {
  auto a = synthesizeLayerSet(32, 7, 2), b = synthesizeLayerSet(32, 7, 1), c = synthesizeLayerSet(32, 8, 2);
  ASSERT_TRUE(a && b && c);
  for (int l = 0; l < kMaterialLayers; ++l) {
    EXPECT_EQ(a->layers[std::size_t(l)].albedoHeight, b->layers[std::size_t(l)].albedoHeight) << l;
    EXPECT_EQ(a->layers[std::size_t(l)].normal, b->layers[std::size_t(l)].normal) << l;
    EXPECT_NE(a->layers[std::size_t(l)].albedoHeight, c->layers[std::size_t(l)].albedoHeight) << l;
  }
}

TEST(MaterialLayersTest, LayersLookLikeTheirSurfaces) {
  auto set = synthesizeLayerSet(64, 1, 2);
  ASSERT_TRUE(set);
  const auto mean = [&](MaterialLayer l) {
    return set->meanAlbedo[std::size_t(l)];
  };
  EXPECT_GT(luminance(mean(MaterialLayer::Snow)), 0.5f);
  EXPECT_LT(luminance(mean(MaterialLayer::Grass)), 0.2f);
  EXPECT_GT(mean(MaterialLayer::Grass).y, mean(MaterialLayer::Grass).x);  // green
  EXPECT_GT(mean(MaterialLayer::Ice).z, mean(MaterialLayer::Ice).x);      // blue
  EXPECT_GT(mean(MaterialLayer::Sand).x, mean(MaterialLayer::Sand).z);    // warm
  EXPECT_GT(luminance(mean(MaterialLayer::Sand)), luminance(mean(MaterialLayer::Soil)));
  for (int l = 0; l < kMaterialLayers; ++l) {
    const auto& img = set->layers[std::size_t(l)];
    ASSERT_EQ(img.albedoHeight.size(), 64u * 64u);
    ASSERT_EQ(img.normal.size(), 64u * 64u);
    // Every layer has detail: its luminance and its height vary.
    float lo = 1.0f, hi = 0.0f;
    int hlo = 255, hhi = 0;
    for (std::uint32_t t : img.albedoHeight) {
      lo = std::min(lo, luminance(texel(t)));
      hi = std::max(hi, luminance(texel(t)));
      hlo = std::min(hlo, int(t >> 24));
      hhi = std::max(hhi, int(t >> 24));
    }
    EXPECT_GT(hi - lo, 0.02f) << kMaterialLayerNames[std::size_t(l)];
    EXPECT_GT(hhi - hlo, 40) << kMaterialLayerNames[std::size_t(l)];
    EXPECT_GT(set->tile_m[std::size_t(l)], 0.0f);
    EXPECT_EQ(set->source[std::size_t(l)], "procedural");
  }
}

TEST(MaterialLayersTest, TilesWithoutASeam) {
  // The step across the wrap (last column → first) is no larger than the steps inside.
  const int n = 128;
  auto set = synthesizeLayerSet(n, 3, 2);
  ASSERT_TRUE(set);
  for (int l = 0; l < kMaterialLayers; ++l) {
    const auto& px = set->layers[std::size_t(l)].albedoHeight;
    double inside = 0.0, wrap = 0.0, inside_v = 0.0, wrap_v = 0.0;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i + 1 < n; ++i)
        inside += std::abs(int(px[std::size_t(j * n + i + 1)] >> 24) - int(px[std::size_t(j * n + i)] >> 24));
      wrap += std::abs(int(px[std::size_t(j * n)] >> 24) - int(px[std::size_t(j * n + n - 1)] >> 24));
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j + 1 < n; ++j)
        inside_v +=
            std::abs(int(px[std::size_t((j + 1) * n + i)] >> 24) - int(px[std::size_t(j * n + i)] >> 24));
      wrap_v += std::abs(int(px[std::size_t(i)] >> 24) - int(px[std::size_t((n - 1) * n + i)] >> 24));
    }
    EXPECT_LT(wrap / n, 2.5 * inside / (n * (n - 1)) + 1.0) << kMaterialLayerNames[std::size_t(l)];
    EXPECT_LT(wrap_v / n, 2.5 * inside_v / (n * (n - 1)) + 1.0) << kMaterialLayerNames[std::size_t(l)];
  }
}

TEST(MaterialLayersTest, NormalsLeanAwayFromRisingHeight) {
  auto set = synthesizeLayerSet(64, 1, 1);
  ASSERT_TRUE(set);
  const auto& img = set->layers[int(MaterialLayer::Rock)];
  double agree = 0.0, total = 0.0;
  for (int j = 0; j < 64; ++j)
    for (int i = 1; i + 1 < 64; ++i) {
      const int rise = int(img.albedoHeight[std::size_t(j * 64 + i + 1)] >> 24) -
                       int(img.albedoHeight[std::size_t(j * 64 + i - 1)] >> 24);
      const int nx = int(img.normal[std::size_t(j * 64 + i)] & 0xFF) - 128;
      if (std::abs(rise) < 8) continue;
      total += 1.0;
      agree += (rise > 0) == (nx < 0) ? 1.0 : 0.0;
    }
  ASSERT_GT(total, 100.0);
  EXPECT_GT(agree / total, 0.95);
}

TEST(MaterialLayersTest, RefusesBadSizes) {
  for (int size : {0, 8, 100, 8192}) {
    auto set = synthesizeLayerSet(size, 1);
    ASSERT_FALSE(set) << size;
    EXPECT_NE(set.error().message.find("power of two"), std::string::npos);
  }
}

TEST(DetailTextureTest, MeanNearHalfAndVaried) {
  const auto d = synthesizeDetailTexture(128, 1);
  ASSERT_EQ(d.size(), 128u * 128u);
  double sum = 0.0;
  int lo = 255, hi = 0;
  for (std::uint8_t x : d) {
    sum += x;
    lo = std::min(lo, int(x));
    hi = std::max(hi, int(x));
  }
  EXPECT_NEAR(sum / double(d.size()), 128.0, 3.0);
  EXPECT_GT(hi - lo, 60);
  EXPECT_EQ(d, synthesizeDetailTexture(128, 1));
}

}  // namespace
}  // namespace krajina

namespace krajina {
namespace {

// A minimal RGB PNG (one IDAT, filter 0), enough for stb_image.
void writeRgbPng(const std::filesystem::path& path, int w, int h,
                 const std::function<glm::u8vec3(int, int)>& px) {
  std::vector<std::uint8_t> raw;
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);
    for (int x = 0; x < w; ++x) {
      const glm::u8vec3 c = px(x, y);
      raw.insert(raw.end(), {c.x, c.y, c.z});
    }
  }
  uLongf zlen = compressBound(uLong(raw.size()));
  std::vector<std::uint8_t> z(zlen);
  ASSERT_EQ(compress(z.data(), &zlen, raw.data(), uLong(raw.size())), Z_OK);
  z.resize(zlen);
  std::ofstream f(path, std::ios::binary);
  const auto be32 = [&](std::uint32_t v) {
    const char b[4] = {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    f.write(b, 4);
  };
  const auto chunk = [&](const char* type, const std::vector<std::uint8_t>& data) {
    be32(std::uint32_t(data.size()));
    std::vector<std::uint8_t> td(type, type + 4);
    td.insert(td.end(), data.begin(), data.end());
    f.write(reinterpret_cast<const char*>(td.data()), std::streamsize(td.size()));
    be32(std::uint32_t(crc32(0, td.data(), uInt(td.size()))));
  };
  f.write("\x89PNG\r\n\x1a\n", 8);
  chunk("IHDR", {0, 0, std::uint8_t(w >> 8), std::uint8_t(w), 0, 0, std::uint8_t(h >> 8), std::uint8_t(h), 8,
                 2, 0, 0, 0});
  chunk("IDAT", z);
  chunk("IEND", {});
}

class LayerFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() /
          ("krajina-layers-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::filesystem::path dir;
};

TEST_F(LayerFilesTest, FindsAPbrSetByNamingAndResamplesIt) {
  std::filesystem::create_directories(dir / "Rock023_1K");
  writeRgbPng(dir / "Rock023_1K" / "Rock023_1K_Color.png", 20, 20,
              [](int, int) { return glm::u8vec3(200, 100, 50); });
  writeRgbPng(dir / "Rock023_1K" / "Rock023_1K_NormalGL.png", 20, 20,
              [](int, int) { return glm::u8vec3(128, 200, 255); });
  writeRgbPng(dir / "Rock023_1K" / "Rock023_1K_Displacement.png", 20, 20,
              [](int x, int) { return glm::u8vec3(std::uint8_t(x * 12)); });
  writeRgbPng(dir / "Rock023_1K" / "Unrelated.png", 4, 4, [](int, int) { return glm::u8vec3(0); });
  auto set = synthesizeLayerSet(32, 1, 1);
  ASSERT_TRUE(set);
  const auto procedural_grass = set->layers[int(MaterialLayer::Grass)].albedoHeight;
  std::array<LayerFiles, kMaterialLayers> files;
  files[int(MaterialLayer::Rock)].path = (dir / "Rock023_1K").string();
  ASSERT_TRUE(loadLayerFiles(*set, files).ok());
  const auto& rock = set->layers[int(MaterialLayer::Rock)];
  ASSERT_EQ(rock.albedoHeight.size(), 32u * 32u);  // resampled from 20² to the set's 32²
  EXPECT_EQ(rock.albedoHeight[5] & 0xFFFFFFu, 200u | 100u << 8 | 50u << 16);
  EXPECT_EQ(rock.normal[5], std::uint16_t(128 | 200 << 8));
  EXPECT_LT(rock.albedoHeight[32 * 4 + 2] >> 24, rock.albedoHeight[32 * 4 + 20] >> 24);  // the height ramp
  EXPECT_NE(set->source[int(MaterialLayer::Rock)].find("Rock023_1K_Color.png"), std::string::npos);
  EXPECT_NEAR(set->meanAlbedo[int(MaterialLayer::Rock)].x, srgb8ToLinear(200), 1e-3f);
  EXPECT_EQ(set->layers[int(MaterialLayer::Grass)].albedoHeight, procedural_grass);  // untouched
  EXPECT_EQ(set->source[int(MaterialLayer::Grass)], "procedural");
}

TEST_F(LayerFilesTest, AnAlbedoFileFindsItsSiblingsAndDirectXNormalsAreFlipped) {
  writeRgbPng(dir / "Grass004_Color.png", 8, 8, [](int, int) { return glm::u8vec3(40, 90, 20); });
  writeRgbPng(dir / "Grass004_NormalDX.png", 8, 8, [](int, int) { return glm::u8vec3(128, 60, 255); });
  writeRgbPng(dir / "Other_NormalGL.png", 8, 8, [](int, int) { return glm::u8vec3(0, 0, 255); });
  auto set = synthesizeLayerSet(16, 1, 1);
  ASSERT_TRUE(set);
  std::array<LayerFiles, kMaterialLayers> files;
  files[int(MaterialLayer::Grass)].path = (dir / "Grass004_Color.png").string();
  ASSERT_TRUE(loadLayerFiles(*set, files).ok());
  EXPECT_EQ(set->layers[int(MaterialLayer::Grass)].normal[0], std::uint16_t(128 | (255 - 60) << 8));
}

TEST_F(LayerFilesTest, BadFilesAreErrorsNamingThem) {
  auto set = synthesizeLayerSet(16, 1, 1);
  ASSERT_TRUE(set);
  std::array<LayerFiles, kMaterialLayers> files;
  const auto error = [&](const std::string& path) {
    files[int(MaterialLayer::Snow)].path = path;
    const Status st = loadLayerFiles(*set, files);
    EXPECT_FALSE(st.ok()) << path;
    return st.ok() ? std::string() : st.error().message;
  };
  EXPECT_NE(error((dir / "missing").string()).find("no such texture file or directory (layer snow)"),
            std::string::npos);
  EXPECT_NE(error(dir.string()).find("no *_Color"), std::string::npos);  // a directory without an albedo
  std::ofstream(dir / "Snow_Color.png") << "not a png";
  const std::string garbage = error((dir / "Snow_Color.png").string());
  EXPECT_NE(garbage.find("Snow_Color.png: not a PNG or JPEG texture"), std::string::npos) << garbage;
}

}  // namespace
}  // namespace krajina
