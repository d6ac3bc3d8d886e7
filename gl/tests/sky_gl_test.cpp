// The sky's GPU passes against the CPU reference of core/atmosphere.h and core/skydome.h, panoramas at noon,
// sunset and night, every model and tier covering the background, the sun, and fog with distance.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "gl_test_support.h"
#include "krajina/core/atmosphere.h"
#include "krajina/core/lod.h"
#include "krajina/core/sky.h"
#include "krajina/core/skydome.h"
#include "krajina/core/sun.h"
#include "krajina/core/views.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"
#include "krajina/gl/sky.h"

namespace krajina::gl {
namespace {

// The CPU reference LUTs are slow to build (~0.25 s); once per test binary.
const Atmosphere& cpuAtmosphere() {
  static const Atmosphere a = buildAtmosphere();
  return a;
}

std::unique_ptr<Sky> makeSky() {
  auto sky = Sky::create(AtmosphereParams{}, 32, 16, testing::context().info().renderer);
  EXPECT_TRUE(sky.ok()) << (sky ? "" : sky.error().message);
  return sky ? std::move(*sky) : nullptr;
}

SkySettings physical(SkyTier tier) {
  SkySettings s;
  s.model = SkyModel::Physical;
  s.tier = tier;
  s.aerialPerspective = true;
  return s;
}

glm::dvec3 texel(const std::vector<float>& v, std::size_t k) {
  return {v[4 * k], v[4 * k + 1], v[4 * k + 2]};
}

// Largest error relative to max(|reference|, floor) over the channels.
double relativeError(const glm::dvec3& got, const glm::dvec3& want, double floor) {
  double worst = 0.0;
  for (int c = 0; c < 3; ++c)
    worst = std::max(worst, std::abs(got[c] - want[c]) / std::max(std::abs(want[c]), floor));
  return worst;
}

TEST(SkyGLTest, TransmittanceLutMatchesTheCpuReference) {
  testing::context().debug().reset();
  auto sky = makeSky();
  ASSERT_TRUE(sky);
  SkyFrame frame;
  frame.sunDirection = directionFromAngles(135, 30);
  sky->update(physical(SkyTier::Vertex), frame);
  int w = 0, h = 0, d = 0;
  const std::vector<float> gpu = sky->readLut(Sky::Lut::Transmittance, w, h, d);
  const Lut2D& cpu = cpuAtmosphere().transmittance;
  ASSERT_EQ(w, cpu.width);
  ASSERT_EQ(h, cpu.height);
  double worst = 0.0;
  for (std::size_t k = 0; k < cpu.texels.size(); ++k)
    worst = std::max(worst, glm::length(texel(gpu, k) - cpu.texels[k]) / std::sqrt(3.0));
  // 40 single-precision steps against 500 double ones: within 2e-3 absolute (transmittance is in [0, 1]).
  EXPECT_LT(worst, 2e-3);
  // Bruneton's check value: sea level to the zenith is texel (0, 0).
  const glm::dvec3 zenith = texel(gpu, 0);
  EXPECT_NEAR(zenith.x, 0.9404, 0.002);
  EXPECT_NEAR(zenith.y, 0.8677, 0.002);
  EXPECT_NEAR(zenith.z, 0.7624, 0.002);
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

TEST(SkyGLTest, MultipleScatteringLutMatchesTheCpuReference) {
  testing::context().debug().reset();
  auto sky = makeSky();
  ASSERT_TRUE(sky);
  sky->update(physical(SkyTier::Vertex), SkyFrame{});
  int w = 0, h = 0, d = 0;
  const std::vector<float> gpu = sky->readLut(Sky::Lut::MultiScattering, w, h, d);
  const Lut2D& cpu = cpuAtmosphere().multi_scattering;
  ASSERT_EQ(w * h, int(cpu.texels.size()));
  double peak = 0.0;
  for (const auto& t : cpu.texels) peak = std::max({peak, t.x, t.y, t.z});
  ASSERT_GT(peak, 0.0);
  double worst = 0.0;
  for (std::size_t k = 0; k < cpu.texels.size(); ++k)
    worst = std::max(worst, relativeError(texel(gpu, k), cpu.texels[k], 0.01 * peak));
  EXPECT_LT(worst, 0.03);  // 3% of the value (or of 1% of the peak, in the planet's shadow)
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

// The sky-view LUT for both tiers' sizes and the irradiance from it, for a high, a low and a set sun.
TEST(SkyGLTest, SkyViewLutAndIrradianceMatchTheCpuReference) {
  testing::context().debug().reset();
  auto sky = makeSky();
  ASSERT_TRUE(sky);
  for (SkyTier tier : {SkyTier::Vertex, SkyTier::Pixel}) {
    for (double elevation : {45.0, 4.0, -3.0}) {
      SCOPED_TRACE(::testing::Message() << skyTierName(tier) << ", sun at " << elevation << " deg");
      SkyFrame frame;
      frame.sunDirection = directionFromAngles(135, elevation);
      frame.viewerAltitude_m = 800.0;
      sky->update(physical(tier), frame);
      int w = 0, h = 0, d = 0;
      const std::vector<float> gpu = sky->readLut(Sky::Lut::SkyView, w, h, d);
      const int steps = tier == SkyTier::Pixel ? 30 : 20;
      const SkyViewLut cpu =
          buildSkyViewLut(cpuAtmosphere(), 800.0, glm::dvec3(frame.sunDirection), w, h, steps);
      double peak = 0.0;
      for (const auto& t : cpu.lut.texels) peak = std::max({peak, t.x, t.y, t.z});
      double worst = 0.0;
      for (std::size_t k = 0; k < cpu.lut.texels.size(); ++k)
        worst = std::max(worst, relativeError(texel(gpu, k), cpu.lut.texels[k], 0.01 * peak));
      EXPECT_LT(worst, 0.03);
      const std::vector<float> e = sky->readLut(Sky::Lut::Irradiance, w, h, d);
      const glm::dvec3 want = skyIrradiance(cpu, cpuAtmosphere().params, 16);
      EXPECT_LT(relativeError(texel(e, 0), want, 1e-4), 0.02);
    }
  }
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

// Froxels of the aerial volume against aerialPerspective() along the same view ray to the slice's end.
TEST(SkyGLTest, AerialPerspectiveVolumeMatchesTheCpuReference) {
  testing::context().debug().reset();
  auto sky = makeSky();
  ASSERT_TRUE(sky);
  Camera camera;
  camera.position_m = {0.0, 600.0, 0.0};
  camera.yaw_deg = 100.0;
  camera.pitch_deg = -5.0;
  SkyFrame frame;
  frame.sunDirection = directionFromAngles(135, 20);
  frame.viewerAltitude_m = 600.0;
  frame.invViewProjRel = glm::inverse(camera.viewProjectionRelative(16.0f / 9.0f));
  frame.aerialDepth_m = 40000.0;
  sky->update(physical(SkyTier::Vertex), frame);
  int w = 0, h = 0, d = 0;
  const std::vector<float> gpu = sky->readLut(Sky::Lut::Aerial, w, h, d);
  ASSERT_EQ(w * h * d, 32 * 32 * 32);
  double worst_radiance = 0.0, worst_transmittance = 0.0;
  for (int y : {3, 16, 28})
    for (int x : {2, 17, 30})
      for (int z : {0, 7, 31}) {
        const glm::vec4 ndc((float(x) + 0.5f) / 16.0f - 1.0f, (float(y) + 0.5f) / 16.0f - 1.0f, 1.0f, 1.0f);
        const glm::vec4 p = frame.invViewProjRel * ndc;
        const glm::dvec3 dir = glm::normalize(glm::dvec3(p) / double(p.w));
        const double distance = double(z + 1) * frame.aerialDepth_m / 32.0;
        const ScatteringSegment want =
            aerialPerspective(cpuAtmosphere(), 600.0, dir, glm::dvec3(frame.sunDirection), distance, 256);
        const std::size_t k = (std::size_t(z) * 32 + std::size_t(y)) * 32 + std::size_t(x);
        worst_radiance = std::max(worst_radiance, relativeError(texel(gpu, k), want.radiance, 1e-3));
        const double mean_t = (want.transmittance.x + want.transmittance.y + want.transmittance.z) / 3.0;
        worst_transmittance = std::max(worst_transmittance, std::abs(double(gpu[4 * k + 3]) - mean_t));
      }
  // One midpoint sample per slice and a half-float volume against a 256-step march.
  EXPECT_LT(worst_radiance, 0.03);
  EXPECT_LT(worst_transmittance, 0.01);
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

// Mean linear colour of the panorama rows [y0, y1) and columns [x0, x1).
glm::dvec3 meanColor(const std::vector<float>& rgba, int w, int x0, int x1, int y0, int y1) {
  glm::dvec3 sum(0.0);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) sum += texel(rgba, std::size_t(y) * std::size_t(w) + std::size_t(x));
  return sum / double((x1 - x0) * (y1 - y0));
}

TEST(SkyGLTest, PhysicalPanoramasAtNoonSunsetAndNight) {
  testing::context().debug().reset();
  auto sky = makeSky();
  ASSERT_TRUE(sky);
  const int w = 256, h = 128;
  SkySettings settings = physical(SkyTier::Pixel);
  settings.sunShape = SunShape::None;
  auto panorama = [&](double elevation) {
    SkyFrame frame;
    frame.sunDirection = directionFromAngles(90, elevation);  // in the east: column w/4
    sky->update(settings, frame);
    return sky->renderPanorama(w, h, true);
  };
  const auto noon = panorama(60), sunset = panorama(2), night = panorama(-18);
  // Rows: 0 is the zenith, h/2 the horizon. The band just above the horizon, around the sun's azimuth.
  const auto zenith = [&](const auto& p) {
    return meanColor(p, w, 0, w, 0, 4);
  };
  const auto horizon_at_sun = [&](const auto& p) {
    return meanColor(p, w, w / 4 - 8, w / 4 + 8, h / 2 - 4, h / 2);
  };
  const auto whole = [&](const auto& p) {
    const glm::dvec3 c = meanColor(p, w, 0, w, 0, h / 2);
    return c.x + c.y + c.z;
  };
  const glm::dvec3 z = zenith(noon), hz = horizon_at_sun(noon);
  EXPECT_GT(z.z / z.x, hz.z / hz.x) << "at noon the zenith is bluer than the horizon";
  const glm::dvec3 hs = horizon_at_sun(sunset);
  EXPECT_GT(hs.x / hs.z, hz.x / hz.z) << "at sunset the horizon near the sun is redder than at noon";
  EXPECT_LT(whole(night), 0.05 * whole(sunset));
  EXPECT_LT(whole(sunset), whole(noon));
  for (const auto* p : {&noon, &sunset, &night})
    for (float v : *p) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f);
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

// Found in review: the panorama's sun was point-sampled, so its energy depended on the image size (or it
// vanished). Now the disc carries the sun's irradiance whatever the size: Σ L·Ω over the panorama with the
// sun minus without it is π·T (display units) for a small and a large panorama.
TEST(SkyGLTest, PanoramaSunCarriesTheSunsIrradianceAtAnySize) {
  testing::context().debug().reset();
  auto sky = makeSky();
  ASSERT_TRUE(sky);
  SkyFrame frame;
  frame.sunDirection = directionFromAngles(100, 30);
  struct Case {
    int w, h;
    double
        sun_size_deg;  // the real 0.533° falls into one pixel at both sizes; 4° spans several (antialiased)
  };
  for (const Case c : {Case{160, 80, 0.533}, Case{1024, 512, 0.533}, Case{512, 256, 4.0}}) {
    const int w = c.w, h = c.h;
    SCOPED_TRACE(::testing::Message() << w << "x" << h << ", sun " << c.sun_size_deg << " deg");
    auto energy = [&](SunShape shape) {
      SkySettings s = physical(SkyTier::Pixel);
      s.sunShape = shape;
      s.sunSize_deg = c.sun_size_deg;
      sky->update(s, frame);
      const std::vector<float> p = sky->renderPanorama(w, h, true);
      double sum = 0.0;
      for (int y = 0; y < h; ++y) {
        const double elevation = (0.5 - (y + 0.5) / h) * 3.14159265358979;
        const double omega = (2.0 * 3.14159265358979 / w) * (3.14159265358979 / h) * std::cos(elevation);
        for (int x = 0; x < w; ++x) sum += p[(std::size_t(y) * w + std::size_t(x)) * 4 + 1] * omega;
      }
      return sum;
    };
    const double sun = energy(SunShape::Disc) - energy(SunShape::None);
    const double want = 3.14159265358979 * double(sky->light().sunColor.y);
    EXPECT_NEAR(sun / want, 1.0, 0.05);
  }
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

// The GPU's eq. (15) per pixel against thesisSkyColor for each variant and both sun terms.
TEST(SkyGLTest, ThesisPanoramaMatchesEquation15OnTheCpu) {
  testing::context().debug().reset();
  auto sky = makeSky();
  ASSERT_TRUE(sky);
  const int w = 64, h = 32;
  SkyFrame frame;
  frame.sunDirection = directionFromAngles(200, 25);
  frame.sunColor = glm::vec3(1.0f, 0.8f, 0.6f);
  for (SkyModel model : {SkyModel::Thesis1, SkyModel::Thesis2, SkyModel::Thesis3})
    for (ThesisSunTerm term : {ThesisSunTerm::Multiply, ThesisSunTerm::Add}) {
      SkySettings s;
      s.model = model;
      s.sunShape = SunShape::None;
      s.thesis.sun_term = term;
      s.thesis.variant = ThesisSkyVariant(int(model) - int(SkyModel::Thesis1) + 1);
      sky->update(s, frame);
      const auto gpu = sky->renderPanorama(w, h, true);
      double worst = 0.0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const double az = (x + 0.5) / w * 360.0, el = 90.0 - (y + 0.5) / h * 180.0;
          const glm::vec3 want = thesisSkyColor(directionFromAngles(az, el), frame.sunDirection,
                                                *frame.sunColor * s.thesis.ambient_fraction, s.thesis);
          worst = std::max(worst, relativeError(texel(gpu, std::size_t(y * w + x)), glm::dvec3(want), 1e-3));
        }
      EXPECT_LT(worst, 1e-3) << skyModelName(model);
    }
  EXPECT_EQ(testing::context().debug().errorCount(), 0u);
}

struct Rgb8 {
  int r, g, b;
};
Rgb8 at(const std::vector<std::uint8_t>& img, int w, int x, int y) {
  const std::size_t k = (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3;
  return {img[k], img[k + 1], img[k + 2]};
}

// From the terrain's corner looking out and down past its edge, and up at the zenith: every pixel is sky or
// terrain, never the clear colour, for every model and tier; zero GL errors.
TEST(SkyGLTest, EveryModelAndTierCoversTheBackground) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  RenderTarget target(160, 90);
  for (double pitch : {-35.0, 80.0}) {
    FrameSettings fs;
    fs.width_px = 160;
    fs.height_px = 90;
    fs.camera.position_m = {-200.0, 900.0, -200.0};
    fs.camera.yaw_deg = 225.0;  // away from the terrain, to the north-west
    fs.camera.pitch_deg = pitch;
    fs.sunDirection = directionFromAngles(300, 20);
    fs.clearColor = glm::vec3(1.0f, 0.0f, 1.0f);
    const DrawList list = scene.select(fs);
    for (int m = 0; m < 5; ++m)
      for (SkyTier tier : {SkyTier::Vertex, SkyTier::Pixel, SkyTier::Box, SkyTier::Cubemap}) {
        fs.sky.model = SkyModel(m);
        fs.sky.tier = tier;
        const auto img = testing::renderRgb(*scene.renderer, target, fs, list);
        int magenta = 0;
        for (int y = 0; y < fs.height_px; ++y)
          for (int x = 0; x < fs.width_px; ++x) {
            const Rgb8 p = at(img, fs.width_px, x, y);
            if (p.r == 255 && p.g == 0 && p.b == 255) ++magenta;
          }
        EXPECT_EQ(magenta, 0) << skyModelName(SkyModel(m)) << " " << skyTierName(tier) << " pitch " << pitch;
      }
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// The textured skybox samples a cube map of the same model the pixel tier evaluates per pixel: the two skies
// agree to a few levels (the cube map's 128² texels are bilinearly filtered), for every model.
TEST(SkyGLTest, CubemapSkyboxMatchesThePerPixelSky) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  FrameSettings fs;
  fs.width_px = 160;
  fs.height_px = 90;
  fs.camera.position_m = {2560.0, 3000.0, 2560.0};
  fs.camera.yaw_deg = 30.0;
  fs.camera.pitch_deg = 40.0;  // up, so the sky fills the view; a wide view crosses cube faces
  fs.camera.fovY_deg = 90.0;
  fs.sunDirection = directionFromAngles(60, 30);
  fs.sky.sunShape = SunShape::None;
  const DrawList nothing;
  RenderTarget target(fs.width_px, fs.height_px);
  auto sky = [&](SkyTier tier) {
    fs.sky.tier = tier;
    return testing::renderRgb(*scene.renderer, target, fs, nothing);
  };
  for (SkyModel model : {SkyModel::Gradient, SkyModel::Thesis3, SkyModel::Physical}) {
    fs.sky.model = model;
    const auto pixel = sky(SkyTier::Pixel), cube = sky(SkyTier::Cubemap), box = sky(SkyTier::Box);
    testing::saveForInspection(std::string("cube_pixel_") + std::string(skyModelName(model)), pixel, 160, 90);
    testing::saveForInspection(std::string("cube_cube_") + std::string(skyModelName(model)), cube, 160, 90);
    long cube_differs = 0, box_differs = 0;
    for (std::size_t k = 0; k < pixel.size(); ++k) {
      cube_differs += std::abs(int(pixel[k]) - int(cube[k])) > 6;
      box_differs += std::abs(int(pixel[k]) - int(box[k])) > 6;
    }
    // All but the horizon's line, where the physical sky steps from haze to the dark ground within one cube
    // texel (0.7°), which filtering spreads over a pixel or two.
    EXPECT_LT(cube_differs, long(pixel.size()) / 100) << skyModelName(model);
    // The 8-colour box is the thesis's counter-example: visibly different from the true sky.
    if (model != SkyModel::Gradient) {
      EXPECT_GT(box_differs, long(pixel.size()) / 20) << skyModelName(model);
    }
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// Looking straight at the sun: its quad, sphere and disc make the centre white-hot, shape none leaves the
// sky.
TEST(SkyGLTest, SunIsDrawnAlongTheLightDirection) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  testing::ReferenceScene scene(testing::hills());
  ASSERT_TRUE(scene.ok());
  FrameSettings fs;
  fs.width_px = 160;
  fs.height_px = 160;
  fs.camera.position_m = {2560.0, 2000.0, 2560.0};
  fs.camera.yaw_deg = 120.0;
  fs.camera.pitch_deg = 30.0;
  fs.camera.fovY_deg = 10.0;
  fs.sunDirection = directionFromAngles(120, 30);
  fs.sky.sunSize_deg = 1.0;  // 16 px across at this field of view
  const DrawList list = scene.select(fs);
  RenderTarget target(fs.width_px, fs.height_px);
  auto centre_and_corner = [&](SunShape shape, int& centre, int& corner) {
    fs.sky.sunShape = shape;
    const auto img = testing::renderRgb(*scene.renderer, target, fs, list);
    testing::saveForInspection(std::string("sun_") + std::string(sunShapeName(shape)), img, 160, 160);
    const Rgb8 c = at(img, 160, 80, 80), k = at(img, 160, 10, 10);
    centre = c.r + c.g + c.b;
    corner = k.r + k.g + k.b;
  };
  int quad = 0, disc = 0, sphere = 0, none = 0, corner = 0, corner_none = 0;
  centre_and_corner(SunShape::Quad, quad, corner);
  centre_and_corner(SunShape::Sphere, sphere, corner);
  EXPECT_GT(sphere, 720);
  centre_and_corner(SunShape::Disc, disc, corner);
  centre_and_corner(SunShape::None, none, corner_none);
  EXPECT_GT(quad, 720);
  EXPECT_GT(disc, 720);
  EXPECT_LT(none, 720);
  EXPECT_LT(none, quad - 60);
  EXPECT_NEAR(corner, corner_none, 6);  // far from the sun the sky is unchanged
  // A dim sun (dusk's light, the gradient sky's fixed exposure): the sphere is as bright as the disc (it once
  // stayed an opaque dark disc: centre 300 against the disc's 539, of 765).
  fs.sky.model = SkyModel::Gradient;
  fs.sunColor = glm::vec3(0.002f);
  int dim_disc = 0, dim_sphere = 0, dim_quad = 0, dim_none = 0;
  centre_and_corner(SunShape::Disc, dim_disc, corner);
  centre_and_corner(SunShape::Sphere, dim_sphere, corner);
  centre_and_corner(SunShape::Quad, dim_quad, corner);
  centre_and_corner(SunShape::None, dim_none, corner);
  EXPECT_NEAR(dim_sphere, dim_disc, 12);
  // The sun's light adds to the sky's along the same rays: however dim, it never darkens the sky behind it
  // (drawn "over" the sky it did: every shape's centre 539 against the sky's 598).
  EXPECT_GE(dim_disc, dim_none);
  EXPECT_GE(dim_sphere, dim_none);
  EXPECT_GE(dim_quad, dim_none);
  // The sphere at an exposure that leaves it below white: limb-darkened, so no pixel of it outshines its
  // centre. Each pixel gets it once: with the far side dropped by the interpolated normal alone, silhouette
  // pixels got it twice (added to the sky: 188 and 195 against a centre of 156 in a 320×180 render).
  fs.sky.model = SkyModel::Physical;
  fs.sky.autoExposure = false;
  fs.sky.exposure = 0.005;
  fs.sky.sunSize_deg = 4.0;
  fs.sky.sunShape = SunShape::Sphere;
  const auto img = testing::renderRgb(*scene.renderer, target, fs, list);
  int brightest = 0;
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 160; ++x) brightest = std::max(brightest, int(at(img, 160, x, y).g));
  const int centre_g = at(img, 160, 80, 80).g;
  EXPECT_GT(centre_g, 60);   // visible, and
  EXPECT_LT(centre_g, 230);  // not saturated
  EXPECT_LE(brightest, centre_g + 4);
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

// A flat plane seen towards the horizon: with height fog (gradient sky) and with the physical sky's aerial
// perspective, the ground's colour moves monotonically towards the sky's as the distance grows (row by row
// from the bottom of the image to the horizon).
TEST(SkyGLTest, FogAndAerialPerspectiveGrowWithDistance) {
  auto& ctx = testing::context();
  ctx.debug().reset();
  const int n = 513;
  Heightfield flat(n, n, 40.0f);  // 20 km of flat ground at 0 m
  flat.updateRange();
  testing::ReferenceScene scene(std::move(flat));
  ASSERT_TRUE(scene.ok());
  FrameSettings fs;
  fs.width_px = 64;
  fs.height_px = 96;
  fs.camera.position_m = {10240.0, 1000.0, 20400.0};
  fs.camera.yaw_deg = 0.0;  // north, across the plane: ground from 1.75 km (bottom row) to 20 km (row ~32)
  fs.camera.pitch_deg = -10.0;
  fs.camera.fovY_deg = 40.0;
  fs.sunDirection = directionFromAngles(90, 40);
  fs.terrainShadows = TerrainShadows::Off;
  const DrawList list = scene.select(fs);
  RenderTarget target(fs.width_px, fs.height_px);
  struct Case {
    SkyModel model;
    double fog;
  };
  for (const Case c : {Case{SkyModel::Gradient, 3e-4}, Case{SkyModel::Physical, 0.0}}) {
    SCOPED_TRACE(std::string(skyModelName(c.model)));
    fs.sky.model = c.model;
    fs.sky.sunShape = SunShape::None;
    fs.fogDensity_per_m = c.fog;
    const auto img = testing::renderRgb(*scene.renderer, target, fs, list);
    testing::saveForInspection(std::string("fog_") + std::string(skyModelName(c.model)), img, fs.width_px,
                               fs.height_px);
    // The horizon is at row ~25, the terrain's far edge at row ~32: rows 34 and below are ground, nearer
    // downwards.
    auto row_mean = [&](int y) {
      glm::dvec3 sum(0.0);
      for (int x = 0; x < fs.width_px; ++x) {
        const Rgb8 p = at(img, fs.width_px, x, y);
        sum += glm::dvec3(p.r, p.g, p.b);
      }
      return sum / double(fs.width_px);
    };
    // The farthest ground row stands for the haze's colour; nearer rows are farther from it.
    const glm::dvec3 far = row_mean(34), near = row_mean(fs.height_px - 1);
    double previous = 1e9;
    int increases = 0;
    for (int y = fs.height_px - 1; y >= 34; --y) {
      const glm::dvec3 m = row_mean(y);
      // Distance from the far colour, falling as rows approach the horizon (1 level of dither noise allowed).
      const double dist = glm::length(m - far);
      if (dist > previous + 1.0) ++increases;
      previous = std::min(previous, dist);
    }
    EXPECT_EQ(increases, 0);
    EXPECT_GT(glm::length(near - far), 10.0) << "the haze must be visible at all";
  }
  EXPECT_EQ(ctx.debug().errorCount(), 0u);
}

}  // namespace
}  // namespace krajina::gl
