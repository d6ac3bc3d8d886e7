// Sun (and moon) models for the day cycle (SPEC.md §3).
//
// Two suns, one common output:
//  - the real sun: the NREL Solar Position Algorithm, I. Reda & A. Andreas, "Solar Position Algorithm for
//    Solar Radiation Applications", NREL/TP-560-34302 (2004, rev. 2008), ±0.0003° over years −2000…6000,
//    with its §A.1 equation of time and §A.2 sunrise / transit / sunset;
//  - the thesis's sun: a fixed circle, the position quantised to whole simulated minutes (1440 a day),
//    the colour interpolated linearly between 12 colours, one every 2 hours;
//  - optionally the moon: J. Meeus, "Astronomical Algorithms", 2nd ed. (1998), ch. 47 (position) and
//    ch. 48 (illuminated fraction).
// Every model ends in a SunState, which is all the renderer reads.
//
// Sections: [DateTime] [SunState] [SPA] [Thesis sun] [Moon]
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include <glm/vec3.hpp>

#include "krajina/core/result.h"

namespace krajina {

// ---------------------------------------------------------------------------------------------------------
// [DateTime] A civil (wall-clock) date and time with its offset from UTC.
// ---------------------------------------------------------------------------------------------------------
struct DateTime {
  int year = 2000;
  int month = 1;  // 1..12
  int day = 1;    // 1..days in the month
  int hour = 0;   // 0..23
  int minute = 0;
  double second = 0.0;        // [0, 60)
  double utc_offset_h = 0.0;  // local = UTC + offset: Prague in summer +2, Denver −7 (SPA's "time zone")
};

// Checks the fields' ranges (Gregorian month lengths and leap years; |offset| <= 18 h). The error names the
// field and its value.
Status validateDateTime(const DateTime& time);

// ISO 8601 / RFC 3339 date-times: "2003-10-17T12:30:30-07:00", "2003-10-17T19:30:30Z",
// "2003-10-17 12:30" (seconds optional, fractional seconds allowed, 'T' or one space between date and time),
// "2003-10-17" (midnight). Offsets: "Z", "±hh:mm", "±hhmm", "±hh". A string without an offset takes
// zone_if_missing_h; without that too it is an error. Errors name the text, the column (1-based) and what
// was wrong ("month 13 outside 1..12").
Result<DateTime> parseDateTime(std::string_view text, std::optional<double> zone_if_missing_h = std::nullopt);

// "2003-10-17T12:30:30-07:00" (fractional seconds printed to milliseconds when present). Precondition: the
// time is valid.
std::string formatDateTime(const DateTime& time);

// Julian day (report eq. 4; Gregorian calendar from 1582-10-15, Julian before) of the instant `time` in UT,
// where UT = local − offset + ΔUT1.
double julianDay(const DateTime& time, double delta_ut1_s = 0.0);

// The same wall clock moved by `seconds` (may be negative), keeping the offset; carries into minutes, hours,
// days, months and years. Proleptic Gregorian calendar. Precondition: time is valid.
DateTime addSeconds(const DateTime& time, double seconds);

// ---------------------------------------------------------------------------------------------------------
// [SunState] What the renderer reads.
// World axes (as everywhere in krajina, see heightfield.h): x east, y up, z south; so north is −z.
// ---------------------------------------------------------------------------------------------------------
struct SunState {
  glm::vec3 direction{0.0f, 1.0f, 0.0f};  // unit vector from the ground towards the sun
  glm::vec3 color{1.0f, 1.0f, 1.0f};      // linear RGB, relative (1 = full daylight sun)
  double elevation_deg = 90.0;            // above the horizon; negative below it
  double azimuth_deg = 0.0;               // from north, eastward, [0, 360)
};

// Unit vector for an azimuth (from north, eastward) and elevation: azimuth 90°, elevation 0° → +x (east);
// azimuth 180° → +z (south); elevation 90° → +y.
glm::vec3 directionFromAngles(double azimuth_deg, double elevation_deg);
// The inverse for a unit direction: azimuth in [0, 360) (0 straight up or down), elevation in [−90, 90].
struct SunAngles {
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
};
SunAngles anglesFromDirection(const glm::dvec3& direction);
SunState sunStateFromAngles(double azimuth_deg, double elevation_deg, glm::vec3 color = glm::vec3(1.0f));

// ---------------------------------------------------------------------------------------------------------
// [SPA] NREL Solar Position Algorithm.
// ---------------------------------------------------------------------------------------------------------
struct SpaInput {
  DateTime time;                   // civil time with its offset (the report's time zone)
  double delta_t_s = 69.0;         // ΔT = TT − UT; about 69 s in the 2020s (the report's example uses 67)
  double delta_ut1_s = 0.0;        // ΔUT1 = UT1 − UTC, |ΔUT1| < 1 s
  double latitude_deg = 0.0;       // north positive, −90..90
  double longitude_deg = 0.0;      // east positive, −180..180
  double elevation_m = 0.0;        // observer above sea level
  double pressure_mbar = 1013.25;  // annual mean local pressure (refraction)
  double temperature_c = 15.0;     // annual mean local temperature (refraction)
  double refraction_deg = 0.5667;  // atmospheric refraction at sunrise and sunset
  double slope_deg = 0.0;          // surface slope from the horizontal (incidence angle only)
  double surface_azimuth_rotation_deg = 0.0;  // γ: from south, west positive, east negative (incidence)
};

// Position and the report's intermediate values (named by its symbols; useful for checks and debugging).
struct SpaPosition {
  double julian_day = 0.0;                       // JD, UT
  double julian_ephemeris_day = 0.0;             // JDE, TT
  double heliocentric_longitude_deg = 0.0;       // L, [0, 360)
  double heliocentric_latitude_deg = 0.0;        // B
  double earth_radius_au = 0.0;                  // R
  double nutation_longitude_deg = 0.0;           // Δψ
  double nutation_obliquity_deg = 0.0;           // Δε
  double true_obliquity_deg = 0.0;               // ε
  double apparent_longitude_deg = 0.0;           // λ (apparent geocentric sun longitude)
  double sidereal_time_deg = 0.0;                // ν (apparent, Greenwich)
  double right_ascension_deg = 0.0;              // α (geocentric)
  double declination_deg = 0.0;                  // δ (geocentric)
  double hour_angle_deg = 0.0;                   // H (observer local, geocentric), [0, 360)
  double topocentric_right_ascension_deg = 0.0;  // α'
  double topocentric_declination_deg = 0.0;      // δ'
  double topocentric_hour_angle_deg = 0.0;       // H'
  double elevation_deg = 0.0;                    // e, topocentric, refraction corrected
  double zenith_deg = 0.0;                       // θ = 90° − e
  double azimuth_deg = 0.0;                      // Φ, from north, eastward, [0, 360)
  double incidence_deg = 0.0;         // I, on the surface given by slope and surface azimuth rotation
  double equation_of_time_min = 0.0;  // E (report §A.1): apparent minus mean solar time
};

enum class DayKind { Normal, PolarDay, PolarNight };

// Report §A.2, for the local calendar date of the input. Times are local hours (0..24) on the input's
// clock (its offset). Under polar day or polar night there is no sunrise or sunset: those are nullopt and
// only the transit is given.
struct SunTimes {
  DayKind kind = DayKind::Normal;
  std::optional<double> sunrise_h;
  double transit_h = 12.0;  // solar noon
  std::optional<double> sunset_h;
};

// Errors for inputs outside the report's ranges (year −2000..6000, latitude, longitude, pressure, ...).
// One evaluation costs a few microseconds (core/bench/sun_bench.cpp), cheap enough for every frame.
Result<SpaPosition> spaSunPosition(const SpaInput& input);
// Four sun evaluations; call once per simulated day, not per frame.
Result<SunTimes> spaSunTimes(const SpaInput& input);

// Geometric heliocentric → apparent geocentric sun at a Julian ephemeris day (report §3.2–3.7): used by
// the moon's illuminated fraction.
struct SunEcliptic {
  double apparent_longitude_deg = 0.0;  // λ
  double latitude_deg = 0.0;            // β
  double distance_au = 0.0;             // R
  double nutation_longitude_deg = 0.0;  // Δψ
  double true_obliquity_deg = 0.0;      // ε
};
SunEcliptic sunEcliptic(double julian_ephemeris_day);

// The real sun as the renderer sees it. The colour is the sun outside the atmosphere (white); the sky model
// applies the atmosphere's transmittance.
SunState sunStateFromSpa(const SpaPosition& position, glm::vec3 color = glm::vec3(1.0f));

// ---------------------------------------------------------------------------------------------------------
// [Thesis sun] A fixed circle and 12 colours (thesis §3.2, "Denní cyklus").
// ---------------------------------------------------------------------------------------------------------
// The circle passes through east at 06:00, culminates in the south at culmination_elevation_deg at 12:00,
// sets in the west at 18:00 and is lowest (in the north, at −culmination) at midnight: the path of the sun
// at an equinox seen from latitude 90° − culmination. It ignores the seasons, as the thesis does.
struct ThesisSunParams {
  double culmination_elevation_deg = 60.0;  // (0, 90]
  // Colours at 00:00, 02:00, …, 22:00, linear RGB, relative. The thesis chose its 12 colours "by estimate"
  // and does not list them; these values are krajina's choice (night blue, dawn orange, day white-yellow).
  std::array<glm::vec3, 12> colors = kDefaultColors;

  static constexpr std::array<glm::vec3, 12> kDefaultColors = {{
      {0.05f, 0.07f, 0.15f},  // 00:00 night blue
      {0.05f, 0.07f, 0.15f},  // 02:00
      {0.10f, 0.10f, 0.22f},  // 04:00 first light
      {1.00f, 0.45f, 0.20f},  // 06:00 sunrise orange
      {1.00f, 0.80f, 0.60f},  // 08:00
      {1.00f, 0.95f, 0.85f},  // 10:00
      {1.00f, 0.98f, 0.92f},  // 12:00 white-yellow
      {1.00f, 0.95f, 0.85f},  // 14:00
      {1.00f, 0.85f, 0.65f},  // 16:00
      {1.00f, 0.40f, 0.15f},  // 18:00 sunset orange-red
      {0.20f, 0.12f, 0.25f},  // 20:00 dusk violet
      {0.06f, 0.07f, 0.16f},  // 22:00
  }};
};

// Time of day in seconds since local midnight (any value; wrapped to [0, 86400)).
// The direction uses the whole minute (floor), so it takes one of 1440 values; the colour is interpolated
// at the exact time (the thesis quantises only the position), wrapping from 22:00 through 24:00 to 00:00.
SunState thesisSun(double time_of_day_s, const ThesisSunParams& params = {});
glm::vec3 thesisSunColor(double time_of_day_s, const std::array<glm::vec3, 12>& colors);
// The minute 0..1439 the thesis's sun uses for the direction.
int thesisSunMinute(double time_of_day_s);

// ---------------------------------------------------------------------------------------------------------
// [Moon] Meeus ch. 47 (position, ~10" in longitude) and ch. 48 (illuminated fraction).
// ---------------------------------------------------------------------------------------------------------
struct MoonPosition {
  double geometric_longitude_deg = 0.0;  // λ, mean equinox of date, without nutation, [0, 360)
  double apparent_longitude_deg = 0.0;   // λ + Δψ
  double latitude_deg = 0.0;             // β
  double distance_km = 0.0;              // Δ, centre of the Earth to centre of the Moon
  double illuminated_fraction = 0.0;     // k, 0 new .. 1 full
  double phase_angle_deg = 0.0;          // i
  // Topocentric, for the observer (parallax included, no refraction); only from moonPosition(SpaInput).
  double elevation_deg = 0.0;
  double azimuth_deg = 0.0;  // from north, eastward, [0, 360)
};

// Geocentric position at a Julian ephemeris day (TT); elevation and azimuth stay zero.
MoonPosition moonGeocentric(double julian_ephemeris_day);
// For an observer (the same input as the sun; pressure, temperature, slope are ignored).
Result<MoonPosition> moonPosition(const SpaInput& input);

}  // namespace krajina
