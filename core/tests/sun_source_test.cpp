// SunSource: each model against the function it stands for (SPA against the NREL report's worked example,
// NREL/TP-560-34302 Table A5.1), the day cycle's clock, and the fields refused by name.
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "krajina/core/sun_source.h"

namespace krajina {
namespace {

// The report's example: Golden, Colorado, 2003-10-17 12:30:30 at UTC −7.
SunSource reportExample() {
  SunSource s;
  s.model = SunModel::Spa;
  s.time = DateTime{2003, 10, 17, 12, 30, 30.0, -7.0};
  s.latitude_deg = 39.742476;
  s.longitude_deg = -105.1786;
  s.altitude_m = 1830.14;
  s.delta_t_s = 67.0;
  s.pressure_mbar = 820.0;
  s.temperature_c = 11.0;
  return s;
}

std::string refusal(const SunSource& s) {
  const Status st = validateSunSource(s);
  EXPECT_FALSE(st.ok());
  const auto evaluated = evaluateSun(s);
  EXPECT_FALSE(evaluated.ok()) << "evaluateSun accepted what validateSunSource refused";
  return st.ok() ? std::string() : st.error().message;
}

TEST(SunSourceTest, NamesRoundTrip) {
  ASSERT_EQ(sunModelNames().size(), 3u);
  for (SunModel m : {SunModel::Manual, SunModel::Thesis, SunModel::Spa})
    EXPECT_EQ(parseSunModel(sunModelName(m)), m);
  EXPECT_EQ(sunModelName(SunModel::Spa), "spa");
  EXPECT_EQ(parseSunModel("SPA"), std::nullopt);
  EXPECT_EQ(parseSunModel(""), std::nullopt);
}

TEST(SunSourceTest, EqualityComparesEveryField) {
  EXPECT_EQ(reportExample(), reportExample());
  SunSource a = reportExample();
  a.time.second = 30.5;
  EXPECT_NE(a, reportExample());
  a = reportExample();
  a.thesis.colors[11].z = 0.0f;
  EXPECT_NE(a, reportExample());
  a = reportExample();
  a.temperature_c = 12.0;
  EXPECT_NE(a, reportExample());
}

TEST(SunSourceTest, SpaMatchesTheReportsWorkedExample) {
  const auto sun = evaluateSun(reportExample());
  ASSERT_TRUE(sun.ok()) << sun.error().message;
  // The report prints the zenith 50.11162° and the azimuth 194.34024° (Table A5.1); 1e-5° is its last digit.
  EXPECT_NEAR(90.0 - sun->elevation_deg, 50.11162, 1e-5);
  EXPECT_NEAR(sun->azimuth_deg, 194.34024, 1e-5);
  const glm::vec3 expected = directionFromAngles(194.34024, 90.0 - 50.11162);
  EXPECT_GT(glm::dot(sun->direction, expected), 1.0f - 1e-6f);
  EXPECT_EQ(sun->color, glm::vec3(1.0f));
}

TEST(SunSourceTest, SpaReadsPressureAndTemperature) {
  // Refraction depends on them: at sea-level pressure the sun stands measurably higher than at 820 mbar.
  SunSource s = reportExample();
  s.pressure_mbar = 1013.25;
  const auto sea_level = evaluateSun(s);
  const auto example = evaluateSun(reportExample());
  ASSERT_TRUE(sea_level.ok() && example.ok());
  EXPECT_GT(sea_level->elevation_deg - example->elevation_deg, 1e-4);
}

TEST(SunSourceTest, ThesisEqualsThesisSunAtTheSameTime) {
  SunSource s;
  s.model = SunModel::Thesis;
  s.thesis.culmination_elevation_deg = 45.0;
  for (const double hours : {0.0, 5.5, 6.0, 10.25, 12.0, 17.999, 23.75}) {
    s = atTimeOfDay(s, hours);
    const auto sun = evaluateSun(s);
    ASSERT_TRUE(sun.ok()) << sun.error().message;
    const SunState want = thesisSun(hours * 3600.0, s.thesis);
    EXPECT_EQ(sun->direction, want.direction) << hours;
    EXPECT_EQ(sun->color, want.color) << hours;
    EXPECT_DOUBLE_EQ(sun->azimuth_deg, want.azimuth_deg) << hours;
  }
  // The date and the observer do not move the thesis's sun; the clock does.
  SunSource other = s;
  other.time.year = 1999;
  other.latitude_deg = -60.0;
  EXPECT_EQ(evaluateSun(other)->direction, evaluateSun(s)->direction);
  EXPECT_NE(evaluateSun(atTimeOfDay(s, 9.0))->direction, evaluateSun(atTimeOfDay(s, 15.0))->direction);
}

TEST(SunSourceTest, ManualIsTheGivenAngles) {
  SunSource s;
  s.azimuth_deg = -90.0;  // west
  s.elevation_deg = 12.5;
  s.time.month = 13;  // not read by the manual model
  const auto sun = evaluateSun(s);
  ASSERT_TRUE(sun.ok()) << sun.error().message;
  EXPECT_DOUBLE_EQ(sun->azimuth_deg, 270.0);
  EXPECT_DOUBLE_EQ(sun->elevation_deg, 12.5);
  EXPECT_EQ(sun->direction, directionFromAngles(-90.0, 12.5));
  EXPECT_LT(sun->direction.x, -0.9f);
}

TEST(SunSourceTest, AtTimeOfDayWrapsAndKeepsTheDate) {
  SunSource s;
  s.model = SunModel::Spa;
  const SunSource late = atTimeOfDay(s, 25.5);  // wraps to 01:30 of the same date
  EXPECT_EQ(late.time.year, 2026);
  EXPECT_EQ(late.time.month, 6);
  EXPECT_EQ(late.time.day, 21);
  EXPECT_EQ(late.time.hour, 1);
  EXPECT_EQ(late.time.minute, 30);
  EXPECT_NEAR(late.time.second, 0.0, 1e-9);
  EXPECT_EQ(late.time.utc_offset_h, 2.0);
  EXPECT_NEAR(timeOfDayHours(late), 1.5, 1e-12);
  EXPECT_NEAR(timeOfDayHours(atTimeOfDay(s, -0.25)), 23.75, 1e-12);
  EXPECT_NEAR(timeOfDayHours(atTimeOfDay(s, 48.0)), 0.0, 1e-12);
  EXPECT_NEAR(timeOfDayHours(atTimeOfDay(s, 13.0 + 59.0 / 60.0 + 59.5 / 3600.0)),
              13.0 + 59.0 / 60.0 + 59.5 / 3600.0, 1e-9);
  // Just below midnight stays a valid time (no second 60, no hour 24).
  const SunSource edge = atTimeOfDay(s, std::nextafter(24.0, 0.0));
  EXPECT_TRUE(validateDateTime(edge.time).ok());
  EXPECT_TRUE(evaluateSun(edge).ok());
  EXPECT_LT(timeOfDayHours(edge), 24.0);
  // Manual sources do not move.
  SunSource manual;
  EXPECT_EQ(timeOfDayHours(atTimeOfDay(manual, 3.0)), timeOfDayHours(manual));
  EXPECT_EQ(atTimeOfDay(manual, 3.0).time.hour, manual.time.hour);
}

TEST(SunSourceTest, BadFieldsAreRefusedByName) {
  SunSource manual;
  manual.elevation_deg = 91.0;
  EXPECT_EQ(refusal(manual).rfind("elevation_deg 91 ", 0), 0u) << refusal(manual);
  manual = {};
  manual.azimuth_deg = std::nan("");
  EXPECT_EQ(refusal(manual).rfind("azimuth_deg nan", 0), 0u) << refusal(manual);

  SunSource spa = reportExample();
  spa.latitude_deg = 100.0;
  EXPECT_EQ(refusal(spa), "latitude_deg 100 outside -90..90");
  // Each bad field of the SPA model, and the start of the message that must name it with its value.
  const std::vector<std::pair<std::function<void(SunSource&)>, std::string>> bad_spa = {
      {[](SunSource& x) { x.longitude_deg = -181.0; }, "longitude_deg -181 "},
      {[](SunSource& x) { x.altitude_m = 9001.0; }, "altitude_m 9001 "},
      {[](SunSource& x) { x.pressure_mbar = -1.0; }, "pressure_mbar -1 "},
      {[](SunSource& x) { x.temperature_c = -300.0; }, "temperature_c -300 "},
      {[](SunSource& x) { x.delta_t_s = 1e5; }, "delta_t_s 100000 "},
      {[](SunSource& x) { x.time.month = 13; }, "time: date-time: month 13 "},
      {[](SunSource& x) { x.time.year = 7000; }, "time.year 7000 "},
  };
  for (const auto& [spoil, start] : bad_spa) {
    spa = reportExample();
    spoil(spa);
    EXPECT_EQ(refusal(spa).rfind(start, 0), 0u) << refusal(spa) << " does not start with " << start;
  }

  SunSource thesis;
  thesis.model = SunModel::Thesis;
  thesis.time.year = 7000;  // the thesis reads the clock alone: SPA's years do not limit it
  EXPECT_TRUE(validateSunSource(thesis).ok());
  thesis.time.hour = 24;
  EXPECT_NE(refusal(thesis).find("hour 24"), std::string::npos) << refusal(thesis);
  thesis = {};
  thesis.model = SunModel::Thesis;
  thesis.thesis.culmination_elevation_deg = 0.0;
  EXPECT_EQ(refusal(thesis).rfind("thesis.culmination_elevation_deg 0 ", 0), 0u) << refusal(thesis);
  thesis.thesis.culmination_elevation_deg = 60.0;
  thesis.thesis.colors[3].y = -1.0f;
  EXPECT_EQ(refusal(thesis).rfind("thesis.colors[3][1] -1 ", 0), 0u) << refusal(thesis);

  // Fields a model does not read do not refuse it.
  SunSource off_model;
  off_model.latitude_deg = 500.0;
  EXPECT_TRUE(validateSunSource(off_model).ok());
}

}  // namespace
}  // namespace krajina
