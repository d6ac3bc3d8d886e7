// A user's splat map (core/splat_files.h): weights and control maps read, resampled with corners aligned,
// normalised to 255, unpainted texels left to the rules; bad files give one clear error naming them.
#include <gtest/gtest.h>
#include <stb/stb_image_write.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "krajina/core/splat_files.h"

namespace krajina {
namespace {

namespace fs = std::filesystem;

class SplatFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("krajina-splat-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  // An 8-bit PNG of `channels` channels, texel (x, y) → its bytes.
  std::string png(const std::string& name, int w, int h, int channels,
                  const std::function<std::array<std::uint8_t, 4>(int, int)>& texel) {
    std::vector<std::uint8_t> px;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto t = texel(x, y);
        px.insert(px.end(), t.begin(), t.begin() + channels);
      }
    const std::string path = (dir / name).string();
    EXPECT_NE(stbi_write_png(path.c_str(), w, h, channels, px.data(), w * channels), 0);
    return path;
  }
  // A rules map of w × h, every texel all rock.
  static SplatMap rulesMap(int w, int h) {
    SplatMap m;
    m.width = w;
    m.height = h;
    m.layers0123.assign(std::size_t(w) * std::size_t(h), 255u);
    m.layers4567.assign(std::size_t(w) * std::size_t(h), 0u);
    return m;
  }
  static int byteOf(const SplatMap& m, int i, int j, int layer) {
    return int(std::lround(m.weight(i, j, layer) * 255.0f));
  }
  fs::path dir;
};

TEST_F(SplatFilesTest, WeightsOfTwoImagesAreNormalisedAndUnpaintedTexelsKeepTheRules) {
  // Left column: snow (layer 6) from the second image; middle: grass and scree 3:1 unnormalised; right: no
  // paint.
  const auto first = png("w0123.png", 3, 2, 4, [](int x, int) -> std::array<std::uint8_t, 4> {
    return x == 1 ? std::array<std::uint8_t, 4>{0, 20, 60, 0} : std::array<std::uint8_t, 4>{0, 0, 0, 0};
  });
  const auto second = png("w4567.png", 3, 2, 4, [](int x, int) -> std::array<std::uint8_t, 4> {
    return x == 0 ? std::array<std::uint8_t, 4>{0, 0, 200, 0} : std::array<std::uint8_t, 4>{0, 0, 0, 0};
  });
  auto user = loadSplatWeights(first, second);
  ASSERT_TRUE(user) << user.error().message;
  EXPECT_EQ(user->width, 3);
  EXPECT_EQ(user->height, 2);
  const SplatMap m = applyUserSplatMap(*user, rulesMap(3, 2));
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(byteOf(m, 0, j, int(MaterialLayer::Snow)), 255);
    EXPECT_EQ(byteOf(m, 1, j, int(MaterialLayer::Grass)), 191);  // 60 / 80 of 255, largest remainder
    EXPECT_EQ(byteOf(m, 1, j, int(MaterialLayer::Scree)), 64);
    EXPECT_EQ(byteOf(m, 2, j, int(MaterialLayer::Rock)), 255);  // the rules'
  }
}

TEST_F(SplatFilesTest, AnRgbWeightsImageWeighsThreeLayersNotAFourth) {
  const auto path = png("rgb.png", 2, 2, 3, [](int, int) -> std::array<std::uint8_t, 4> {
    return {0, 0, 255, 0};
  });
  auto user = loadSplatWeights(path);
  ASSERT_TRUE(user) << user.error().message;
  const SplatMap m = applyUserSplatMap(*user, rulesMap(2, 2));
  EXPECT_EQ(byteOf(m, 1, 1, int(MaterialLayer::Grass)), 255);
  EXPECT_EQ(byteOf(m, 1, 1, int(MaterialLayer::DryGrass)), 0);
}

TEST_F(SplatFilesTest, AControlMapGivesTheBaseAndTheOverlayTheirShares) {
  // R base, G overlay, B the overlay's share: sand under 25 % snow; then one layer named twice.
  const auto path = png("control.png", 2, 1, 3, [](int x, int) -> std::array<std::uint8_t, 4> {
    return x == 0 ? std::array<std::uint8_t, 4>{5, 6, 64, 0} : std::array<std::uint8_t, 4>{2, 2, 100, 0};
  });
  auto user = loadControlMap(path);
  ASSERT_TRUE(user) << user.error().message;
  const SplatMap m = applyUserSplatMap(*user, rulesMap(2, 1));
  EXPECT_EQ(byteOf(m, 0, 0, int(MaterialLayer::Sand)), 191);
  EXPECT_EQ(byteOf(m, 0, 0, int(MaterialLayer::Snow)), 64);
  EXPECT_EQ(byteOf(m, 1, 0, int(MaterialLayer::Grass)), 255);
}

TEST_F(SplatFilesTest, AMapOfAnotherSizeIsResampledWithItsCornersOnTheTerrainsCorners) {
  // 2 × 2 texels over a 5 × 5 terrain: the corners exact, the centre an even mix of the four.
  const auto path = png("corners.png", 2, 2, 4, [](int x, int y) -> std::array<std::uint8_t, 4> {
    std::array<std::uint8_t, 4> t{0, 0, 0, 0};
    t[std::size_t(y * 2 + x)] = 255;
    return t;
  });
  auto user = loadSplatWeights(path);
  ASSERT_TRUE(user) << user.error().message;
  const SplatMap m = applyUserSplatMap(*user, rulesMap(5, 5));
  EXPECT_EQ(byteOf(m, 0, 0, 0), 255);
  EXPECT_EQ(byteOf(m, 4, 0, 1), 255);
  EXPECT_EQ(byteOf(m, 0, 4, 2), 255);
  EXPECT_EQ(byteOf(m, 4, 4, 3), 255);
  for (int l = 0; l < 4; ++l) EXPECT_NEAR(byteOf(m, 2, 2, l), 64, 1) << l;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) {
      int sum = 0;
      for (int l = 0; l < kMaterialLayers; ++l) sum += byteOf(m, i, j, l);
      EXPECT_EQ(sum, 255) << i << "," << j;
    }
}

TEST_F(SplatFilesTest, BadFilesAreOneErrorNamingThem) {
  const auto expectError = [](const Result<UserSplatMap>& r, const std::string& names,
                              const std::string& says) {
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find(names), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(says), std::string::npos) << r.error().message;
  };
  expectError(loadSplatWeights((dir / "none.png").string()), "none.png", "cannot read");
  { std::ofstream(dir / "text.png") << "not an image"; }
  expectError(loadSplatWeights((dir / "text.png").string()), "text.png", "not a PNG or JPEG");
  const auto grey = png("grey.png", 2, 2, 1, [](int, int) -> std::array<std::uint8_t, 4> {
    return {9, 0, 0, 0};
  });
  expectError(loadSplatWeights(grey), "grey.png", "expected RGB or RGBA weights");
  const auto a = png("a.png", 2, 2, 4, [](int, int) -> std::array<std::uint8_t, 4> { return {1, 0, 0, 0}; });
  const auto b = png("b.png", 3, 2, 4, [](int, int) -> std::array<std::uint8_t, 4> { return {1, 0, 0, 0}; });
  expectError(loadSplatWeights(a, b), "b.png", "both must be one size");
  const auto ids = png("ids.png", 4, 3, 3, [](int x, int y) -> std::array<std::uint8_t, 4> {
    return {std::uint8_t(x == 2 && y == 1 ? 9 : 1), 0, 0, 0};
  });
  expectError(loadControlMap(ids), "ids.png", "texel (2, 1) names layer 9");
  expectError(loadControlMap(grey), "grey.png", "expected RGB");
  { std::ofstream(dir / "control.jpg") << "x"; }
  expectError(loadControlMap((dir / "control.jpg").string()), "control.jpg", "lossless");
}

}  // namespace
}  // namespace krajina
