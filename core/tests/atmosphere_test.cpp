#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "krajina/core/atmosphere.h"

namespace krajina {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Direction from azimuth (from north, eastward) and elevation, in degrees (as sun.h, in double).
glm::dvec3 dir(double azimuth_deg, double elevation_deg) {
  const double a = azimuth_deg * kDeg, e = elevation_deg * kDeg;
  return {std::cos(e) * std::sin(a), std::sin(e), -std::cos(e) * std::cos(a)};
}

double luminance(const glm::dvec3& c) {
  return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
}

// The two view-independent LUTs take ~0.2 s; build them once for the suite.
class AtmosphereTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { atmosphere_ = new Atmosphere(buildAtmosphere()); }
  static void TearDownTestSuite() {
    delete atmosphere_;
    atmosphere_ = nullptr;
  }
  static const Atmosphere& atm() { return *atmosphere_; }
  static const AtmosphereParams& params() { return atmosphere_->params; }
  static double bottom() { return atmosphere_->params.bottom_radius_m; }

 private:
  static Atmosphere* atmosphere_;
};
Atmosphere* AtmosphereTest::atmosphere_ = nullptr;

// ------------------------------------------------------------------------------------------ medium

TEST_F(AtmosphereTest, MediumProfiles) {
  const MediumSample sea = sampleMedium(params(), 0.0);
  EXPECT_DOUBLE_EQ(sea.rayleigh_scattering.z, 33.1e-6);
  EXPECT_DOUBLE_EQ(sea.mie_scattering.x, 3.996e-6);
  EXPECT_DOUBLE_EQ(sea.extinction.x, 5.802e-6 + 4.44e-6);  // no ozone below 10 km
  const MediumSample peak = sampleMedium(params(), 25e3);
  EXPECT_NEAR(peak.extinction.y - peak.rayleigh_scattering.y - 4.44e-6 * std::exp(-25.0 / 1.2), 1.881e-6,
              1e-15);
  const MediumSample half = sampleMedium(params(), 32.5e3);  // halfway down the upper side of the tent
  EXPECT_NEAR(half.extinction.z - half.rayleigh_scattering.z - 4.44e-6 * std::exp(-32.5 / 1.2), 0.0425e-6,
              1e-15);
  // Phase functions integrate to 1 over the sphere: 2π ∫ P(ν) dν.
  double rayleigh = 0.0, mie = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double nu = -1.0 + 2.0 * (k + 0.5) / n;
    rayleigh += rayleighPhase(nu);
    mie += miePhase(nu, 0.8);
  }
  EXPECT_NEAR(rayleigh * 2.0 * std::numbers::pi * 2.0 / n, 1.0, 1e-6);
  EXPECT_NEAR(mie * 2.0 * std::numbers::pi * 2.0 / n, 1.0, 1e-4);
}

// ------------------------------------------------------------------------------------ transmittance

TEST_F(AtmosphereTest, SeaLevelZenithTransmittanceMatchesBruneton) {
  const glm::dvec3 want(0.9404, 0.8677, 0.7624);
  const glm::dvec3 direct = transmittanceToTop(params(), bottom(), 1.0);
  const glm::dvec3 lut = sampleTransmittanceLut(atm().transmittance, params(), bottom(), 1.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(direct[c], want[c], 0.002) << "channel " << c;
    EXPECT_NEAR(lut[c], want[c], 0.002) << "channel " << c;
    // The analytic optical depth: Rayleigh H(1 − e^{−60/8}), Mie H(1 − e^{−60/1.2}), the ozone tent 15 km.
    const double depth = params().rayleigh_scattering_per_m[c] * 8000.0 * (1.0 - std::exp(-7.5)) +
                         4.44e-6 * 1200.0 * (1.0 - std::exp(-50.0)) +
                         params().ozone_absorption_per_m[c] * 15e3;
    EXPECT_NEAR(direct[c], std::exp(-depth), 1e-5) << "channel " << c;
  }
}

TEST_F(AtmosphereTest, TransmittanceFallsTowardsTheHorizonAndIsZeroBelowIt) {
  for (double altitude : {0.0, 2000.0, 20000.0}) {
    const double r = bottom() + altitude;
    const double mu_horizon = -std::sqrt(1.0 - bottom() * bottom() / (r * r));
    glm::dvec3 previous(1.0);
    for (int k = 0; k <= 60; ++k) {
      const double mu = 1.0 - (1.0 - mu_horizon) * k / 60.0 * 0.999999;
      const glm::dvec3 t = transmittanceToTop(params(), r, mu);
      for (int c = 0; c < 3; ++c) EXPECT_LE(t[c], previous[c] + 1e-12) << altitude << " m, mu " << mu;
      previous = t;
    }
    EXPECT_GT(previous.x, 0.0);
    EXPECT_EQ(transmittanceToTop(params(), r, mu_horizon - 1e-6), glm::dvec3(0.0));
    EXPECT_EQ(sampleTransmittanceLut(atm().transmittance, params(), r, mu_horizon - 1e-6), glm::dvec3(0.0));
  }
  // Blue is absorbed most, except through the ozone layer's red and green; along the zenith blue < green <
  // red.
  const glm::dvec3 zenith = transmittanceToTop(params(), bottom(), 1.0);
  EXPECT_LT(zenith.z, zenith.y);
  EXPECT_LT(zenith.y, zenith.x);
}

TEST_F(AtmosphereTest, TransmittanceLutParameterisationRoundTrips) {
  const AtmosphereParams& p = params();
  for (double u : {0.0, 0.1, 0.5, 0.93, 1.0}) {
    for (double v : {0.0, 0.2, 0.7, 1.0}) {
      double r = 0.0, mu = 0.0;
      transmittanceLutRMuFromUnit(p, {u, v}, r, mu);
      const glm::dvec2 back = transmittanceLutUnitFromRMu(p, r, mu);
      EXPECT_NEAR(back.x, u, 1e-7) << u << " " << v;
      EXPECT_NEAR(back.y, v, 1e-9) << u << " " << v;
    }
  }
  double r = 0.0, mu = 0.0;
  transmittanceLutRMuFromUnit(p, {0.0, 0.0}, r, mu);  // u = 0: the zenith; v = 0: the ground
  EXPECT_DOUBLE_EQ(r, p.bottom_radius_m);
  EXPECT_NEAR(mu, 1.0, 1e-12);
  transmittanceLutRMuFromUnit(p, {1.0, 0.5}, r, mu);  // u = 1: the horizon at that height
  EXPECT_NEAR(mu, -std::sqrt(1.0 - p.bottom_radius_m * p.bottom_radius_m / (r * r)), 1e-9);
  for (int n : {32, 64, 256}) {
    EXPECT_DOUBLE_EQ(textureCoordFromUnit(0.0, n), 0.5 / n);
    EXPECT_DOUBLE_EQ(textureCoordFromUnit(1.0, n), 1.0 - 0.5 / n);
    EXPECT_NEAR(unitFromTextureCoord(textureCoordFromUnit(0.3, n), n), 0.3, 1e-12);
  }
}

// Bilinear interpolation of the 256×64 LUT against the direct integral, over heights and angles down to the
// horizon: within 2e-3 absolute (1% relative where T > 1e-3; the worst texels are grazing rays near the top).
TEST_F(AtmosphereTest, TransmittanceLutMatchesDirectIntegration) {
  const AtmosphereParams& p = params();
  double worst_abs = 0.0, worst_rel = 0.0;
  for (int i = 0; i < 23; ++i) {
    const double r = bottom() + (i + 0.37) / 23.0 * (p.top_radius_m - bottom());
    const double mu_horizon = -std::sqrt(1.0 - bottom() * bottom() / (r * r));
    for (int j = 0; j < 29; ++j) {
      const double mu = mu_horizon + (1.0 - mu_horizon) * (j + 0.41) / 29.0;
      const glm::dvec3 d = transmittanceToTop(p, r, mu);
      const glm::dvec3 l = sampleTransmittanceLut(atm().transmittance, p, r, mu);
      for (int c = 0; c < 3; ++c) {
        worst_abs = std::max(worst_abs, std::abs(d[c] - l[c]));
        if (d[c] > 1e-3) worst_rel = std::max(worst_rel, std::abs(d[c] - l[c]) / d[c]);
      }
    }
  }
  EXPECT_LT(worst_abs, 2e-3);
  EXPECT_LT(worst_rel, 1e-2);
  // Texel centres hold the direct values exactly.
  double r = 0.0, mu = 0.0;
  transmittanceLutRMuFromUnit(p, {37.0 / 255.0, 11.0 / 63.0}, r, mu);
  const glm::dvec3 centre = transmittanceToTop(p, r, mu);
  EXPECT_NEAR(atm().transmittance.at(37, 11).y, centre.y, 1e-12);
}

TEST_F(AtmosphereTest, LutStorageAndBilinearSampling) {
  Lut2D lut{2, 2, {glm::dvec3(0.0), glm::dvec3(1.0), glm::dvec3(2.0), glm::dvec3(3.0)}};
  EXPECT_EQ(lut.sample({0.0, 0.0}), glm::dvec3(0.0));
  EXPECT_EQ(lut.sample({1.0, 0.0}), glm::dvec3(1.0));
  EXPECT_EQ(lut.sample({0.0, 1.0}), glm::dvec3(2.0));
  EXPECT_EQ(lut.sample({0.5, 0.5}), glm::dvec3(1.5));
  EXPECT_EQ(lut.sample({-3.0, 7.0}), glm::dvec3(2.0));  // clamped
  const std::vector<float> rgba = lut.rgbaFloats();
  ASSERT_EQ(rgba.size(), 16u);
  EXPECT_EQ(rgba[8], 2.0f);
  EXPECT_EQ(rgba[11], 1.0f);
}

// ------------------------------------------------------------------------------- multiple scattering

TEST_F(AtmosphereTest, MultiScatteringLutMatchesDirectEvaluation) {
  const AtmosphereParams& p = params();
  const Lut2D& ms = atm().multi_scattering;
  ASSERT_EQ(ms.width, 32);
  ASSERT_EQ(ms.height, 32);
  // Texel centres: the same computation.
  const double r_centre = bottom() + 9.0 / 31.0 * (p.top_radius_m - bottom());
  const glm::dvec3 centre = multipleScattering(p, atm().transmittance, r_centre, 2.0 * 20.0 / 31.0 - 1.0);
  EXPECT_NEAR(ms.at(20, 9).z, centre.z, 1e-15);
  // Between texels: bilinear error, relative to max(Ψ, 1% of the largest Ψ). With the sun up it is below 2%.
  // In the planet's shadow Ψ falls by ~2× per 0.01 in μ_s, where 32 texels over μ_s ∈ [−1, 1] are coarse:
  // below 7% up to 45 km, up to ~30% in the top 15 km (measured 0.31 at 49 km, μ_s = −0.125).
  double largest = 0.0;
  for (const glm::dvec3& t : ms.texels) largest = std::max({largest, t.x, t.y, t.z});
  double worst_lit = 0.0, worst_shadow = 0.0;
  for (int i = 0; i < 8; ++i) {
    const double r = bottom() + (i + 0.5) / 8.0 * (p.top_radius_m - bottom());
    for (int j = 0; j < 8; ++j) {
      const double mu_s = -1.0 + 2.0 * (j + 0.5) / 8.0;
      const glm::dvec3 d = multipleScattering(p, atm().transmittance, r, mu_s);
      const glm::dvec3 l = sampleMultiScatteringLut(ms, p, r, mu_s);
      for (int c = 0; c < 3; ++c) {
        const double e = std::abs(d[c] - l[c]) / std::max(d[c], 0.01 * largest);
        if (mu_s > 0.0) worst_lit = std::max(worst_lit, e);
        if (mu_s < 0.0 && r - bottom() < 45e3) worst_shadow = std::max(worst_shadow, e);
      }
    }
  }
  EXPECT_LT(worst_lit, 0.02);
  EXPECT_LT(worst_shadow, 0.07);
  // Hillaire's 8×8 directions against a converged 48×48 sphere at the ground with the sun high: within 5%.
  const glm::dvec3 hillaire = multipleScattering(p, atm().transmittance, bottom() + 1000.0, 0.8);
  const glm::dvec3 fine = multipleScattering(p, atm().transmittance, bottom() + 1000.0, 0.8, 48, 64);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(hillaire[c] / fine[c], 1.0, 0.05) << "channel " << c;
  // No multiple scattering deep in the planet's shadow.
  EXPECT_LT(luminance(multipleScattering(p, atm().transmittance, bottom(), -0.6)), 1e-9);
}

// --------------------------------------------------------------------------------------------- sky

// The quadratic segment distribution converges: 64 segments within 0.5% of 1024, in every direction of a
// coarse panorama, at noon and at sunset.
TEST_F(AtmosphereTest, SkyRayMarchConverges) {
  for (double sun_elevation : {60.0, 2.0}) {
    const glm::dvec3 sun = dir(180.0, sun_elevation);
    for (double azimuth = 0.0; azimuth < 360.0; azimuth += 45.0) {
      for (double elevation : {0.5, 3.0, 15.0, 45.0, 89.0}) {
        const glm::dvec3 coarse = skyRadiance(atm(), 300.0, dir(azimuth, elevation), sun);
        const glm::dvec3 fine = skyRadiance(atm(), 300.0, dir(azimuth, elevation), sun, 1024);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(coarse[c] / fine[c], 1.0, 0.005) << sun_elevation << " " << azimuth << " " << elevation;
        }
      }
    }
  }
}

struct Panorama {
  glm::dvec3 zenith, horizon_sun, horizon_anti_sun;
  double mean_luminance = 0.0;
};

Panorama panorama(const Atmosphere& a, double sun_elevation_deg) {
  const glm::dvec3 sun = dir(270.0, sun_elevation_deg);  // in the west
  const SkyViewLut sky = buildSkyViewLut(a, 0.0, sun);
  Panorama out;
  out.zenith = skyRadiance(a, 0.0, dir(0.0, 90.0), sun);
  out.horizon_sun = skyRadiance(a, 0.0, dir(270.0, 1.0), sun);
  out.horizon_anti_sun = skyRadiance(a, 0.0, dir(90.0, 1.0), sun);
  const int w = 64, h = 32;
  std::vector<glm::vec3> pixels(std::size_t(w * h));
  renderSkyPanorama(sky, a.params, w, h, pixels);
  for (int y = 0; y < h / 2; ++y) {  // the upper half: the sky above the horizon
    for (int x = 0; x < w; ++x) out.mean_luminance += luminance(glm::dvec3(pixels[std::size_t(y * w + x)]));
  }
  out.mean_luminance /= w * h / 2;
  return out;
}

TEST_F(AtmosphereTest, NoonSunsetAndNightPanoramas) {
  const Panorama noon = panorama(atm(), 60.0), sunset = panorama(atm(), 2.0), night = panorama(atm(), -20.0);
  // Noon: the zenith is bluer than the horizon (blue over red); the sky is blue over red everywhere.
  EXPECT_GT(noon.zenith.z / noon.zenith.x, noon.horizon_sun.z / noon.horizon_sun.x);
  EXPECT_GT(noon.zenith.z / noon.zenith.x, noon.horizon_anti_sun.z / noon.horizon_anti_sun.x);
  EXPECT_GT(noon.zenith.z, noon.zenith.x);
  // Sunset: the horizon under the sun is redder than at noon, and red over blue.
  EXPECT_GT(sunset.horizon_sun.x / sunset.horizon_sun.z, 2.0 * noon.horizon_sun.x / noon.horizon_sun.z);
  EXPECT_GT(sunset.horizon_sun.x, sunset.horizon_sun.z);
  // ... and brighter than the opposite horizon.
  EXPECT_GT(luminance(sunset.horizon_sun), 3.0 * luminance(sunset.horizon_anti_sun));
  // Night (sun 20° below): orders of magnitude darker than both (the model has no moon, stars or airglow).
  EXPECT_LT(night.mean_luminance, 1e-4 * sunset.mean_luminance);
  EXPECT_LT(sunset.mean_luminance, noon.mean_luminance);
  EXPECT_LT(luminance(night.zenith), 1e-4 * luminance(sunset.zenith));
  EXPECT_LT(luminance(night.horizon_sun), 1e-4 * luminance(sunset.horizon_anti_sun));
  // Plausible magnitudes (per unit solar irradiance, per sr): noon zenith ~0.015 in green.
  EXPECT_GT(noon.zenith.y, 0.005);
  EXPECT_LT(noon.zenith.y, 0.05);
}

TEST_F(AtmosphereTest, SkyViewLutParameterisationRoundTrips) {
  const AtmosphereParams& p = params();
  for (double altitude : {0.0, 1500.0, 30000.0}) {
    const double r = bottom() + altitude;
    for (double u : {0.0, 0.25, 0.8, 1.0}) {
      for (double v : {0.0, 0.1, 0.45, 0.55, 0.9, 1.0}) {
        double mu = 0.0, cos_phi = 0.0;
        skyViewLutViewFromUnit(p, r, {u, v}, mu, cos_phi);
        const glm::dvec2 back = skyViewLutUnitFromView(p, r, mu, cos_phi);
        EXPECT_NEAR(back.x, u, 1e-7);
        EXPECT_NEAR(back.y, v, 1e-7);
      }
    }
    double mu = 0.0, cos_phi = 0.0;
    skyViewLutViewFromUnit(p, r, {0.0, 0.5}, mu, cos_phi);  // v = ½: the ray grazing the ground
    EXPECT_NEAR(mu, -std::sqrt(1.0 - bottom() * bottom() / (r * r)), 1e-12);
    EXPECT_DOUBLE_EQ(cos_phi, 1.0);  // u = 0: towards the sun
    skyViewLutViewFromUnit(p, r, {1.0, 0.0}, mu, cos_phi);
    EXPECT_NEAR(mu, 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(cos_phi, -1.0);  // u = 1: away from it
  }
}

// The 192×108 LUT against the direct ray march, over a panorama with the horizon band |elevation| < 3°
// excluded (the LUT interpolates across the sky/ground discontinuity there). Error relative to
// max(L, 1% of the panorama's brightest value): below 2.5% everywhere, 0.1% on average.
TEST_F(AtmosphereTest, SkyViewLutMatchesDirectRayMarch) {
  for (double sun_elevation : {60.0, 2.0, -4.0}) {
    for (double altitude : {0.0, 1500.0}) {
      const glm::dvec3 sun = dir(200.0, sun_elevation);
      const SkyViewLut sky = buildSkyViewLut(atm(), altitude, sun);
      ASSERT_EQ(sky.lut.width, 192);
      ASSERT_EQ(sky.lut.height, 108);
      std::vector<glm::dvec3> direct, looked_up;
      double brightest = 0.0;
      for (double azimuth = 1.3; azimuth < 360.0; azimuth += 10.0) {
        for (double elevation = -29.3; elevation <= 90.0; elevation += 4.0) {
          if (std::abs(elevation) < 3.0) continue;
          direct.push_back(skyRadiance(atm(), altitude, dir(azimuth, elevation), sun));
          looked_up.push_back(sampleSkyViewLut(sky, params(), dir(azimuth, elevation)));
          brightest = std::max({brightest, direct.back().x, direct.back().y, direct.back().z});
        }
      }
      double worst = 0.0, mean = 0.0;
      for (std::size_t k = 0; k < direct.size(); ++k) {
        for (int c = 0; c < 3; ++c) {
          const double e =
              std::abs(direct[k][c] - looked_up[k][c]) / std::max(direct[k][c], 0.01 * brightest);
          worst = std::max(worst, e);
          mean += e / double(3 * direct.size());
        }
      }
      EXPECT_LT(worst, 0.025) << "sun " << sun_elevation << "°, altitude " << altitude << " m";
      EXPECT_LT(mean, 0.001) << "sun " << sun_elevation << "°, altitude " << altitude << " m";
    }
  }
}

TEST_F(AtmosphereTest, SkyIrradianceFollowsTheSun) {
  const SkyViewLut noon = buildSkyViewLut(atm(), 0.0, dir(180.0, 60.0), 96, 54, 32);
  const SkyViewLut low = buildSkyViewLut(atm(), 0.0, dir(180.0, 5.0), 96, 54, 32);
  const glm::dvec3 e_noon = skyIrradiance(noon, params()), e_low = skyIrradiance(low, params());
  EXPECT_GT(e_noon.z, e_noon.x);  // a blue sky lights the ground blue
  EXPECT_GT(luminance(e_noon), 2.0 * luminance(e_low));
  // The diffuse sky is a fraction of the direct sun on a horizontal surface (sin 60° · T ≈ 0.74 in green).
  EXPECT_GT(e_noon.y, 0.02);
  EXPECT_LT(e_noon.y, 0.3);
}

// ----------------------------------------------------------------------------------- aerial perspective

TEST_F(AtmosphereTest, AerialPerspectiveIsMonotonicInDistance) {
  const glm::dvec3 sun = dir(150.0, 25.0);
  for (const glm::dvec3& view : {dir(150.0, 0.0), dir(330.0, -2.0), dir(60.0, 5.0)}) {
    // The downward view meets the ground at 500 m / sin 2° = 14.3 km; the segment ends there.
    const double ground_m = view.y < 0.0 ? distanceToGround(params(), bottom() + 500.0, view.y) : 1e300;
    ScatteringSegment previous = aerialPerspective(atm(), 500.0, view, sun, 0.0);
    EXPECT_EQ(previous.transmittance, glm::dvec3(1.0));
    EXPECT_EQ(previous.radiance, glm::dvec3(0.0));
    for (double d = 250.0; d <= 200e3; d *= 1.25) {
      const ScatteringSegment s = aerialPerspective(atm(), 500.0, view, sun, d);
      for (int c = 0; c < 3; ++c) {
        if (d < ground_m) {
          EXPECT_LT(s.transmittance[c], previous.transmittance[c]) << d << " m";
          EXPECT_GT(s.radiance[c], previous.radiance[c]) << d << " m";
        } else {
          EXPECT_LE(s.transmittance[c], previous.transmittance[c]) << d << " m";
          EXPECT_GE(s.radiance[c], previous.radiance[c]) << d << " m";
        }
      }
      previous = s;
    }
    // Blue fades first.
    EXPECT_LT(previous.transmittance.z, previous.transmittance.x);
  }
  // To the end of the atmosphere it is the sky.
  const glm::dvec3 sky = skyRadiance(atm(), 500.0, dir(0.0, 10.0), sun);
  const glm::dvec3 far = aerialPerspective(atm(), 500.0, dir(0.0, 10.0), sun, 1e9, 64).radiance;
  EXPECT_NEAR(far.y / sky.y, 1.0, 1e-12);
  // At 10 km over the ground the Rayleigh optical depth alone is 0.136 in green, so T < exp(−0.136).
  const ScatteringSegment ten = aerialPerspective(atm(), 0.0, dir(0.0, 0.0), sun, 10e3);
  EXPECT_LT(ten.transmittance.y, std::exp(-0.13));
  EXPECT_GT(ten.transmittance.y, std::exp(-0.2));
}

// ---------------------------------------------------------------------------------------------- sun

TEST_F(AtmosphereTest, SunColourFromTransmittance) {
  const AtmosphereParams& p = params();
  const glm::vec3 zenith = sunColorFromTransmittance(p, 90.0);
  EXPECT_NEAR(zenith.x, 0.9404f, 0.002f);
  EXPECT_NEAR(zenith.y, 0.8677f, 0.002f);
  EXPECT_NEAR(zenith.z, 0.7624f, 0.002f);
  // Redder and darker as the sun sinks.
  float previous_ratio = 0.0f, previous_green = 1.0f;
  for (double e : {90.0, 60.0, 30.0, 10.0, 5.0, 2.0, 1.0}) {
    const glm::vec3 c = sunColorFromTransmittance(p, e);
    EXPECT_GT(c.x / c.z, previous_ratio) << e;
    EXPECT_LT(c.y, previous_green) << e;
    previous_ratio = c.x / c.z;
    previous_green = c.y;
  }
  // At elevation 0 half the disc is up; fully below the horizon nothing.
  const glm::vec3 grazing = glm::vec3(transmittanceToTop(p, p.bottom_radius_m, 0.0));
  EXPECT_NEAR(sunColorFromTransmittance(p, 0.0).x, 0.5f * grazing.x, 1e-4f);
  EXPECT_EQ(sunColorFromTransmittance(p, -0.27), glm::vec3(0.0f));
  EXPECT_GT(sunColorFromTransmittance(p, -0.2).x, 0.0f);
  // From 2 km the horizon dips by acos(R / (R + 2 km)) = 1.44°, so the sun at −1° is still up.
  EXPECT_GT(sunColorFromTransmittance(p, -1.0, 2000.0).x, 0.01f);
  EXPECT_NEAR(solarDiscRadiance(p) * 2.0 * std::numbers::pi * (1.0 - std::cos(0.2678 * kDeg)), 1.0, 1e-12);
}

}  // namespace
}  // namespace krajina
