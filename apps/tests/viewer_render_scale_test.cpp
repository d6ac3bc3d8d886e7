#include <cmath>

#include <gtest/gtest.h>

#include "viewer_render_scale.h"

namespace krajina::app {
namespace {

// A software rasteriser: a fixed cost plus a per-pixel one, ∝ scale².
double frameMs(double scale, double full_ms) {
  return 8.0 + (full_ms - 8.0) * scale * scale;
}

TEST(RenderScaleTest, AutomaticSettlesAtTheLargestScaleThatHolds15Fps) {
  RenderScale rs;
  EXPECT_TRUE(rs.automatic());
  EXPECT_EQ(rs.scale(), 1.0);
  // 250 ms at full size (4 fps, llvmpipe's default view at 1280x720).
  double scale = rs.scale();
  for (int f = 0; f < 200; ++f) scale = rs.update(frameMs(scale, 250.0));
  EXPECT_LE(frameMs(scale, 250.0), RenderScale::kTargetMs);
  EXPECT_GT(frameMs(scale, 250.0), 0.6 * RenderScale::kTargetMs) << "it settled far below what it could hold";
  // Settled: another 100 frames do not move it.
  const double settled = scale;
  for (int f = 0; f < 100; ++f) scale = rs.update(frameMs(scale, 250.0));
  EXPECT_NEAR(scale, settled, 1e-9);
  // The scene gets cheap (a GPU, or a view of the sky): back to full size, never above.
  for (int f = 0; f < 200; ++f) scale = rs.update(frameMs(scale, 20.0));
  EXPECT_EQ(scale, RenderScale::kMax);
}

// A vertex-bound frame (llvmpipe drawing the 1.6 M-triangle reference grid at 1280×720: 288 ms at full size,
// 141 ms at a quarter): 15 fps is out of reach at any scale, so it stops where the pixels cost a third of the
// rest, not at the blurriest scale.
TEST(RenderScaleTest, AVertexBoundFrameDoesNotDropToTheMinimum) {
  const auto vertex_bound = [](double s) {
    return 131.0 + 157.0 * s * s;
  };
  RenderScale rs;
  double scale = rs.scale();
  for (int f = 0; f < 400; ++f) scale = rs.update(vertex_bound(scale));
  EXPECT_GT(scale, 0.4);
  EXPECT_LT(scale, 0.65);
  EXPECT_LT(vertex_bound(scale), 0.7 * vertex_bound(1.0));
}

TEST(RenderScaleTest, NeverBelowTheMinimumAndOneSlowFrameDoesNotMoveIt) {
  RenderScale rs;
  double scale = rs.scale();
  for (int f = 0; f < 100; ++f) scale = rs.update(5000.0);
  EXPECT_EQ(scale, RenderScale::kMin);
  RenderScale steady;
  for (int f = 0; f < 7; ++f) steady.update(30.0);
  steady.update(900.0);  // a shader compile
  EXPECT_EQ(steady.scale(), 1.0);
}

TEST(RenderScaleTest, FixedStaysFixedAndIsClamped) {
  RenderScale rs(0.5);
  EXPECT_FALSE(rs.automatic());
  for (int f = 0; f < 50; ++f) rs.update(1000.0);
  EXPECT_EQ(rs.scale(), 0.5);
  rs.setFixed(3.0);
  EXPECT_EQ(rs.scale(), RenderScale::kMax);
  rs.setFixed(0.01);
  EXPECT_EQ(rs.scale(), RenderScale::kMin);
  rs.setAutomatic();
  EXPECT_TRUE(rs.automatic());
  // Times that are not times (a clock that did not advance, NaN) are ignored rather than read as fast frames.
  for (int f = 0; f < 16; ++f) rs.update(f % 2 ? 0.0 : std::nan(""));
  EXPECT_EQ(rs.scale(), RenderScale::kMin);
}

}  // namespace
}  // namespace krajina::app
