// Sun models: the NREL SPA worked example (NREL/TP-560-34302, Table A5.1 and §A.2), the ISO 8601 parser,
// the thesis's sun and the SunState direction convention.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "krajina/core/sun.h"

namespace krajina {
namespace {

constexpr double kPi = std::numbers::pi;

// The report's worked example: Golden, Colorado, 2003-10-17 12:30:30 local, zone −7.
SpaInput reportExample() {
  SpaInput in;
  in.time = DateTime{2003, 10, 17, 12, 30, 30.0, -7.0};
  in.delta_t_s = 67.0;
  in.delta_ut1_s = 0.0;
  in.latitude_deg = 39.742476;
  in.longitude_deg = -105.1786;
  in.elevation_m = 1830.14;
  in.pressure_mbar = 820.0;
  in.temperature_c = 11.0;
  in.slope_deg = 30.0;
  in.surface_azimuth_rotation_deg = -10.0;
  in.refraction_deg = 0.5667;
  return in;
}

double hms(int h, int m, int s) {
  return h + m / 60.0 + s / 3600.0;
}

// ------------------------------------------------------------------------------------------------ SPA
TEST(SpaTest, ReportExampleIntermediateValues) {
  auto p = spaSunPosition(reportExample());
  ASSERT_TRUE(p.ok()) << p.error().message;
  // Tolerances: one unit in the last digit the report prints, so a typo in a table shows up.
  EXPECT_NEAR(p->julian_day, 2452930.312847, 1e-6);
  EXPECT_NEAR(p->heliocentric_longitude_deg, 24.0182616917, 1e-9);
  EXPECT_NEAR(p->heliocentric_latitude_deg, -0.0001011219, 1e-10);
  EXPECT_NEAR(p->earth_radius_au, 0.9965422974, 1e-10);
  EXPECT_NEAR(p->nutation_longitude_deg, -0.00399840, 1e-8);
  EXPECT_NEAR(p->nutation_obliquity_deg, 0.00166657, 1e-8);
  EXPECT_NEAR(p->true_obliquity_deg, 23.440465, 1e-6);
  EXPECT_NEAR(p->apparent_longitude_deg, 204.0085519281, 1e-9);
  EXPECT_NEAR(p->right_ascension_deg, 202.22741, 1e-5);
  EXPECT_NEAR(p->declination_deg, -9.31434, 1e-5);
}

TEST(SpaTest, ReportExampleTopocentric) {
  auto p = spaSunPosition(reportExample());
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_NEAR(p->zenith_deg, 50.111622, 0.0005);
  EXPECT_NEAR(p->azimuth_deg, 194.340241, 0.0005);
  EXPECT_NEAR(p->elevation_deg, 90.0 - 50.111622, 0.0005);
  // Further values of the report's Table A5.1.
  EXPECT_NEAR(p->hour_angle_deg, 11.105902, 1e-5);
  EXPECT_NEAR(p->topocentric_right_ascension_deg, 202.22704, 1e-4);
  EXPECT_NEAR(p->topocentric_declination_deg, -9.316179, 1e-5);
  EXPECT_NEAR(p->topocentric_hour_angle_deg, 11.10629, 1e-4);
  EXPECT_NEAR(p->incidence_deg, 25.18700, 1e-4);
  EXPECT_NEAR(p->equation_of_time_min, 14.641503, 1e-4);
}

TEST(SpaTest, ReportExampleSunriseTransitSunset) {
  auto t = spaSunTimes(reportExample());
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(t->kind, DayKind::Normal);
  ASSERT_TRUE(t->sunrise_h && t->sunset_h);
  const double three_s_h = 3.0 / 3600.0;
  EXPECT_NEAR(*t->sunrise_h, hms(6, 12, 43), three_s_h);
  EXPECT_NEAR(t->transit_h, hms(11, 46, 4), three_s_h);
  EXPECT_NEAR(*t->sunset_h, hms(17, 20, 19), three_s_h);
}

TEST(SpaTest, SameInstantInAnotherZoneGivesTheSamePosition) {
  SpaInput utc = reportExample();
  utc.time = DateTime{2003, 10, 17, 19, 30, 30.0, 0.0};
  auto a = spaSunPosition(reportExample());
  auto b = spaSunPosition(utc);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_DOUBLE_EQ(a->julian_day, b->julian_day);
  EXPECT_NEAR(a->azimuth_deg, b->azimuth_deg, 1e-9);
}

TEST(SpaTest, PolarDayAndNight) {
  SpaInput in;
  in.latitude_deg = 78.2;  // Longyearbyen
  in.longitude_deg = 15.6;
  in.time = DateTime{2024, 6, 21, 12, 0, 0.0, 2.0};
  auto summer = spaSunTimes(in);
  ASSERT_TRUE(summer.ok());
  EXPECT_EQ(summer->kind, DayKind::PolarDay);
  EXPECT_FALSE(summer->sunrise_h.has_value());
  EXPECT_FALSE(summer->sunset_h.has_value());
  // Solar noon there is near 12:00 − 15.6°/15 h + zone 1 h (summer time 2) = about 12:58 local.
  EXPECT_NEAR(summer->transit_h, 12.0 - 15.6 / 15.0 + 2.0, 0.15);
  SpaInput night = in;
  night.time = DateTime{2024, 6, 21, 1, 0, 0.0, 2.0};  // about local solar midnight
  auto midnight_sun = spaSunPosition(night);
  ASSERT_TRUE(midnight_sun.ok());
  EXPECT_GT(midnight_sun->elevation_deg, 0.0);  // the midnight sun
  EXPECT_NEAR(midnight_sun->azimuth_deg, 0.0, 20.0);

  in.time = DateTime{2024, 12, 21, 12, 0, 0.0, 1.0};
  auto winter = spaSunTimes(in);
  ASSERT_TRUE(winter.ok());
  EXPECT_EQ(winter->kind, DayKind::PolarNight);
  EXPECT_FALSE(winter->sunrise_h.has_value());

  in.latitude_deg = -78.2;  // and the other way round in the south
  auto south = spaSunTimes(in);
  ASSERT_TRUE(south.ok());
  EXPECT_EQ(south->kind, DayKind::PolarDay);
}

TEST(SpaTest, EquinoxDayIsTwelveHoursAtTheEquator) {
  SpaInput in;
  in.time = DateTime{2024, 3, 20, 12, 0, 0.0, 0.0};
  auto t = spaSunTimes(in);
  ASSERT_TRUE(t.ok());
  ASSERT_EQ(t->kind, DayKind::Normal);
  // Refraction and the sun's radius (h0' = −0.8334°) lengthen the day by 2 × 0.8334°/(15°/h) = 6.7 min.
  EXPECT_NEAR(*t->sunset_h - *t->sunrise_h, 12.0 + 6.7 / 60.0, 1.0 / 60.0);
  // Solar noon at longitude 0 is 12:00 minus the equation of time (about +7.5 min on 20 March).
  EXPECT_NEAR(t->transit_h, 12.0 + 7.5 / 60.0, 1.0 / 60.0);
}

TEST(SpaTest, RejectsInputsOutsideTheReportsRanges) {
  SpaInput in = reportExample();
  in.latitude_deg = 95.0;
  auto p = spaSunPosition(in);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find("latitude"), std::string::npos) << p.error().message;

  in = reportExample();
  in.time.year = 7000;
  EXPECT_FALSE(spaSunPosition(in).ok());
  in = reportExample();
  in.time.month = 13;
  auto q = spaSunTimes(in);
  ASSERT_FALSE(q.ok());
  EXPECT_NE(q.error().message.find("month 13"), std::string::npos) << q.error().message;
  in = reportExample();
  in.delta_ut1_s = 1.5;
  EXPECT_FALSE(spaSunPosition(in).ok());
  in = reportExample();
  in.pressure_mbar = std::nan("");
  EXPECT_FALSE(spaSunPosition(in).ok());
}

TEST(SpaTest, SunStateFollowsTheSpaAngles) {
  auto p = spaSunPosition(reportExample());
  ASSERT_TRUE(p.ok());
  const SunState s = sunStateFromSpa(*p);
  EXPECT_DOUBLE_EQ(s.azimuth_deg, p->azimuth_deg);
  EXPECT_DOUBLE_EQ(s.elevation_deg, p->elevation_deg);
  // Azimuth 194° (south-south-west): mostly +z (south), a little −x (west), up.
  EXPECT_GT(s.direction.z, 0.7f);
  EXPECT_LT(s.direction.x, 0.0f);
  EXPECT_NEAR(s.direction.y, std::sin(p->elevation_deg * kPi / 180.0), 1e-6);
}

// ------------------------------------------------------------------------------------------ DateTime
TEST(DateTimeTest, ParsesOffsetsAndZ) {
  auto a = parseDateTime("2003-10-17T12:30:30-07:00");
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_EQ(a->year, 2003);
  EXPECT_EQ(a->month, 10);
  EXPECT_EQ(a->day, 17);
  EXPECT_EQ(a->hour, 12);
  EXPECT_EQ(a->minute, 30);
  EXPECT_DOUBLE_EQ(a->second, 30.0);
  EXPECT_DOUBLE_EQ(a->utc_offset_h, -7.0);

  auto z = parseDateTime("2003-10-17T19:30:30Z");
  ASSERT_TRUE(z.ok()) << z.error().message;
  EXPECT_DOUBLE_EQ(z->utc_offset_h, 0.0);
  EXPECT_DOUBLE_EQ(julianDay(*a), julianDay(*z));  // the same instant
  EXPECT_NEAR(julianDay(*z), 2452930.312847, 1e-6);

  auto compact = parseDateTime("2024-06-21T06:15:00.250+0530");
  ASSERT_TRUE(compact.ok()) << compact.error().message;
  EXPECT_DOUBLE_EQ(compact->utc_offset_h, 5.5);
  EXPECT_NEAR(compact->second, 0.25, 1e-12);
  auto hours_only = parseDateTime("2024-06-21T06:15+02");
  ASSERT_TRUE(hours_only.ok()) << hours_only.error().message;
  EXPECT_DOUBLE_EQ(hours_only->utc_offset_h, 2.0);
}

TEST(DateTimeTest, NoOffsetTakesTheGivenZoneOrFails) {
  auto with_zone = parseDateTime("2003-10-17 12:30", -7.0);
  ASSERT_TRUE(with_zone.ok()) << with_zone.error().message;
  EXPECT_EQ(with_zone->hour, 12);
  EXPECT_EQ(with_zone->minute, 30);
  EXPECT_DOUBLE_EQ(with_zone->second, 0.0);
  EXPECT_DOUBLE_EQ(with_zone->utc_offset_h, -7.0);
  auto date_only = parseDateTime("2003-10-17", 1.0);
  ASSERT_TRUE(date_only.ok());
  EXPECT_EQ(date_only->hour, 0);

  auto without = parseDateTime("2003-10-17 12:30");
  ASSERT_FALSE(without.ok());
  EXPECT_NE(without.error().message.find("offset"), std::string::npos) << without.error().message;
}

TEST(DateTimeTest, RejectsMalformedStringsWithClearErrors) {
  struct Case {
    const char* text;
    const char* expected;  // part of the message
  };
  const Case cases[] = {
      {"2003-13-17T12:30:30Z", "column 6: month 13 outside 1..12"},
      {"2003-10-32T12:30:30Z", "column 9: day 32 outside 1..31"},
      {"2003-02-29T12:00Z", "day 29 outside 1..28"},  // 2003 is no leap year
      {"2003-10-17T25:30:30Z", "column 12: hour 25 outside 0..23"},
      {"2003-10-17T12:60Z", "minute 60 outside 0..59"},
      {"2003-10-17T12:30:61Z", "second 61 outside 0..59"},
      {"2003-10-17T12:30:30+19:00", "offset hours 19 outside 0..18"},
      {"garbage", "column 1: expected 4 digits for the year, found 'g'"},
      {"", "expected 4 digits for the year, found the end of the text"},
      {"2003/10/17", "column 5: expected '-' after the year, found '/'"},
      {"2003-10-17T12", "expected ':' after the hour, found the end of the text"},
      {"2003-10-17T12:30:30Zjunk", "unexpected 'j'"},
      {"2003-10-17X12:30", "expected 'T', a UTC offset or the end, found 'X'"},
      {"2003-1-17T12:30Z", "expected 2 digits for the month"},
  };
  for (const Case& c : cases) {
    auto r = parseDateTime(c.text, 0.0);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.error().message.find(c.expected), std::string::npos)
        << "text: " << c.text << "\nmessage: " << r.error().message;
    EXPECT_NE(r.error().message.find(std::string("\"") + c.text + "\""), std::string::npos)
        << r.error().message;
  }
  EXPECT_TRUE(parseDateTime("2004-02-29T12:00Z").ok());   // leap year
  EXPECT_TRUE(parseDateTime("2000-02-29T12:00Z").ok());   // divisible by 400
  EXPECT_FALSE(parseDateTime("1900-02-29T12:00Z").ok());  // divisible by 100
}

TEST(DateTimeTest, FormatRoundTrips) {
  for (const char* text :
       {"2003-10-17T12:30:30-07:00", "2003-10-17T19:30:30Z", "2024-06-21T06:15:00.250+05:30"}) {
    auto t = parseDateTime(text);
    ASSERT_TRUE(t.ok()) << t.error().message;
    EXPECT_EQ(formatDateTime(*t), text);
  }
}

TEST(DateTimeTest, JulianDayMatchesMeeusExamples) {
  // Meeus, Astronomical Algorithms, ch. 7: 1957-10-04.81 → 2436116.31; 333-01-27 12h (Julian) → 1842713.0;
  // 2000-01-01 12h → 2451545.0.
  EXPECT_NEAR(julianDay(DateTime{1957, 10, 4, 19, 26, 24.0, 0.0}), 2436116.31, 1e-9);
  EXPECT_NEAR(julianDay(DateTime{333, 1, 27, 12, 0, 0.0, 0.0}), 1842713.0, 1e-9);
  EXPECT_NEAR(julianDay(DateTime{2000, 1, 1, 12, 0, 0.0, 0.0}), 2451545.0, 1e-9);
  EXPECT_NEAR(julianDay(DateTime{-1000, 7, 12, 12, 0, 0.0, 0.0}), 1356001.0, 1e-9);
}

TEST(DateTimeTest, AddSecondsCarriesAcrossDaysMonthsAndYears) {
  const DateTime new_year_eve{2023, 12, 31, 23, 59, 30.0, 1.0};
  const DateTime next = addSeconds(new_year_eve, 45.0);
  EXPECT_EQ(formatDateTime(next), "2024-01-01T00:00:15+01:00");
  const DateTime back = addSeconds(next, -45.0);
  EXPECT_EQ(formatDateTime(back), "2023-12-31T23:59:30+01:00");
  EXPECT_EQ(formatDateTime(addSeconds(DateTime{2024, 2, 28, 12, 0, 0.0, 0.0}, 86400.0)),
            "2024-02-29T12:00:00Z");
  EXPECT_EQ(formatDateTime(addSeconds(DateTime{2023, 2, 28, 12, 0, 0.0, 0.0}, 86400.0)),
            "2023-03-01T12:00:00Z");
  const DateTime later = addSeconds(DateTime{2003, 10, 17, 12, 30, 30.0, -7.0}, 365.0 * 86400.0);
  EXPECT_EQ(formatDateTime(later), "2004-10-16T12:30:30-07:00");
  EXPECT_NEAR(julianDay(later) - julianDay(DateTime{2003, 10, 17, 12, 30, 30.0, -7.0}), 365.0, 1e-9);
}

// --------------------------------------------------------------------------------------- SunState
TEST(SunStateTest, DirectionConvention) {
  const glm::vec3 east = directionFromAngles(90.0, 0.0);
  EXPECT_NEAR(east.x, 1.0f, 1e-6f);
  EXPECT_NEAR(east.y, 0.0f, 1e-6f);
  EXPECT_NEAR(east.z, 0.0f, 1e-6f);
  const glm::vec3 south = directionFromAngles(180.0, 0.0);
  EXPECT_NEAR(south.x, 0.0f, 1e-6f);
  EXPECT_NEAR(south.z, 1.0f, 1e-6f);
  const glm::vec3 north = directionFromAngles(0.0, 0.0);
  EXPECT_NEAR(north.z, -1.0f, 1e-6f);
  const glm::vec3 up = directionFromAngles(123.0, 90.0);
  EXPECT_NEAR(up.y, 1.0f, 1e-6f);
  EXPECT_NEAR(up.x, 0.0f, 1e-6f);
  EXPECT_NEAR(up.z, 0.0f, 1e-6f);
  const glm::vec3 west_high = directionFromAngles(270.0, 30.0);
  EXPECT_NEAR(west_high.x, -std::cos(30.0 * kPi / 180.0), 1e-6);
  EXPECT_NEAR(west_high.y, 0.5f, 1e-6f);

  const SunState s = sunStateFromAngles(-90.0, 10.0, glm::vec3(0.5f));
  EXPECT_DOUBLE_EQ(s.azimuth_deg, 270.0);
  EXPECT_FLOAT_EQ(s.color.x, 0.5f);
  EXPECT_NEAR(s.direction.x, -std::cos(10.0 * kPi / 180.0), 1e-6);
}

// ------------------------------------------------------------------------------------- Thesis sun
constexpr double kHour_s = 3600.0;

TEST(ThesisSunTest, ColourExactAtTablePoints) {
  const ThesisSunParams params;
  for (int i = 0; i < 12; ++i) {
    const glm::vec3 c = thesisSunColor(i * 2.0 * kHour_s, params.colors);
    EXPECT_EQ(c, params.colors[std::size_t(i)]) << "entry " << i;
  }
}

TEST(ThesisSunTest, ColourInterpolatesLinearlyBetweenEntries) {
  std::array<glm::vec3, 12> colors{};
  for (int i = 0; i < 12; ++i) colors[std::size_t(i)] = glm::vec3(float(i), 10.0f * float(i), 0.0f);
  const glm::vec3 one_am = thesisSunColor(1.0 * kHour_s, colors);  // halfway between entries 0 and 1
  EXPECT_FLOAT_EQ(one_am.x, 0.5f);
  EXPECT_FLOAT_EQ(one_am.y, 5.0f);
  const glm::vec3 quarter = thesisSunColor(12.5 * kHour_s, colors);  // a quarter from 12:00 to 14:00
  EXPECT_FLOAT_EQ(quarter.x, 6.25f);

  const ThesisSunParams params;
  const glm::vec3 mix = thesisSunColor(1.0 * kHour_s, params.colors);
  const glm::vec3 expected = 0.5f * (params.colors[0] + params.colors[1]);
  EXPECT_FLOAT_EQ(mix.x, expected.x);
  EXPECT_FLOAT_EQ(mix.z, expected.z);
}

TEST(ThesisSunTest, ColourWrapsFromLastEntryToMidnight) {
  std::array<glm::vec3, 12> colors{};
  for (int i = 0; i < 12; ++i) colors[std::size_t(i)] = glm::vec3(float(i));
  // 23:00 is halfway from the 22:00 entry (11) back to the 00:00 entry (0).
  EXPECT_FLOAT_EQ(thesisSunColor(23.0 * kHour_s, colors).x, 5.5f);
  EXPECT_NEAR(thesisSunColor(24.0 * kHour_s - 1e-3, colors).x, 0.0f, 1e-5f);
  EXPECT_FLOAT_EQ(thesisSunColor(24.0 * kHour_s, colors).x, 0.0f);  // 24:00 is 00:00
  EXPECT_FLOAT_EQ(thesisSunColor(-1.0 * kHour_s, colors).x, 5.5f);  // −1 h is 23:00
}

// anglesFromDirection inverts directionFromAngles, azimuth in [0, 360).
TEST(SunStateTest, AnglesFromDirectionInvertsDirectionFromAngles) {
  for (double az = 0.0; az < 360.0; az += 7.5)
    for (double el : {-60.0, -5.0, 0.0, 12.0, 45.0, 89.0}) {
      const SunAngles a = anglesFromDirection(glm::dvec3(directionFromAngles(az, el)));
      EXPECT_NEAR(a.azimuth_deg, az, 1e-4) << az << ", " << el;
      EXPECT_NEAR(a.elevation_deg, el, 1e-4) << az << ", " << el;
    }
  const SunAngles nw = anglesFromDirection({-1.0, 0.0, -1.0});  // atan2 gives −45°: wrapped to 315°
  EXPECT_NEAR(nw.azimuth_deg, 315.0, 1e-9);
  EXPECT_NEAR(anglesFromDirection({0.0, 1.0, 0.0}).elevation_deg, 90.0, 1e-9);
}

TEST(ThesisSunTest, DirectionIsQuantisedToWholeMinutes) {
  const double noon = 12.0 * kHour_s;
  const SunState a = thesisSun(noon);
  const SunState b = thesisSun(noon + 30.0);
  const SunState c = thesisSun(noon + 60.0);
  EXPECT_EQ(a.direction, b.direction);
  EXPECT_NE(a.direction, c.direction);
  EXPECT_EQ(thesisSunMinute(noon + 59.999), 720);
  EXPECT_EQ(thesisSunMinute(noon + 60.0), 721);
  EXPECT_EQ(thesisSunMinute(24.0 * kHour_s - 0.5), 1439);
  EXPECT_EQ(thesisSunMinute(24.0 * kHour_s), 0);
  // The colour is not quantised: it moves within the minute.
  EXPECT_NE(a.color, b.color);
}

TEST(ThesisSunTest, CircleRisesEastCulminatesSouthSetsWest) {
  ThesisSunParams params;
  params.culmination_elevation_deg = 50.0;
  const SunState noon = thesisSun(12.0 * kHour_s, params);
  EXPECT_NEAR(noon.elevation_deg, 50.0, 1e-5);
  EXPECT_NEAR(noon.azimuth_deg, 180.0, 1e-5);
  const SunState sunrise = thesisSun(6.0 * kHour_s, params);
  EXPECT_NEAR(sunrise.elevation_deg, 0.0, 1e-5);
  EXPECT_NEAR(sunrise.azimuth_deg, 90.0, 1e-5);
  EXPECT_NEAR(sunrise.direction.x, 1.0f, 1e-6f);
  const SunState sunset = thesisSun(18.0 * kHour_s, params);
  EXPECT_NEAR(sunset.azimuth_deg, 270.0, 1e-5);
  EXPECT_NEAR(glm::length(sunset.direction), 1.0f, 1e-6f);
  const SunState midnight = thesisSun(0.0, params);
  EXPECT_LT(midnight.direction.y, 0.0f);  // below the horizon
  EXPECT_NEAR(midnight.elevation_deg, -50.0, 1e-5);
  EXPECT_NEAR(midnight.azimuth_deg, 0.0, 1e-5);
  // Morning sun is in the east half, afternoon sun in the west half.
  EXPECT_GT(thesisSun(9.0 * kHour_s, params).direction.x, 0.0f);
  EXPECT_LT(thesisSun(15.0 * kHour_s, params).direction.x, 0.0f);
  // 1440 distinct directions a day.
  int changes = 0;
  glm::vec3 last = thesisSun(0.0, params).direction;
  for (int s = 1; s < 86400; s += 1) {
    const glm::vec3 d = thesisSun(double(s), params).direction;
    if (d != last) ++changes;
    last = d;
  }
  EXPECT_EQ(changes, 1439);
}

}  // namespace
}  // namespace krajina

// ------------------------------------------------------------------------------------------------- Moon
namespace krajina {
namespace {

TEST(MoonTest, MeeusExample47a) {
  // 1992-04-12 0h TD = JDE 2448724.5.
  const MoonPosition moon = moonGeocentric(2448724.5);
  EXPECT_NEAR(moon.geometric_longitude_deg, 133.162655, 1e-6);
  EXPECT_NEAR(moon.latitude_deg, -3.229126, 1e-6);
  EXPECT_NEAR(moon.distance_km, 368409.7, 0.1);
  EXPECT_NEAR(moon.apparent_longitude_deg, 133.167265, 2e-5);  // + Δψ = 0.004610°
}

TEST(MoonTest, MeeusExample48aIlluminatedFraction) {
  const MoonPosition moon = moonGeocentric(2448724.5);
  EXPECT_NEAR(moon.illuminated_fraction, 0.6786, 0.0005);
  EXPECT_NEAR(moon.phase_angle_deg, 69.0756, 0.01);
}

TEST(MoonTest, FullMoonFacesTheSunAndNewMoonIsDark) {
  SpaInput in;
  in.latitude_deg = 50.08;  // Prague
  in.longitude_deg = 14.42;
  in.time = DateTime{2024, 1, 25, 18, 54, 0.0, 1.0};  // full moon 17:54 UTC
  auto full = moonPosition(in);
  auto sun = spaSunPosition(in);
  ASSERT_TRUE(full.ok() && sun.ok());
  EXPECT_GT(full->illuminated_fraction, 0.99);
  const double opposite = std::fmod(sun->azimuth_deg + 180.0, 360.0);
  EXPECT_NEAR(std::remainder(full->azimuth_deg - opposite, 360.0), 0.0, 15.0);
  EXPECT_GT(full->elevation_deg, 0.0);  // risen in the evening
  EXPECT_LT(sun->elevation_deg, 0.0);

  in.time = DateTime{2024, 1, 11, 12, 57, 0.0, 1.0};  // new moon 11:57 UTC
  auto new_moon = moonPosition(in);
  ASSERT_TRUE(new_moon.ok());
  EXPECT_LT(new_moon->illuminated_fraction, 0.01);

  in.latitude_deg = 100.0;
  EXPECT_FALSE(moonPosition(in).ok());
}

TEST(MoonTest, ParallaxLowersTheMoonByAboutOneDegreeNearTheHorizon) {
  SpaInput in;
  in.latitude_deg = 0.0;
  in.longitude_deg = 0.0;
  in.time = DateTime{1992, 4, 12, 0, 0, 0.0, 0.0};
  auto topo = moonPosition(in);
  ASSERT_TRUE(topo.ok());
  // The horizontal parallax is asin(6378.14 km / Δ); the elevation must sit between the geocentric one
  // minus that parallax and the geocentric one, so a wrong sign would show. Compute the geocentric elevation
  // with zero parallax: an observer at the centre of the Earth is elevation −6378140 m.
  SpaInput centre = in;
  centre.elevation_m = -6378140.0;
  auto geo = moonPosition(centre);
  ASSERT_TRUE(geo.ok());
  const double parallax_deg = std::asin(6378.14 / topo->distance_km) * 180.0 / kPi;
  EXPECT_NEAR(parallax_deg, 0.991990, 1e-5);  // Meeus 47.a: π = 0.991990°
  const double drop = geo->elevation_deg - topo->elevation_deg;
  EXPECT_GT(drop, 0.0);
  EXPECT_LT(drop, parallax_deg + 1e-9);
  EXPECT_NEAR(drop, parallax_deg * std::cos(geo->elevation_deg * kPi / 180.0), 0.02);
}

}  // namespace
}  // namespace krajina
