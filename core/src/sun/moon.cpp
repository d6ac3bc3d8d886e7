// The moon: J. Meeus, "Astronomical Algorithms", 2nd ed. (1998), ch. 47 (position: the main terms of
// Chapront's ELP-2000/82, about 10" in longitude and 4" in latitude) and ch. 48 (illuminated fraction).
// The nutation, obliquity and sidereal time come from the SPA (spa.cpp), the topocentric parallax uses the
// SPA's §3.12 equations with the moon's horizontal parallax.
//
// Sections: [Tables] [Geocentric] [Topocentric]
#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>

#include "krajina/core/sun.h"

namespace krajina {
namespace {

// ---------------------------------------------------------------------------------------------------------
// [Tables] Meeus tables 47.A (Σl in 1e-6 degrees, Σr in 1e-3 km) and 47.B (Σb in 1e-6 degrees): multiples
// of D (mean elongation), M (sun's mean anomaly), M' (moon's mean anomaly), F (argument of latitude).
// ---------------------------------------------------------------------------------------------------------
struct LongitudeDistanceTerm {
  signed char d, m, m_prime, f;
  double sigma_l, sigma_r;
};
struct LatitudeTerm {
  signed char d, m, m_prime, f;
  double sigma_b;
};

// clang-format off
constexpr LongitudeDistanceTerm kLongitudeDistance[] = {
    {0, 0, 1, 0, 6288774, -20905355},
    {2, 0, -1, 0, 1274027, -3699111},
    {2, 0, 0, 0, 658314, -2955968},
    {0, 0, 2, 0, 213618, -569925},
    {0, 1, 0, 0, -185116, 48888},
    {0, 0, 0, 2, -114332, -3149},
    {2, 0, -2, 0, 58793, 246158},
    {2, -1, -1, 0, 57066, -152138},
    {2, 0, 1, 0, 53322, -170733},
    {2, -1, 0, 0, 45758, -204586},
    {0, 1, -1, 0, -40923, -129620},
    {1, 0, 0, 0, -34720, 108743},
    {0, 1, 1, 0, -30383, 104755},
    {2, 0, 0, -2, 15327, 10321},
    {0, 0, 1, 2, -12528, 0},
    {0, 0, 1, -2, 10980, 79661},
    {4, 0, -1, 0, 10675, -34782},
    {0, 0, 3, 0, 10034, -23210},
    {4, 0, -2, 0, 8548, -21636},
    {2, 1, -1, 0, -7888, 24208},
    {2, 1, 0, 0, -6766, 30824},
    {1, 0, -1, 0, -5163, -8379},
    {1, 1, 0, 0, 4987, -16675},
    {2, -1, 1, 0, 4036, -12831},
    {2, 0, 2, 0, 3994, -10445},
    {4, 0, 0, 0, 3861, -11650},
    {2, 0, -3, 0, 3665, 14403},
    {0, 1, -2, 0, -2689, -7003},
    {2, 0, -1, 2, -2602, 0},
    {2, -1, -2, 0, 2390, 10056},
    {1, 0, 1, 0, -2348, 6322},
    {2, -2, 0, 0, 2236, -9884},
    {0, 1, 2, 0, -2120, 5751},
    {0, 2, 0, 0, -2069, 0},
    {2, -2, -1, 0, 2048, -4950},
    {2, 0, 1, -2, -1773, 4130},
    {2, 0, 0, 2, -1595, 0},
    {4, -1, -1, 0, 1215, -3958},
    {0, 0, 2, 2, -1110, 0},
    {3, 0, -1, 0, -892, 3258},
    {2, 1, 1, 0, -810, 2616},
    {4, -1, -2, 0, 759, -1897},
    {0, 2, -1, 0, -713, -2117},
    {2, 2, -1, 0, -700, 2354},
    {2, 1, -2, 0, 691, 0},
    {2, -1, 0, -2, 596, 0},
    {4, 0, 1, 0, 549, -1423},
    {0, 0, 4, 0, 537, -1117},
    {4, -1, 0, 0, 520, -1571},
    {1, 0, -2, 0, -487, -1739},
    {2, 1, 0, -2, -399, 0},
    {0, 0, 2, -2, -381, -4421},
    {1, 1, 1, 0, 351, 0},
    {3, 0, -2, 0, -340, 0},
    {4, 0, -3, 0, 330, 0},
    {2, -1, 2, 0, 327, 0},
    {0, 2, 1, 0, -323, 1165},
    {1, 1, -1, 0, 299, 0},
    {2, 0, 3, 0, 294, 0},
    {2, 0, -1, -2, 0, 8752},
};

constexpr LatitudeTerm kLatitude[] = {
    {0, 0, 0, 1, 5128122},
    {0, 0, 1, 1, 280602},
    {0, 0, 1, -1, 277693},
    {2, 0, 0, -1, 173237},
    {2, 0, -1, 1, 55413},
    {2, 0, -1, -1, 46271},
    {2, 0, 0, 1, 32573},
    {0, 0, 2, 1, 17198},
    {2, 0, 1, -1, 9266},
    {0, 0, 2, -1, 8822},
    {2, -1, 0, -1, 8216},
    {2, 0, -2, -1, 4324},
    {2, 0, 1, 1, 4200},
    {2, 1, 0, -1, -3359},
    {2, -1, -1, 1, 2463},
    {2, -1, 0, 1, 2211},
    {2, -1, -1, -1, 2065},
    {0, 1, -1, -1, -1870},
    {4, 0, -1, -1, 1828},
    {0, 1, 0, 1, -1794},
    {0, 0, 0, 3, -1749},
    {0, 1, -1, 1, -1565},
    {1, 0, 0, 1, -1491},
    {0, 1, 1, 1, -1475},
    {0, 1, 1, -1, -1410},
    {0, 1, 0, -1, -1344},
    {1, 0, 0, -1, -1335},
    {0, 0, 3, 1, 1107},
    {4, 0, 0, -1, 1021},
    {4, 0, -1, 1, 833},
    {0, 0, 1, -3, 777},
    {4, 0, -2, 1, 671},
    {2, 0, 0, -3, 607},
    {2, 0, 2, -1, 596},
    {2, -1, 1, -1, 491},
    {2, 0, -2, 1, -451},
    {0, 0, 3, -1, 439},
    {2, 0, 2, 1, 422},
    {2, 0, -3, -1, 421},
    {2, 1, -1, 1, -366},
    {2, 1, 0, 1, -351},
    {4, 0, 0, 1, 331},
    {2, -1, 1, 1, 315},
    {2, -2, 0, -1, 302},
    {0, 0, 1, 3, -283},
    {2, 1, 1, -1, -229},
    {1, 1, 0, -1, 223},
    {1, 1, 0, 1, 223},
    {0, 1, -2, -1, -220},
    {2, 1, -1, -1, -220},
    {1, 0, 1, 1, -185},
    {2, -1, -2, -1, 181},
    {0, 1, 2, 1, -177},
    {4, 0, -2, -1, 176},
    {4, -1, -1, -1, 166},
    {1, 0, 1, -1, -164},
    {4, 0, 1, -1, 132},
    {1, 0, -1, -1, -119},
    {4, -1, 0, -1, 115},
    {2, -2, 0, 1, 107},
};
// clang-format on

static_assert(std::size(kLongitudeDistance) == 60 && std::size(kLatitude) == 60);

constexpr double kPi = std::numbers::pi;
constexpr double kAu_km = 149597870.7;
constexpr double kEarthEquatorialRadius_km = 6378.14;

constexpr double rad(double deg) {
  return deg * (kPi / 180.0);
}
constexpr double deg(double rad) {
  return rad * (180.0 / kPi);
}
double limit360(double degrees) {
  double limited = degrees - 360.0 * std::floor(degrees / 360.0);
  return limited >= 360.0 ? limited - 360.0 : limited;
}

// Meeus ch. 47 for T Julian centuries (TT) from J2000.0: geometric λ, β, Δ.
void moonEcliptic(double t, double& lambda_deg, double& beta_deg, double& distance_km) {
  const double t2 = t * t;
  const double t3 = t2 * t;
  const double t4 = t3 * t;
  // Mean longitude, mean elongation, sun's and moon's mean anomalies, argument of latitude (47.1–47.5).
  const double l_prime =
      limit360(218.3164477 + 481267.88123421 * t - 0.0015786 * t2 + t3 / 538841.0 - t4 / 65194000.0);
  const double d =
      limit360(297.8501921 + 445267.1114034 * t - 0.0018819 * t2 + t3 / 545868.0 - t4 / 113065000.0);
  const double m = limit360(357.5291092 + 35999.0502909 * t - 0.0001536 * t2 + t3 / 24490000.0);
  const double m_prime =
      limit360(134.9633964 + 477198.8675055 * t + 0.0087414 * t2 + t3 / 69699.0 - t4 / 14712000.0);
  const double f =
      limit360(93.2720950 + 483202.0175233 * t - 0.0036539 * t2 - t3 / 3526000.0 + t4 / 863310000.0);
  const double a1 = limit360(119.75 + 131.849 * t);     // Venus
  const double a2 = limit360(53.09 + 479264.290 * t);   // Jupiter
  const double a3 = limit360(313.45 + 481266.484 * t);  // flattening of the Earth
  // The eccentricity of the Earth's orbit shrinks: terms with M are scaled by E, with 2M by E² (47.6).
  const double e = 1.0 - 0.002516 * t - 0.0000074 * t2;
  const double e_power[3] = {1.0, e, e * e};

  double sigma_l = 0.0;
  double sigma_r = 0.0;
  for (const LongitudeDistanceTerm& term : kLongitudeDistance) {
    const double arg = rad(term.d * d + term.m * m + term.m_prime * m_prime + term.f * f);
    const double scale = e_power[term.m < 0 ? -term.m : term.m];
    sigma_l += term.sigma_l * scale * std::sin(arg);
    sigma_r += term.sigma_r * scale * std::cos(arg);
  }
  double sigma_b = 0.0;
  for (const LatitudeTerm& term : kLatitude) {
    const double arg = rad(term.d * d + term.m * m + term.m_prime * m_prime + term.f * f);
    sigma_b += term.sigma_b * e_power[term.m < 0 ? -term.m : term.m] * std::sin(arg);
  }
  // Venus, Jupiter and the Earth's flattening.
  sigma_l += 3958.0 * std::sin(rad(a1)) + 1962.0 * std::sin(rad(l_prime - f)) + 318.0 * std::sin(rad(a2));
  sigma_b += -2235.0 * std::sin(rad(l_prime)) + 382.0 * std::sin(rad(a3)) + 175.0 * std::sin(rad(a1 - f)) +
             175.0 * std::sin(rad(a1 + f)) + 127.0 * std::sin(rad(l_prime - m_prime)) -
             115.0 * std::sin(rad(l_prime + m_prime));

  lambda_deg = limit360(l_prime + sigma_l / 1.0e6);
  beta_deg = sigma_b / 1.0e6;
  distance_km = 385000.56 + sigma_r / 1000.0;
}

// Meeus ch. 48 (48.2, 48.3, 48.1): phase angle and illuminated fraction from the geocentric elongation.
void illumination(MoonPosition& moon, const SunEcliptic& sun) {
  const double cos_psi = std::cos(rad(moon.latitude_deg)) *
                         std::cos(rad(moon.apparent_longitude_deg - sun.apparent_longitude_deg));
  const double psi = std::acos(std::clamp(cos_psi, -1.0, 1.0));
  const double sun_km = sun.distance_au * kAu_km;
  const double i = std::atan2(sun_km * std::sin(psi), moon.distance_km - sun_km * std::cos(psi));
  moon.phase_angle_deg = deg(i);
  moon.illuminated_fraction = (1.0 + std::cos(i)) / 2.0;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// [Geocentric]
// ---------------------------------------------------------------------------------------------------------
MoonPosition moonGeocentric(double julian_ephemeris_day) {
  MoonPosition moon;
  const double t = (julian_ephemeris_day - 2451545.0) / 36525.0;
  moonEcliptic(t, moon.geometric_longitude_deg, moon.latitude_deg, moon.distance_km);
  const SunEcliptic sun = sunEcliptic(julian_ephemeris_day);
  moon.apparent_longitude_deg = limit360(moon.geometric_longitude_deg + sun.nutation_longitude_deg);
  illumination(moon, sun);
  return moon;
}

// ---------------------------------------------------------------------------------------------------------
// [Topocentric] As the SPA's §3.9–3.15 with the moon's horizontal parallax; no refraction.
// ---------------------------------------------------------------------------------------------------------
Result<MoonPosition> moonPosition(const SpaInput& input) {
  auto sun = spaSunPosition(input);  // validates the input; gives ν, ε and the nutation for the instant
  if (!sun) return sun.error();
  MoonPosition moon = moonGeocentric(sun->julian_ephemeris_day);

  const double lambda = rad(moon.apparent_longitude_deg);
  const double beta = rad(moon.latitude_deg);
  const double epsilon = rad(sun->true_obliquity_deg);
  const double alpha_deg = limit360(deg(std::atan2(
      std::sin(lambda) * std::cos(epsilon) - std::tan(beta) * std::sin(epsilon), std::cos(lambda))));
  const double delta =
      std::asin(std::sin(beta) * std::cos(epsilon) + std::cos(beta) * std::sin(epsilon) * std::sin(lambda));
  const double h = rad(limit360(sun->sidereal_time_deg + input.longitude_deg - alpha_deg));

  const double phi = rad(input.latitude_deg);
  const double parallax = std::asin(kEarthEquatorialRadius_km / moon.distance_km);
  const double u = std::atan(0.99664719 * std::tan(phi));
  const double x = std::cos(u) + input.elevation_m / 6378140.0 * std::cos(phi);
  const double y = 0.99664719 * std::sin(u) + input.elevation_m / 6378140.0 * std::sin(phi);
  const double denominator = std::cos(delta) - x * std::sin(parallax) * std::cos(h);
  const double delta_alpha = std::atan2(-x * std::sin(parallax) * std::sin(h), denominator);
  const double delta_prime =
      std::atan2((std::sin(delta) - y * std::sin(parallax)) * std::cos(delta_alpha), denominator);
  const double h_prime = h - delta_alpha;

  moon.elevation_deg = deg(std::asin(std::sin(phi) * std::sin(delta_prime) +
                                     std::cos(phi) * std::cos(delta_prime) * std::cos(h_prime)));
  moon.azimuth_deg = limit360(deg(std::atan2(std::sin(h_prime), std::cos(h_prime) * std::sin(phi) -
                                                                    std::tan(delta_prime) * std::cos(phi))) +
                              180.0);
  return moon;
}

}  // namespace krajina
