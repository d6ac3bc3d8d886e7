#include "krajina/core/sky.h"

#include <cmath>

#include <gtest/gtest.h>

namespace krajina {
namespace {

TEST(SkyChoicesTest, NamesRoundTripAndUnknownNamesAreRefused) {
  for (std::string_view name : skyModelNames()) EXPECT_EQ(skyModelName(*parseSkyModel(name)), name);
  for (std::string_view name : skyTierNames()) EXPECT_EQ(skyTierName(*parseSkyTier(name)), name);
  for (std::string_view name : sunShapeNames()) EXPECT_EQ(sunShapeName(*parseSunShape(name)), name);
  EXPECT_EQ(parseSkyModel("thesis3"), SkyModel::Thesis3);
  EXPECT_FALSE(parseSkyModel("Physical"));  // names are exact, lower case
  EXPECT_FALSE(parseSkyModel("thesis4"));
  EXPECT_FALSE(parseSkyTier(""));
  EXPECT_FALSE(parseSunShape("cube"));
  EXPECT_EQ(parseSunShape("sphere"), SunShape::Sphere);
  EXPECT_TRUE(isThesisSky(SkyModel::Thesis1));
  EXPECT_FALSE(isThesisSky(SkyModel::Physical));
}

TEST(SkyChoicesTest, AutoTierIsVertexOnSoftwareRenderersOnly) {
  EXPECT_TRUE(isSoftwareRenderer("llvmpipe (LLVM 15.0.6, 256 bits)"));
  EXPECT_TRUE(isSoftwareRenderer("Google SwiftShader"));
  EXPECT_TRUE(isSoftwareRenderer("softpipe"));
  EXPECT_FALSE(isSoftwareRenderer("NVIDIA H100 80GB HBM3/PCIe/SSE2"));
  EXPECT_FALSE(isSoftwareRenderer("AMD Radeon RX 7900 XTX (radeonsi, navi31, LLVM 15.0.7, DRM 3.54)"));
  EXPECT_EQ(resolveSkyTier(SkyTier::Auto, "llvmpipe (LLVM 15.0.6, 256 bits)"), SkyTier::Vertex);
  EXPECT_EQ(resolveSkyTier(SkyTier::Auto, "NVIDIA GeForce RTX 4090/PCIe/SSE2"), SkyTier::Pixel);
  EXPECT_EQ(resolveSkyTier(SkyTier::Pixel, "llvmpipe"), SkyTier::Pixel);
  EXPECT_EQ(resolveSkyTier(SkyTier::Vertex, "NVIDIA"), SkyTier::Vertex);
}

TEST(AutoExposureTest, BrighterForALowerSunWithinItsLimits) {
  const glm::vec3 noon(0.85f, 0.80f, 0.70f);
  EXPECT_NEAR(autoExposure(noon, std::sin(50.0 * 3.14159265 / 180.0)), 1.09, 0.05);
  double previous = 0.0;
  for (double e = 90.0; e >= -10.0; e -= 5.0) {
    const double x = autoExposure(noon * float(std::max(0.1, std::sin(e * 3.14159265 / 180.0))),
                                  std::sin(e * 3.14159265 / 180.0));
    EXPECT_GE(x, previous) << e;
    EXPECT_GE(x, 0.5);
    EXPECT_LE(x, 5.0);
    previous = x;
  }
  EXPECT_EQ(autoExposure(glm::vec3(0.0f), -0.5), 5.0);   // night: the upper limit
  EXPECT_EQ(autoExposure(glm::vec3(100.0f), 1.0), 0.5);  // a sun brighter than the real one: the lower limit
}

TEST(SunSpriteTest, OpaqueLimbDarkenedDiscInsideATransparentGlow) {
  const int n = 64;
  const auto rgba = makeSunSprite(n, 0.25f);
  ASSERT_EQ(rgba.size(), std::size_t(n * n * 4));
  auto texel = [&](int x, int y, int c) {
    return int(rgba[(std::size_t(y) * n + std::size_t(x)) * 4 + c]);
  };
  // Centre: opaque and full brightness; inside the disc near its edge: opaque, darker (limb darkening).
  EXPECT_EQ(texel(31, 31, 3), 255);
  EXPECT_GE(texel(31, 31, 0), 250);
  EXPECT_EQ(texel(31 + 6, 31, 3), 255);
  EXPECT_LT(texel(31 + 6, 31, 0), texel(31, 31, 0) - 20);
  // Glow: translucent and falling outwards, zero at the corners.
  EXPECT_LT(texel(31 + 12, 31, 3), 128);
  EXPECT_GT(texel(31 + 12, 31, 3), texel(31 + 20, 31, 3));
  EXPECT_EQ(texel(0, 0, 3), 0);
  // Premultiplied: colour never exceeds alpha; radially symmetric.
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      ASSERT_LE(texel(x, y, 0), texel(x, y, 3));
      ASSERT_EQ(texel(x, y, 3), texel(n - 1 - x, y, 3));
      ASSERT_EQ(texel(x, y, 3), texel(y, x, 3));
    }
}

}  // namespace
}  // namespace krajina
