// The terrain's surface texture (gl/terrain_lighting.h, surface.glsl): the heights' central differences, the
// sky visibility and the sun visibility that terrain.frag reads in one fetch, composed on the GPU from the
// height, sky and sun visibility textures — and composed again when a streamed field replaces the heights or
// a new sun's sweep arrives.
#include <algorithm>
#include <cmath>
#include <span>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "gl_test_support.h"
#include "krajina/core/sun.h"
#include "krajina/gl/terrain_lighting.h"

namespace krajina::gl {
namespace {

std::vector<float> readSurface(const TerrainLighting& lighting, const Heightfield& field) {
  std::vector<float> texels(field.sampleCount() * 4);
  glGetTextureImage(lighting.surfaceTexture(), 0, GL_RGBA, GL_FLOAT, GLsizei(texels.size() * sizeof(float)),
                    texels.data());
  return texels;
}

// Every texel against the CPU's differences (clamped at the border) and sky visibility (1 without AO), to
// the half float's rounding.
void expectSurfaceOf(const TerrainLighting& lighting, const Heightfield& field, std::span<const float> sky) {
  const std::vector<float> texels = readSurface(lighting, field);
  const int w = field.width(), h = field.height();
  int bad = 0;
  for (int j = 0; j < h && bad < 5; ++j)
    for (int i = 0; i < w && bad < 5; ++i) {
      const float dx = field.at(std::min(i + 1, w - 1), j) - field.at(std::max(i - 1, 0), j);
      const float dz = field.at(i, std::min(j + 1, h - 1)) - field.at(i, std::max(j - 1, 0));
      const float s = sky.empty() ? 1.0f : sky[std::size_t(j) * std::size_t(w) + std::size_t(i)];
      const float* t = &texels[(std::size_t(j) * std::size_t(w) + std::size_t(i)) * 4];
      // Half floats: 11 significant bits.
      const auto close = [](float got, float want) {
        return std::abs(got - want) <= std::max(std::abs(want) * 0x1p-10f, 1e-4f);
      };
      if (!close(t[0], dx) || !close(t[1], dz) || !close(t[2], s)) {
        ADD_FAILURE() << "texel (" << i << ", " << j << "): " << t[0] << ", " << t[1] << ", " << t[2]
                      << " against " << dx << ", " << dz << ", " << s;
        ++bad;
      }
    }
}

TEST(TerrainSurfaceGLTest, HoldsTheHeightsCentralDifferencesAndTheSkyVisibility) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = testing::hills();
  auto lighting = TerrainLighting::create(field, /*ambient_occlusion=*/true);
  ASSERT_TRUE(lighting) << lighting.error().message;
  const auto sky = (*lighting)->skyVisibilitySamples();
  ASSERT_EQ(sky.size(), field.sampleCount());
  // The bake is not uniform (else the sky channel would not tell a read of the wrong texture).
  const auto [low, high] = std::minmax_element(sky.begin(), sky.end());
  EXPECT_GT(*high - *low, 0.02f);
  expectSurfaceOf(**lighting, field, sky);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

TEST(TerrainSurfaceGLTest, FollowsAFieldThatReplacesTheHeights) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield first = testing::hills();
  auto lighting = TerrainLighting::create(first, /*ambient_occlusion=*/false);
  ASSERT_TRUE(lighting) << lighting.error().message;
  expectSurfaceOf(**lighting, first, {});
  // Another terrain of the same size, sloping the other way: a surface left from the first fails.
  Heightfield second(first.width(), first.height(), first.spacing());
  for (int j = 0; j < second.height(); ++j)
    for (int i = 0; i < second.width(); ++i)
      second.at(i, j) = 900.0f - 2.5f * float(i) + 0.01f * float(j * j);
  second.updateRange();
  ASSERT_TRUE((*lighting)->replaceField(second));
  expectSurfaceOf(**lighting, second, {});
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// Rolling hills on a slope, w × h samples 10 m apart: a low sun shadows part of it.
Heightfield wavyField(int w, int h, float fx, float fz, float tilt_x, float tilt_z) {
  Heightfield field(w, h, 10.0f);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      field.at(i, j) =
          130.0f * std::sin(fx * float(i)) * std::cos(fz * float(j)) + tilt_x * float(i) + tilt_z * float(j);
  field.updateRange();
  return field;
}

// The surface texture's a against the sun visibility the CPU holds (untransposed), to the half float's
// rounding.
void expectSunChannel(const TerrainLighting& lighting, const Heightfield& field,
                      std::span<const float> want) {
  ASSERT_EQ(want.size(), field.sampleCount());
  const std::vector<float> texels = readSurface(lighting, field);
  int bad = 0;
  for (std::size_t k = 0; k < want.size() && bad < 5; ++k)
    if (std::abs(texels[4 * k + 3] - want[k]) > 0x1p-10f) {
      ADD_FAILURE() << "sample " << k % std::size_t(field.width()) << ", " << k / std::size_t(field.width())
                    << ": " << texels[4 * k + 3] << " against " << want[k];
      ++bad;
    }
}

// The alpha channel is the sweep's sun visibility as the CPU holds it, untransposed, for a north–south sun
// and for an east–west one (whose map the relighter delivers transposed), on a square and an oblong field;
// 1 everywhere before any sweep. It is composed only while the sun stands still: the frame that asks for a
// new sun reads the map's own texture (sunInSurface false), and a later frame with the same sun finds it in
// the surface texture.
TEST(TerrainSurfaceGLTest, HoldsTheSunVisibilityOfTheShownSweep) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  for (const auto& [w, h] : {std::pair(129, 129), std::pair(161, 97)}) {
    SCOPED_TRACE(::testing::Message() << w << "x" << h);
    const Heightfield field = wavyField(w, h, 0.11f, 0.07f, 0.4f, 0.0f);
    auto lighting = TerrainLighting::create(field, /*ambient_occlusion=*/false);
    ASSERT_TRUE(lighting) << lighting.error().message;
    expectSunChannel(**lighting, field, std::vector<float>(field.sampleCount(), 1.0f));
    for (const auto& [azimuth, elevation] : {std::pair(180.0, 12.0), std::pair(95.0, 10.0)}) {
      SCOPED_TRACE(::testing::Message() << "sun azimuth " << azimuth);
      TerrainLightingFrame f;
      f.sunDirection = directionFromAngles(azimuth, elevation);
      f.ambientOcclusion = false;
      EXPECT_FALSE((*lighting)->update(f).sunInSurface) << "composed in the frame that moved the sun";
      int frames = 1;
      while (!(*lighting)->update(f).sunInSurface && frames < 16) ++frames;
      ASSERT_LT(frames, 16) << "the sun channel was not composed";
      const auto want = (*lighting)->sunVisibilitySamples();
      ASSERT_EQ(want.size(), field.sampleCount());
      const auto [low, high] = std::minmax_element(want.begin(), want.end());
      ASSERT_LT(*low, 0.1f) << "the sun must be low enough to shadow part of the field";
      ASSERT_GT(*high, 0.9f);
      expectSunChannel(**lighting, field, want);
    }
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// On a field that takes several frames' bands (2049 × 600: 248 rows a frame of the 512 k texel budget, three
// bands), the sun channel is claimed only when its last band is in, and a new sun between the bands starts it
// again: every row then holds the new sun's map, the rows of the first band included.
TEST(TerrainSurfaceGLTest, TheSunChannelIsClaimedOnlyWhenEveryBandHoldsTheShownMap) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const Heightfield field = wavyField(2049, 600, 0.05f, 0.04f, 0.0f, 0.2f);
  auto lighting = TerrainLighting::create(field, /*ambient_occlusion=*/false);
  ASSERT_TRUE(lighting) << lighting.error().message;
  TerrainLightingFrame f;
  f.ambientOcclusion = false;
  auto frame = [&](double azimuth) {
    f.sunDirection = directionFromAngles(azimuth, 10.0);
    return (*lighting)->update(f).sunInSurface;
  };
  EXPECT_FALSE(frame(200.0));  // the first sun's map: read from its own texture
  EXPECT_FALSE(frame(200.0));  // its first band
  EXPECT_FALSE(frame(160.0));  // a new sun: its map, the compose started again
  EXPECT_FALSE(frame(160.0));  // bands 1 and 2 of three
  EXPECT_FALSE(frame(160.0));
  EXPECT_TRUE(frame(160.0)) << "three bands should hold 600 rows";
  expectSunChannel(**lighting, field, (*lighting)->sunVisibilitySamples());
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
