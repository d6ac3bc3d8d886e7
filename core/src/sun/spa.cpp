// NREL Solar Position Algorithm: I. Reda & A. Andreas, "Solar Position Algorithm for Solar Radiation
// Applications", NREL/TP-560-34302 (2004, revised 2008). Implemented from the report's equations (§3, the
// step numbers below are its sections) and its tables A4.2 (Earth periodic terms, from VSOP87 via Meeus)
// and A4.3 (nutation, from Meeus table 22.A). Not derived from NREL's C code, whose licence forbids
// redistribution.
//
// Sections: [Tables] [Helpers] [Geocentric sun §3.1–3.10] [Topocentric §3.11–3.15, §A.1] [Rise/set §A.2]
#include <cmath>
#include <iterator>
#include <numbers>
#include <span>

#include <fmt/format.h>

#include "krajina/core/sun.h"

namespace krajina {
namespace {

// ---------------------------------------------------------------------------------------------------------
// [Tables] Table A4.2: each term is A·cos(B + C·JME), B in radians, C in radians per Julian millennium.
// ---------------------------------------------------------------------------------------------------------
struct PeriodicTerm {
  double a, b, c;
};
// clang-format off
constexpr PeriodicTerm kL0[] = {
    {175347046, 0, 0},
    {3341656, 4.6692568, 6283.07585},
    {34894, 4.6261, 12566.1517},
    {3497, 2.7441, 5753.3849},
    {3418, 2.8289, 3.5231},
    {3136, 3.6277, 77713.7715},
    {2676, 4.4181, 7860.4194},
    {2343, 6.1352, 3930.2097},
    {1324, 0.7425, 11506.7698},
    {1273, 2.0371, 529.691},
    {1199, 1.1096, 1577.3435},
    {990, 5.233, 5884.927},
    {902, 2.045, 26.298},
    {857, 3.508, 398.149},
    {780, 1.179, 5223.694},
    {753, 2.533, 5507.553},
    {505, 4.583, 18849.228},
    {492, 4.205, 775.523},
    {357, 2.92, 0.067},
    {317, 5.849, 11790.629},
    {284, 1.899, 796.298},
    {271, 0.315, 10977.079},
    {243, 0.345, 5486.778},
    {206, 4.806, 2544.314},
    {205, 1.869, 5573.143},
    {202, 2.458, 6069.777},
    {156, 0.833, 213.299},
    {132, 3.411, 2942.463},
    {126, 1.083, 20.775},
    {115, 0.645, 0.98},
    {103, 0.636, 4694.003},
    {102, 0.976, 15720.839},
    {102, 4.267, 7.114},
    {99, 6.21, 2146.17},
    {98, 0.68, 155.42},
    {86, 5.98, 161000.69},
    {85, 1.3, 6275.96},
    {85, 3.67, 71430.7},
    {80, 1.81, 17260.15},
    {79, 3.04, 12036.46},
    {75, 1.76, 5088.63},
    {74, 3.5, 3154.69},
    {74, 4.68, 801.82},
    {70, 0.83, 9437.76},
    {62, 3.98, 8827.39},
    {61, 1.82, 7084.9},
    {57, 2.78, 6286.6},
    {56, 4.39, 14143.5},
    {56, 3.47, 6279.55},
    {52, 0.19, 12139.55},
    {52, 1.33, 1748.02},
    {51, 0.28, 5856.48},
    {49, 0.49, 1194.45},
    {41, 5.37, 8429.24},
    {41, 2.4, 19651.05},
    {39, 6.17, 10447.39},
    {37, 6.04, 10213.29},
    {37, 2.57, 1059.38},
    {36, 1.71, 2352.87},
    {36, 1.78, 6812.77},
    {33, 0.59, 17789.85},
    {30, 0.44, 83996.85},
    {30, 2.74, 1349.87},
    {25, 3.16, 4690.48},
};

constexpr PeriodicTerm kL1[] = {
    {628331966747, 0, 0},
    {206059, 2.678235, 6283.07585},
    {4303, 2.6351, 12566.1517},
    {425, 1.59, 3.523},
    {119, 5.796, 26.298},
    {109, 2.966, 1577.344},
    {93, 2.59, 18849.23},
    {72, 1.14, 529.69},
    {68, 1.87, 398.15},
    {67, 4.41, 5507.55},
    {59, 2.89, 5223.69},
    {56, 2.17, 155.42},
    {45, 0.4, 796.3},
    {36, 0.47, 775.52},
    {29, 2.65, 7.11},
    {21, 5.34, 0.98},
    {19, 1.85, 5486.78},
    {19, 4.97, 213.3},
    {17, 2.99, 6275.96},
    {16, 0.03, 2544.31},
    {16, 1.43, 2146.17},
    {15, 1.21, 10977.08},
    {12, 2.83, 1748.02},
    {12, 3.26, 5088.63},
    {12, 5.27, 1194.45},
    {12, 2.08, 4694},
    {11, 0.77, 553.57},
    {10, 1.3, 6286.6},
    {10, 4.24, 1349.87},
    {9, 2.7, 242.73},
    {9, 5.64, 951.72},
    {8, 5.3, 2352.87},
    {6, 2.65, 9437.76},
    {6, 4.67, 4690.48},
};

constexpr PeriodicTerm kL2[] = {
    {52919, 0, 0},
    {8720, 1.0721, 6283.0758},
    {309, 0.867, 12566.152},
    {27, 0.05, 3.52},
    {16, 5.19, 26.3},
    {16, 3.68, 155.42},
    {10, 0.76, 18849.23},
    {9, 2.06, 77713.77},
    {7, 0.83, 775.52},
    {5, 4.66, 1577.34},
    {4, 1.03, 7.11},
    {4, 3.44, 5573.14},
    {3, 5.14, 796.3},
    {3, 6.05, 5507.55},
    {3, 1.19, 242.73},
    {3, 6.12, 529.69},
    {3, 0.31, 398.15},
    {3, 2.28, 553.57},
    {2, 4.38, 5223.69},
    {2, 3.75, 0.98},
};

constexpr PeriodicTerm kL3[] = {
    {289, 5.844, 6283.076},
    {35, 0, 0},
    {17, 5.49, 12566.15},
    {3, 5.2, 155.42},
    {1, 4.72, 3.52},
    {1, 5.3, 18849.23},
    {1, 5.97, 242.73},
};

constexpr PeriodicTerm kL4[] = {
    {114, 3.142, 0},
    {8, 4.13, 6283.08},
    {1, 3.84, 12566.15},
};

constexpr PeriodicTerm kL5[] = {
    {1, 3.14, 0},
};

constexpr PeriodicTerm kB0[] = {
    {280, 3.199, 84334.662},
    {102, 5.422, 5507.553},
    {80, 3.88, 5223.69},
    {44, 3.7, 2352.87},
    {32, 4, 1577.34},
};

constexpr PeriodicTerm kB1[] = {
    {9, 3.9, 5507.55},
    {6, 1.73, 5223.69},
};

constexpr PeriodicTerm kR0[] = {
    {100013989, 0, 0},
    {1670700, 3.0984635, 6283.07585},
    {13956, 3.05525, 12566.1517},
    {3084, 5.1985, 77713.7715},
    {1628, 1.1739, 5753.3849},
    {1576, 2.8469, 7860.4194},
    {925, 5.453, 11506.77},
    {542, 4.564, 3930.21},
    {472, 3.661, 5884.927},
    {346, 0.964, 5507.553},
    {329, 5.9, 5223.694},
    {307, 0.299, 5573.143},
    {243, 4.273, 11790.629},
    {212, 5.847, 1577.344},
    {186, 5.022, 10977.079},
    {175, 3.012, 18849.228},
    {110, 5.055, 5486.778},
    {98, 0.89, 6069.78},
    {86, 5.69, 15720.84},
    {86, 1.27, 161000.69},
    {65, 0.27, 17260.15},
    {63, 0.92, 529.69},
    {57, 2.01, 83996.85},
    {56, 5.24, 71430.7},
    {49, 3.25, 2544.31},
    {47, 2.58, 775.52},
    {45, 5.54, 9437.76},
    {43, 6.01, 6275.96},
    {39, 5.36, 4694},
    {38, 2.39, 8827.39},
    {37, 0.83, 19651.05},
    {37, 4.9, 12139.55},
    {36, 1.67, 12036.46},
    {35, 1.84, 2942.46},
    {33, 0.24, 7084.9},
    {32, 0.18, 5088.63},
    {32, 1.78, 398.15},
    {28, 1.21, 6286.6},
    {28, 1.9, 6279.55},
    {26, 4.59, 10447.39},
};

constexpr PeriodicTerm kR1[] = {
    {103019, 1.10749, 6283.07585},
    {1721, 1.0644, 12566.1517},
    {702, 3.142, 0},
    {32, 1.02, 18849.23},
    {31, 2.84, 5507.55},
    {25, 1.32, 5223.69},
    {18, 1.42, 1577.34},
    {10, 5.91, 10977.08},
    {9, 1.42, 6275.96},
    {9, 0.27, 5486.78},
};

constexpr PeriodicTerm kR2[] = {
    {4359, 5.7846, 6283.0758},
    {124, 5.579, 12566.152},
    {12, 3.14, 0},
    {9, 3.63, 77713.77},
    {6, 1.87, 5573.14},
    {3, 5.47, 18849.23},
};

constexpr PeriodicTerm kR3[] = {
    {145, 4.273, 6283.076},
    {7, 3.92, 12566.15},
};

constexpr PeriodicTerm kR4[] = {
    {4, 2.56, 6283.08},
};

constexpr std::span<const PeriodicTerm> kL[] = {kL0, kL1, kL2, kL3, kL4, kL5};
constexpr std::span<const PeriodicTerm> kB[] = {kB0, kB1};
constexpr std::span<const PeriodicTerm> kR[] = {kR0, kR1, kR2, kR3, kR4};

// Table A4.3: multipliers of (D, M, M', F, Ω) and the coefficients of
// Δψ = Σ (a + b·JCE)·sin(Σ X·Y) and Δε = Σ (c + d·JCE)·cos(Σ X·Y), in 0.0001".
struct NutationTerm {
  signed char y[5];
  double a, b, c, d;
};

constexpr NutationTerm kNutation[] = {
    {{0, 0, 0, 0, 1}, -171996, -174.2, 92025, 8.9},
    {{-2, 0, 0, 2, 2}, -13187, -1.6, 5736, -3.1},
    {{0, 0, 0, 2, 2}, -2274, -0.2, 977, -0.5},
    {{0, 0, 0, 0, 2}, 2062, 0.2, -895, 0.5},
    {{0, 1, 0, 0, 0}, 1426, -3.4, 54, -0.1},
    {{0, 0, 1, 0, 0}, 712, 0.1, -7, 0},
    {{-2, 1, 0, 2, 2}, -517, 1.2, 224, -0.6},
    {{0, 0, 0, 2, 1}, -386, -0.4, 200, 0},
    {{0, 0, 1, 2, 2}, -301, 0, 129, -0.1},
    {{-2, -1, 0, 2, 2}, 217, -0.5, -95, 0.3},
    {{-2, 0, 1, 0, 0}, -158, 0, 0, 0},
    {{-2, 0, 0, 2, 1}, 129, 0.1, -70, 0},
    {{0, 0, -1, 2, 2}, 123, 0, -53, 0},
    {{2, 0, 0, 0, 0}, 63, 0, 0, 0},
    {{0, 0, 1, 0, 1}, 63, 0.1, -33, 0},
    {{2, 0, -1, 2, 2}, -59, 0, 26, 0},
    {{0, 0, -1, 0, 1}, -58, -0.1, 32, 0},
    {{0, 0, 1, 2, 1}, -51, 0, 27, 0},
    {{-2, 0, 2, 0, 0}, 48, 0, 0, 0},
    {{0, 0, -2, 2, 1}, 46, 0, -24, 0},
    {{2, 0, 0, 2, 2}, -38, 0, 16, 0},
    {{0, 0, 2, 2, 2}, -31, 0, 13, 0},
    {{0, 0, 2, 0, 0}, 29, 0, 0, 0},
    {{-2, 0, 1, 2, 2}, 29, 0, -12, 0},
    {{0, 0, 0, 2, 0}, 26, 0, 0, 0},
    {{-2, 0, 0, 2, 0}, -22, 0, 0, 0},
    {{0, 0, -1, 2, 1}, 21, 0, -10, 0},
    {{0, 2, 0, 0, 0}, 17, -0.1, 0, 0},
    {{2, 0, -1, 0, 1}, 16, 0, -8, 0},
    {{-2, 2, 0, 2, 2}, -16, 0.1, 7, 0},
    {{0, 1, 0, 0, 1}, -15, 0, 9, 0},
    {{-2, 0, 1, 0, 1}, -13, 0, 7, 0},
    {{0, -1, 0, 0, 1}, -12, 0, 6, 0},
    {{0, 0, 2, -2, 0}, 11, 0, 0, 0},
    {{2, 0, -1, 2, 1}, -10, 0, 5, 0},
    {{2, 0, 1, 2, 2}, -8, 0, 3, 0},
    {{0, 1, 0, 2, 2}, 7, 0, -3, 0},
    {{-2, 1, 1, 0, 0}, -7, 0, 0, 0},
    {{0, -1, 0, 2, 2}, -7, 0, 3, 0},
    {{2, 0, 0, 2, 1}, -7, 0, 3, 0},
    {{2, 0, 1, 0, 0}, 6, 0, 0, 0},
    {{-2, 0, 2, 2, 2}, 6, 0, -3, 0},
    {{-2, 0, 1, 2, 1}, 6, 0, -3, 0},
    {{2, 0, -2, 0, 1}, -6, 0, 3, 0},
    {{2, 0, 0, 0, 1}, -6, 0, 3, 0},
    {{0, -1, 1, 0, 0}, 5, 0, 0, 0},
    {{-2, -1, 0, 2, 1}, -5, 0, 3, 0},
    {{-2, 0, 0, 0, 1}, -5, 0, 3, 0},
    {{0, 0, 2, 2, 1}, -5, 0, 3, 0},
    {{-2, 0, 2, 0, 1}, 4, 0, 0, 0},
    {{-2, 1, 0, 2, 1}, 4, 0, 0, 0},
    {{0, 0, 1, -2, 0}, 4, 0, 0, 0},
    {{-1, 0, 1, 0, 0}, -4, 0, 0, 0},
    {{-2, 1, 0, 0, 0}, -4, 0, 0, 0},
    {{1, 0, 0, 0, 0}, -4, 0, 0, 0},
    {{0, 0, 1, 2, 0}, 3, 0, 0, 0},
    {{0, 0, -2, 2, 2}, -3, 0, 0, 0},
    {{-1, -1, 1, 0, 0}, -3, 0, 0, 0},
    {{0, 1, 1, 0, 0}, -3, 0, 0, 0},
    {{0, -1, 1, 2, 2}, -3, 0, 0, 0},
    {{2, -1, -1, 2, 2}, -3, 0, 0, 0},
    {{0, 0, 3, 2, 2}, -3, 0, 0, 0},
    {{2, -1, 0, 2, 2}, -3, 0, 0, 0},
};
// clang-format on

static_assert(std::size(kL0) == 64 && std::size(kL1) == 34 && std::size(kL2) == 20 && std::size(kL3) == 7);
static_assert(std::size(kR0) == 40 && std::size(kR1) == 10 && std::size(kR2) == 6 && std::size(kR3) == 2);
static_assert(std::size(kNutation) == 63);

// ---------------------------------------------------------------------------------------------------------
// [Helpers]
// ---------------------------------------------------------------------------------------------------------
constexpr double kPi = std::numbers::pi;
constexpr double kSunRadius_deg =
    0.26667;  // apparent radius, for the sunrise altitude h0' = −(radius + refraction)

constexpr double rad(double deg) {
  return deg * (kPi / 180.0);
}
constexpr double deg(double rad) {
  return rad * (180.0 / kPi);
}

double limit360(double degrees) {
  double limited = degrees - 360.0 * std::floor(degrees / 360.0);
  if (limited >= 360.0) limited -= 360.0;  // −1e-17 → 360 after rounding
  return limited;
}
double limit180(double degrees) {  // (−180, 180]
  const double limited = limit360(degrees);
  return limited > 180.0 ? limited - 360.0 : limited;
}
double limit01(double x) {
  return x - std::floor(x);
}

// §3.2: (X0 + X1·JME + X2·JME² + …) / 10⁸, each Xi = Σ A·cos(B + C·JME).
double earthSeries(std::span<const std::span<const PeriodicTerm>> series, double jme) {
  double value = 0.0;
  double power = 1.0;
  for (const auto& terms : series) {
    double sum = 0.0;
    for (const PeriodicTerm& t : terms) sum += t.a * std::cos(t.b + t.c * jme);
    value += sum * power;
    power *= jme;
  }
  return value / 1.0e8;
}

// ---------------------------------------------------------------------------------------------------------
// [Geocentric sun §3.1–3.10]
// ---------------------------------------------------------------------------------------------------------
struct GeocentricSun {
  double jme = 0.0;
  double l_deg = 0.0, b_deg = 0.0, r_au = 0.0;
  double delta_psi_deg = 0.0, delta_epsilon_deg = 0.0, epsilon_deg = 0.0;
  double lambda_deg = 0.0, beta_deg = 0.0;
  double alpha_deg = 0.0, delta_deg = 0.0;
};

// §3.4: nutation in longitude and obliquity, degrees.
void nutation(double jce, double& delta_psi_deg, double& delta_epsilon_deg) {
  const double jce2 = jce * jce;
  const double jce3 = jce2 * jce;
  const double x[5] = {
      297.85036 + 445267.111480 * jce - 0.0019142 * jce2 + jce3 / 189474.0,  // D, mean elongation moon–sun
      357.52772 + 35999.050340 * jce - 0.0001603 * jce2 - jce3 / 300000.0,   // M, sun's mean anomaly
      134.96298 + 477198.867398 * jce + 0.0086972 * jce2 + jce3 / 56250.0,   // M', moon's mean anomaly
      93.27191 + 483202.017538 * jce - 0.0036825 * jce2 + jce3 / 327270.0,   // F, moon's argument of latitude
      125.04452 - 1934.136261 * jce + 0.0020708 * jce2 + jce3 / 450000.0,    // Ω, moon's ascending node
  };
  double sum_psi = 0.0;
  double sum_epsilon = 0.0;
  for (const NutationTerm& t : kNutation) {
    double arg = 0.0;
    for (int j = 0; j < 5; ++j) arg += x[j] * t.y[j];
    arg = rad(arg);
    sum_psi += (t.a + t.b * jce) * std::sin(arg);
    sum_epsilon += (t.c + t.d * jce) * std::cos(arg);
  }
  delta_psi_deg = sum_psi / 36000000.0;
  delta_epsilon_deg = sum_epsilon / 36000000.0;
}

GeocentricSun geocentricSun(double jde) {
  GeocentricSun g;
  const double jce = (jde - 2451545.0) / 36525.0;  // §3.1.4
  g.jme = jce / 10.0;

  g.l_deg = limit360(deg(earthSeries(kL, g.jme)));  // §3.2
  g.b_deg = deg(earthSeries(kB, g.jme));
  g.r_au = earthSeries(kR, g.jme);

  const double theta_deg = limit360(g.l_deg + 180.0);  // §3.3, geocentric
  g.beta_deg = -g.b_deg;

  nutation(jce, g.delta_psi_deg, g.delta_epsilon_deg);  // §3.4

  const double u = g.jme / 10.0;  // §3.5, mean obliquity in arcseconds (Laskar's polynomial)
  const double epsilon0_arcsec =
      84381.448 +
      u * (-4680.93 +
           u * (-1.55 +
                u * (1999.25 +
                     u * (-51.38 +
                          u * (-249.67 + u * (-39.05 + u * (7.12 + u * (27.87 + u * (5.79 + u * 2.45)))))))));
  g.epsilon_deg = epsilon0_arcsec / 3600.0 + g.delta_epsilon_deg;

  const double aberration_deg = -20.4898 / (3600.0 * g.r_au);   // §3.6
  g.lambda_deg = theta_deg + g.delta_psi_deg + aberration_deg;  // §3.7

  const double lambda = rad(g.lambda_deg);  // §3.9, §3.10
  const double epsilon = rad(g.epsilon_deg);
  const double beta = rad(g.beta_deg);
  g.alpha_deg = limit360(deg(std::atan2(
      std::sin(lambda) * std::cos(epsilon) - std::tan(beta) * std::sin(epsilon), std::cos(lambda))));
  g.delta_deg = deg(
      std::asin(std::sin(beta) * std::cos(epsilon) + std::cos(beta) * std::sin(epsilon) * std::sin(lambda)));
  return g;
}

// §3.8: apparent sidereal time at Greenwich, degrees.
double siderealTime(double jd, const GeocentricSun& g) {
  const double jc = (jd - 2451545.0) / 36525.0;
  const double nu0 = limit360(280.46061837 + 360.98564736629 * (jd - 2451545.0) + 0.000387933 * jc * jc -
                              jc * jc * jc / 38710000.0);
  return nu0 + g.delta_psi_deg * std::cos(rad(g.epsilon_deg));
}

Status validate(const SpaInput& in) {
  if (auto s = validateDateTime(in.time); !s) return Error{"SPA input: " + s.error().message};
  auto bad = [](std::string_view what, double value, std::string_view range) {
    return Error{fmt::format("SPA input: {} {} outside {}", what, value, range)};
  };
  if (in.time.year < -2000 || in.time.year > 6000) return bad("year", in.time.year, "-2000..6000");
  if (!(std::abs(in.delta_t_s) <= 8000.0)) return bad("delta T (s)", in.delta_t_s, "-8000..8000");
  if (!(std::abs(in.delta_ut1_s) < 1.0)) return bad("delta UT1 (s)", in.delta_ut1_s, "(-1, 1)");
  if (!(std::abs(in.latitude_deg) <= 90.0)) return bad("latitude (deg)", in.latitude_deg, "-90..90");
  if (!(std::abs(in.longitude_deg) <= 180.0)) return bad("longitude (deg)", in.longitude_deg, "-180..180");
  if (!(in.elevation_m >= -6500000.0)) return bad("elevation (m)", in.elevation_m, ">= -6500000");
  if (!(in.pressure_mbar >= 0.0 && in.pressure_mbar <= 5000.0))
    return bad("pressure (mbar)", in.pressure_mbar, "0..5000");
  if (!(in.temperature_c > -273.0 && in.temperature_c <= 6000.0)) {
    return bad("temperature (C)", in.temperature_c, "-273..6000");
  }
  if (!(std::abs(in.refraction_deg) <= 5.0)) return bad("refraction (deg)", in.refraction_deg, "-5..5");
  if (!(std::abs(in.slope_deg) <= 360.0)) return bad("slope (deg)", in.slope_deg, "-360..360");
  if (!(std::abs(in.surface_azimuth_rotation_deg) <= 360.0)) {
    return bad("surface azimuth rotation (deg)", in.surface_azimuth_rotation_deg, "-360..360");
  }
  return Ok{};
}

}  // namespace

SunEcliptic sunEcliptic(double julian_ephemeris_day) {
  const GeocentricSun g = geocentricSun(julian_ephemeris_day);
  return SunEcliptic{g.lambda_deg, g.beta_deg, g.r_au, g.delta_psi_deg, g.epsilon_deg};
}

// ---------------------------------------------------------------------------------------------------------
// [Topocentric §3.11–3.15, §A.1]
// ---------------------------------------------------------------------------------------------------------
Result<SpaPosition> spaSunPosition(const SpaInput& in) {
  if (auto s = validate(in); !s) return s.error();

  SpaPosition p;
  p.julian_day = julianDay(in.time, in.delta_ut1_s);  // §3.1
  p.julian_ephemeris_day = p.julian_day + in.delta_t_s / 86400.0;
  const GeocentricSun g = geocentricSun(p.julian_ephemeris_day);
  p.heliocentric_longitude_deg = g.l_deg;
  p.heliocentric_latitude_deg = g.b_deg;
  p.earth_radius_au = g.r_au;
  p.nutation_longitude_deg = g.delta_psi_deg;
  p.nutation_obliquity_deg = g.delta_epsilon_deg;
  p.true_obliquity_deg = g.epsilon_deg;
  p.apparent_longitude_deg = g.lambda_deg;
  p.sidereal_time_deg = siderealTime(p.julian_day, g);
  p.right_ascension_deg = g.alpha_deg;
  p.declination_deg = g.delta_deg;

  p.hour_angle_deg = limit360(p.sidereal_time_deg + in.longitude_deg - g.alpha_deg);  // §3.11

  // §3.12: parallax in right ascension and declination.
  const double phi = rad(in.latitude_deg);
  const double xi = rad(8.794 / (3600.0 * g.r_au));  // equatorial horizontal parallax
  const double u = std::atan(0.99664719 * std::tan(phi));
  const double x = std::cos(u) + in.elevation_m / 6378140.0 * std::cos(phi);
  const double y = 0.99664719 * std::sin(u) + in.elevation_m / 6378140.0 * std::sin(phi);
  const double h = rad(p.hour_angle_deg);
  const double delta = rad(g.delta_deg);
  const double denominator = std::cos(delta) - x * std::sin(xi) * std::cos(h);
  const double delta_alpha = std::atan2(-x * std::sin(xi) * std::sin(h), denominator);
  const double delta_prime =
      std::atan2((std::sin(delta) - y * std::sin(xi)) * std::cos(delta_alpha), denominator);
  p.topocentric_right_ascension_deg = g.alpha_deg + deg(delta_alpha);
  p.topocentric_declination_deg = deg(delta_prime);
  p.topocentric_hour_angle_deg = p.hour_angle_deg - deg(delta_alpha);  // §3.13

  // §3.14: elevation without and with refraction. Refraction only near and above the horizon: below
  // −(sun radius + refraction) the sun is set and the formula's tan() runs towards its pole at e0 = −5.11°.
  const double h_prime = rad(p.topocentric_hour_angle_deg);
  const double e0_deg = deg(std::asin(std::sin(phi) * std::sin(delta_prime) +
                                      std::cos(phi) * std::cos(delta_prime) * std::cos(h_prime)));
  double refraction_deg = 0.0;
  if (e0_deg >= -(kSunRadius_deg + in.refraction_deg)) {
    refraction_deg = (in.pressure_mbar / 1010.0) * (283.0 / (273.0 + in.temperature_c)) * 1.02 /
                     (60.0 * std::tan(rad(e0_deg + 10.3 / (e0_deg + 5.11))));
  }
  p.elevation_deg = e0_deg + refraction_deg;
  p.zenith_deg = 90.0 - p.elevation_deg;

  // §3.15: astronomers' azimuth Γ (from south, westward), then Φ from north, eastward.
  const double gamma_deg = limit360(deg(std::atan2(
      std::sin(h_prime), std::cos(h_prime) * std::sin(phi) - std::tan(delta_prime) * std::cos(phi))));
  p.azimuth_deg = limit360(gamma_deg + 180.0);

  // §3.16: incidence on a surface with slope ω and azimuth rotation γ.
  const double zenith = rad(p.zenith_deg);
  const double omega = rad(in.slope_deg);
  p.incidence_deg = deg(std::acos(std::cos(zenith) * std::cos(omega) +
                                  std::sin(omega) * std::sin(zenith) *
                                      std::cos(rad(gamma_deg - in.surface_azimuth_rotation_deg))));

  // §A.1: equation of time, from the sun's mean longitude M, in minutes within ±20.
  const double jme = g.jme;
  const double m_deg = limit360(
      280.4664567 +
      jme * (360007.6982779 +
             jme * (0.03032028 + jme * (1.0 / 49931.0 + jme * (-1.0 / 15300.0 + jme * (-1.0 / 2000000.0))))));
  double eot_min = 4.0 * (m_deg - 0.0057183 - g.alpha_deg + g.delta_psi_deg * std::cos(rad(g.epsilon_deg)));
  if (eot_min < -20.0) {
    eot_min += 1440.0;
  } else if (eot_min > 20.0) {
    eot_min -= 1440.0;
  }
  p.equation_of_time_min = eot_min;
  return p;
}

// ---------------------------------------------------------------------------------------------------------
// [Rise/set §A.2] Sun transit, sunrise and sunset for the input's local calendar date.
// ---------------------------------------------------------------------------------------------------------
Result<SunTimes> spaSunTimes(const SpaInput& in) {
  if (auto s = validate(in); !s) return s.error();

  // A.2.1: sidereal time at 0 UT of the date, and α, δ at 0 TT of the days before, of and after it (ΔT = 0).
  DateTime midnight_ut;
  midnight_ut.year = in.time.year;
  midnight_ut.month = in.time.month;
  midnight_ut.day = in.time.day;
  const double jd0 = julianDay(midnight_ut);
  const double nu_deg = siderealTime(jd0, geocentricSun(jd0 + in.delta_t_s / 86400.0));
  double alpha_deg[3];
  double delta_deg[3];
  for (int i = 0; i < 3; ++i) {
    const GeocentricSun g = geocentricSun(jd0 + (i - 1));
    alpha_deg[i] = g.alpha_deg;
    delta_deg[i] = g.delta_deg;
  }

  const double phi = rad(in.latitude_deg);
  const double sigma_deg = in.longitude_deg;
  const double h0_prime_deg = -(kSunRadius_deg + in.refraction_deg);

  // A.2.2–A.2.4: approximate transit m0 and the local hour angle H0 at which the sun's top touches the
  // (refracted) horizon. No H0: the sun stays above (polar day) or below (polar night) all day.
  const double m0_approx = (alpha_deg[1] - sigma_deg - nu_deg) / 360.0;
  const double cos_h0 = (std::sin(rad(h0_prime_deg)) - std::sin(phi) * std::sin(rad(delta_deg[1]))) /
                        (std::cos(phi) * std::cos(rad(delta_deg[1])));
  SunTimes times;
  int count = 3;
  double m[3] = {limit01(m0_approx), 0.0, 0.0};
  if (cos_h0 < -1.0 || cos_h0 > 1.0) {
    times.kind = cos_h0 < -1.0 ? DayKind::PolarDay : DayKind::PolarNight;
    count = 1;
  } else {
    const double h0_deg = deg(std::acos(cos_h0));  // 0..180
    m[1] = limit01(m0_approx - h0_deg / 360.0);
    m[2] = limit01(m0_approx + h0_deg / 360.0);
  }

  // A.2.5–A.2.9: at each m, interpolate α and δ (the report's limit of a wrapped difference to its fraction
  // handles α passing 360° → 0°) and get the local hour angle and the sun's altitude.
  auto interpolate = [](const double v[3], double n) {
    double a = v[1] - v[0];
    double b = v[2] - v[1];
    if (std::abs(a) >= 2.0) a = limit01(a);
    if (std::abs(b) >= 2.0) b = limit01(b);
    return v[1] + n * (a + b + (b - a) * n) / 2.0;
  };
  double h_prime_deg[3] = {};
  double altitude_deg[3] = {};
  double delta_prime_deg[3] = {};
  for (int i = 0; i < count; ++i) {
    const double nu_i = nu_deg + 360.985647 * m[i];
    const double n = m[i] + in.delta_t_s / 86400.0;
    const double alpha_prime = interpolate(alpha_deg, n);
    delta_prime_deg[i] = interpolate(delta_deg, n);
    h_prime_deg[i] = limit180(nu_i + sigma_deg - alpha_prime);
    const double dp = rad(delta_prime_deg[i]);
    altitude_deg[i] = deg(std::asin(std::sin(phi) * std::sin(dp) +
                                    std::cos(phi) * std::cos(dp) * std::cos(rad(h_prime_deg[i]))));
  }

  // A.2.10–A.2.12: corrected fractions of the UT day, then local hours on the input's clock.
  auto local_hours = [&](double day_fraction) {
    return 24.0 * limit01(day_fraction + in.time.utc_offset_h / 24.0);
  };
  times.transit_h = local_hours(m[0] - h_prime_deg[0] / 360.0);
  if (count == 3) {
    auto corrected = [&](int i) {
      return m[i] + (altitude_deg[i] - h0_prime_deg) / (360.0 * std::cos(rad(delta_prime_deg[i])) *
                                                        std::cos(phi) * std::sin(rad(h_prime_deg[i])));
    };
    times.sunrise_h = local_hours(corrected(1));
    times.sunset_h = local_hours(corrected(2));
  }
  return times;
}

SunState sunStateFromSpa(const SpaPosition& position, glm::vec3 color) {
  return sunStateFromAngles(position.azimuth_deg, position.elevation_deg, color);
}

}  // namespace krajina
