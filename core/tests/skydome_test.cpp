#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <tuple>
#include <utility>

#include <glm/geometric.hpp>

#include "krajina/core/skydome.h"
#include "krajina/core/sun.h"

namespace krajina {
namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;

constexpr std::pair<int, int> kSizes[] = {{3, 1}, {4, 2}, {32, 16}, {7, 5}};  // (detail, rings)

std::map<Edge, int> edgeUse(const SkyMesh& mesh) {
  std::map<Edge, int> use;
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = mesh.indices[t + std::size_t(k)],
                          b = mesh.indices[t + std::size_t((k + 1) % 3)];
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  }
  return use;
}

// Every triangle's normal (p1−p0)×(p2−p0) points towards the centre: counter-clockwise seen from inside.
void expectInwardWinding(const SkyMesh& mesh) {
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    const glm::vec3 p0 = mesh.positions[mesh.indices[t]], p1 = mesh.positions[mesh.indices[t + 1]],
                    p2 = mesh.positions[mesh.indices[t + 2]];
    const glm::vec3 n = glm::cross(p1 - p0, p2 - p0);
    ASSERT_GT(glm::length(n), 1e-6f) << "degenerate triangle " << t / 3;
    EXPECT_LT(glm::dot(n, (p0 + p1 + p2) / 3.0f), 0.0f) << "triangle " << t / 3 << " faces outwards";
  }
}

TEST(SkydomeTest, CountsFollowDetailAndRings) {
  for (const auto& [detail, rings] : kSizes) {
    const SkyMesh dome = buildSkydome(detail, rings);
    EXPECT_EQ(int(dome.positions.size()), rings * detail + 1);
    EXPECT_EQ(int(dome.positions.size()), skydomeVertexCount(detail, rings));
    EXPECT_EQ(int(dome.indices.size()), 3 * detail * (2 * rings - 1));
    EXPECT_EQ(int(dome.indices.size()), 3 * skydomeTriangleCount(detail, rings));
    for (std::uint32_t index : dome.indices) EXPECT_LT(index, dome.positions.size());
  }
}

TEST(SkydomeTest, RingsApexAndNoDuplicates) {
  const int detail = 12, rings = 6;
  const SkyMesh dome = buildSkydome(detail, rings);
  EXPECT_EQ(dome.positions.back(), glm::vec3(0.0f, 1.0f, 0.0f));
  for (int r = 0; r < rings; ++r) {
    for (int i = 0; i < detail; ++i) {
      const glm::vec3 p = dome.positions[std::size_t(r * detail + i)];
      EXPECT_NEAR(glm::length(p), 1.0f, 1e-6f);
      EXPECT_NEAR(std::asin(p.y) * 180.0 / std::numbers::pi, 90.0 * r / rings, 1e-4);  // ring r at r·15°
    }
  }
  // Segment 0 of the horizon ring faces north (−z), segment detail/4 east (+x).
  EXPECT_NEAR(dome.positions[0].z, -1.0f, 1e-6f);
  EXPECT_NEAR(dome.positions[detail / 4].x, 1.0f, 1e-6f);
  // No two vertices share a position (in particular no duplicate seam vertex at 360°).
  std::set<std::tuple<long, long, long>> seen;
  for (const glm::vec3& p : dome.positions) {
    const auto key = std::tuple{std::lround(p.x * 1e5f), std::lround(p.y * 1e5f), std::lround(p.z * 1e5f)};
    EXPECT_TRUE(seen.insert(key).second) << p.x << " " << p.y << " " << p.z;
  }
}

TEST(SkydomeTest, ClosedExceptTheHorizonRing) {
  for (const auto& [detail, rings] : kSizes) {
    const SkyMesh dome = buildSkydome(detail, rings);
    const auto use = edgeUse(dome);
    int boundary = 0;
    for (const auto& [edge, count] : use) {
      const bool on_horizon = edge.first < std::uint32_t(detail) && edge.second < std::uint32_t(detail);
      EXPECT_EQ(count, on_horizon ? 1 : 2) << edge.first << "-" << edge.second;
      boundary += on_horizon ? 1 : 0;
    }
    EXPECT_EQ(boundary, detail);  // the horizon ring, closed by index
    // Euler characteristic of a disc: V − E + F = 1.
    EXPECT_EQ(int(dome.positions.size()) - int(use.size()) + int(dome.indices.size() / 3), 1);
  }
}

TEST(SkydomeTest, WindingFacesInwards) {
  expectInwardWinding(buildSkydome(3, 1));
  expectInwardWinding(buildSkydome(24, 10));
}

TEST(SkydomeTest, SkyboxIsAClosedInwardCube) {
  const SkyMesh box = buildSkybox();
  ASSERT_EQ(box.positions.size(), 8u);
  ASSERT_EQ(box.indices.size(), 36u);
  for (const glm::vec3& p : box.positions) {
    EXPECT_EQ(std::abs(p.x) + std::abs(p.y) + std::abs(p.z), 3.0f);
  }
  for (const auto& [edge, count] : edgeUse(box)) EXPECT_EQ(count, 2);
  expectInwardWinding(box);
}

// --- eq. (15) -------------------------------------------------------------------------------------------

constexpr glm::vec3 kAmbient(0.8f, 0.6f, 0.5f);
constexpr glm::vec3 kAtt(0.5f, 0.75f, 1.0f);  // zenith = (0.4, 0.45, 0.5), darker than kAmbient

void expectColor(const glm::vec3& got, const glm::vec3& want) {
  EXPECT_NEAR(got.x, want.x, 1e-5f);
  EXPECT_NEAR(got.y, want.y, 1e-5f);
  EXPECT_NEAR(got.z, want.z, 1e-5f);
}

TEST(SkydomeTest, ZenithAndHorizonColours) {
  ThesisSkyColors c = thesisSkyColors(kAmbient, kAtt);
  expectColor(c.sky_color, {0.4f, 0.45f, 0.5f});
  expectColor(c.far_color, kAmbient);  // the ambient is lighter
  // A dark ambient with an AttColor above 1: the zenith is lighter, so it becomes the horizon colour too.
  c = thesisSkyColors(glm::vec3(0.1f, 0.1f, 0.2f), glm::vec3(1.0f, 1.5f, 2.0f));
  expectColor(c.sky_color, {0.1f, 0.15f, 0.4f});
  expectColor(c.far_color, {0.1f, 0.15f, 0.4f});
}

// Hand-computed: sun at elevation 30° due south, D = (0, 0.5, 0.866); FarColor = (0.8, 0.6, 0.5),
// SkyColor = (0.4, 0.45, 0.5).
//  (a) zenith N = (0,1,0): Height 1, N·D = 0.5
//  (b) south horizon N = (0,0,1): Height 0, N·D = 0.866
//  (c) north at 30°, N = (0, 0.5, −0.866): Height 0.5, N·D = 0.25 − 0.75 = −0.5
const glm::vec3 kSun = directionFromAngles(180.0, 30.0);
const glm::vec3 kZenith(0.0f, 1.0f, 0.0f);
const glm::vec3 kSouth(0.0f, 0.0f, 1.0f);
const glm::vec3 kNorth30 = directionFromAngles(0.0, 30.0);

TEST(SkydomeTest, VariantHeightOnly) {
  ThesisSkyParams p;
  p.variant = ThesisSkyVariant::HeightOnly;
  p.att_color = kAtt;
  expectColor(thesisSkyColor(kZenith, kSun, kAmbient, p), {0.4f, 0.45f, 0.5f});
  expectColor(thesisSkyColor(kSouth, kSun, kAmbient, p), {0.8f, 0.6f, 0.5f});
  expectColor(thesisSkyColor(kNorth30, kSun, kAmbient, p), {0.6f, 0.525f, 0.5f});  // the mean
  // Below the horizon (a skybox's lower corners) counts as Height 0.
  expectColor(thesisSkyColor(glm::vec3(0.0f, -1.0f, 1.0f), kSun, kAmbient, p), {0.8f, 0.6f, 0.5f});
}

TEST(SkydomeTest, VariantSunOnHaze) {
  ThesisSkyParams p;
  p.variant = ThesisSkyVariant::SunOnHaze;
  p.att_color = kAtt;
  // (a) no haze at the zenith: SkyColor.
  expectColor(thesisSkyColor(kZenith, kSun, kAmbient, p), {0.4f, 0.45f, 0.5f});
  // (b) FarColor·0.866·ambient = (0.8·0.866·0.8, 0.6·0.866·0.6, 0.5·0.866·0.5)
  expectColor(thesisSkyColor(kSouth, kSun, kAmbient, p), {0.554256f, 0.311769f, 0.216506f});
  // (c) N·D = −0.5 → floor 0.25: 0.5·FarColor·0.25·ambient + 0.5·SkyColor
  expectColor(thesisSkyColor(kNorth30, kSun, kAmbient, p), {0.28f, 0.27f, 0.28125f});
}

TEST(SkydomeTest, VariantSunOnDome) {
  ThesisSkyParams p;
  p.variant = ThesisSkyVariant::SunOnDome;
  p.att_color = kAtt;
  // (a) SkyColor·0.5·ambient
  expectColor(thesisSkyColor(kZenith, kSun, kAmbient, p), {0.16f, 0.135f, 0.125f});
  // (b) as variant 2 (no zenith part at the horizon)
  expectColor(thesisSkyColor(kSouth, kSun, kAmbient, p), {0.554256f, 0.311769f, 0.216506f});
  // (c) (0.6, 0.525, 0.5)·0.25·ambient
  expectColor(thesisSkyColor(kNorth30, kSun, kAmbient, p), {0.12f, 0.07875f, 0.0625f});
}

TEST(SkydomeTest, AdditiveReading) {
  ThesisSkyParams p;
  p.sun_term = ThesisSunTerm::Add;
  p.att_color = kAtt;
  p.variant = ThesisSkyVariant::SunOnDome;
  // (a) SkyColor + 0.5·ambient; (c) N·D < 0 adds nothing: the height-only colour.
  expectColor(thesisSkyColor(kZenith, kSun, kAmbient, p), {0.8f, 0.75f, 0.75f});
  expectColor(thesisSkyColor(kNorth30, kSun, kAmbient, p), {0.6f, 0.525f, 0.5f});
  p.variant = ThesisSkyVariant::SunOnHaze;
  expectColor(thesisSkyColor(kZenith, kSun, kAmbient, p), {0.4f, 0.45f, 0.5f});
  // (b) FarColor + 0.866·ambient
  expectColor(thesisSkyColor(kSouth, kSun, kAmbient, p), {1.492820f, 1.119615f, 0.933013f});
}

TEST(SkydomeTest, MeshColoursMatchSingleVertices) {
  const SkyMesh dome = buildSkydome(8, 4);
  std::vector<glm::vec3> colors(dome.positions.size());
  ThesisSkyParams p;
  colorSkyVertices(dome.positions, kSun, kAmbient, p, colors);
  for (std::size_t k = 0; k < colors.size(); ++k) {
    expectColor(colors[k], thesisSkyColor(dome.positions[k], kSun, kAmbient, p));
  }
  // The dome is brightest towards the sun (south, azimuth 180° = segment 4 of the horizon ring).
  EXPECT_GT(rec709Luminance(colors[4]), rec709Luminance(colors[0]));
}

}  // namespace
}  // namespace krajina
