// Where the sun is: one description of the sun that every command shares (render, view, bake, bench flight,
// the settings file's [sun] table), evaluated into the SunState the renderer reads (sun.h).
//
// Three models:
//  - manual: azimuth and elevation as given;
//  - thesis: the thesis's fixed circle and 12 colours (sun.h thesisSun), at the source's time of day;
//  - spa: the real sun by NREL SPA (sun.h spaSunPosition) for the source's date, time and UTC offset at its
//    latitude, longitude and altitude.
// The viewer's day cycle moves the source's clock (atTimeOfDay) and evaluates it each frame.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "krajina/core/result.h"
#include "krajina/core/sun.h"

namespace krajina {

enum class SunModel { Manual, Thesis, Spa };

// "manual", "thesis", "spa", in SunModel's order.
std::span<const std::string_view> sunModelNames();
std::string_view sunModelName(SunModel model);
std::optional<SunModel> parseSunModel(std::string_view name);

// sun.h gives DateTime and ThesisSunParams no ==; SunSource's defaulted == below needs one for each (member
// by member, exact). Move them into sun.h as defaulted members if it ever wants them itself.
bool operator==(const DateTime& a, const DateTime& b);
bool operator==(const ThesisSunParams& a, const ThesisSunParams& b);

struct SunSource {
  SunModel model = SunModel::Manual;
  // Manual.
  double azimuth_deg = 135.0;   // from north, eastward; any finite value
  double elevation_deg = 35.0;  // -90..90
  // Thesis and SPA: the local wall-clock time with its UTC offset. The thesis model reads only its time of
  // day. Default: midsummer 2026, 10:00 Central European Summer Time.
  DateTime time{2026, 6, 21, 10, 0, 0.0, 2.0};
  // SPA: the observer. Default: Brno (the thesis's city).
  double latitude_deg = 49.2;      // north positive, -90..90
  double longitude_deg = 16.6;     // east positive, -180..180
  double altitude_m = 0.0;         // above sea level, -1000..9000 (SPA's elevation)
  double delta_t_s = 69.0;         // TT - UT, -8000..8000
  double pressure_mbar = 1013.25;  // annual mean local pressure (SPA's refraction), 0..5000
  double temperature_c = 15.0;     // annual mean local temperature (SPA's refraction), (-273, 6000]
  ThesisSunParams thesis;          // the thesis circle's culmination and colours
  bool operator==(const SunSource&) const = default;
};

// Checks every field the model reads (manual: the angles; thesis: the time and `thesis`; spa: the time, its
// year in SPA's -2000..6000, and the observer). The error starts with the field's name in SunSource, then its
// value: "latitude_deg 100 outside -90..90", "time: date-time: month 13 outside 1..12",
// "thesis.culmination_elevation_deg 0 outside (0, 90]" ("--lat"-free wording: the callers prefix the option
// or key).
Status validateSunSource(const SunSource& source);

// The sun the source describes. Errors: what validateSunSource refuses, or SPA refusing its input.
Result<SunState> evaluateSun(const SunSource& source);

// The same source with its clock at `hours` since local midnight of its date (wrapped to [0, 24)); for the
// day cycle. Manual sources are returned unchanged.
SunSource atTimeOfDay(const SunSource& source, double hours);

// The source's time of day in hours, [0, 24).
double timeOfDayHours(const SunSource& source);

}  // namespace krajina
