// One description of the sun for every command (sun_source.h): validation of the fields each model reads,
// and the evaluation through sun.h's models — NREL SPA (Reda & Andreas, NREL/TP-560-34302) for the real
// sun, the thesis's fixed circle (thesis §3.2) and a direction given by hand.
#include "krajina/core/sun_source.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

namespace krajina {
namespace {

constexpr std::array<std::string_view, 3> kSunModelNames{"manual", "thesis", "spa"};

constexpr double kSecondsPerDay = 86400.0;

// "latitude_deg 100 outside -90..90": the field by its name in SunSource, then the value.
Error outside(std::string_view field, double value, std::string_view range) {
  return Error{fmt::format("{} {} outside {}", field, value, range)};
}

Status validateTime(const DateTime& time, bool spa) {
  if (auto st = validateDateTime(time); !st) return Error{"time: " + st.error().message};
  // SPA's own range (its periodic terms are fitted for these years); the thesis reads the clock alone.
  if (spa && (time.year < -2000 || time.year > 6000)) return outside("time.year", time.year, "-2000..6000");
  return Ok{};
}

Status validateThesis(const ThesisSunParams& thesis) {
  const double culmination = thesis.culmination_elevation_deg;
  if (!(culmination > 0.0 && culmination <= 90.0))
    return outside("thesis.culmination_elevation_deg", culmination, "(0, 90]");
  for (std::size_t k = 0; k < thesis.colors.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      const float v = thesis.colors[k][c];
      if (!(std::isfinite(v) && v >= 0.0f))
        return outside(fmt::format("thesis.colors[{}][{}]", k, c), double(v), "[0, finite)");
    }
  }
  return Ok{};
}

Status validateObserver(const SunSource& s) {
  if (!(std::abs(s.latitude_deg) <= 90.0)) return outside("latitude_deg", s.latitude_deg, "-90..90");
  if (!(std::abs(s.longitude_deg) <= 180.0)) return outside("longitude_deg", s.longitude_deg, "-180..180");
  if (!(s.altitude_m >= -1000.0 && s.altitude_m <= 9000.0))
    return outside("altitude_m", s.altitude_m, "-1000..9000");
  if (!(std::abs(s.delta_t_s) <= 8000.0)) return outside("delta_t_s", s.delta_t_s, "-8000..8000");
  if (!(s.pressure_mbar >= 0.0 && s.pressure_mbar <= 5000.0))
    return outside("pressure_mbar", s.pressure_mbar, "0..5000");
  if (!(s.temperature_c > -273.0 && s.temperature_c <= 6000.0))
    return outside("temperature_c", s.temperature_c, "(-273, 6000]");
  return Ok{};
}

SpaInput spaInput(const SunSource& s) {
  SpaInput in;
  in.time = s.time;
  in.delta_t_s = s.delta_t_s;
  in.latitude_deg = s.latitude_deg;
  in.longitude_deg = s.longitude_deg;
  in.elevation_m = s.altitude_m;
  in.pressure_mbar = s.pressure_mbar;
  in.temperature_c = s.temperature_c;
  return in;
}

}  // namespace

bool operator==(const DateTime& a, const DateTime& b) {
  return a.year == b.year && a.month == b.month && a.day == b.day && a.hour == b.hour &&
         a.minute == b.minute && a.second == b.second && a.utc_offset_h == b.utc_offset_h;
}

bool operator==(const ThesisSunParams& a, const ThesisSunParams& b) {
  return a.culmination_elevation_deg == b.culmination_elevation_deg && a.colors == b.colors;
}

std::span<const std::string_view> sunModelNames() {
  return kSunModelNames;
}

std::string_view sunModelName(SunModel model) {
  return kSunModelNames[std::size_t(model)];
}

std::optional<SunModel> parseSunModel(std::string_view name) {
  for (std::size_t k = 0; k < kSunModelNames.size(); ++k)
    if (kSunModelNames[k] == name) return SunModel(k);
  return std::nullopt;
}

Status validateSunSource(const SunSource& s) {
  switch (s.model) {
    case SunModel::Manual:
      if (!std::isfinite(s.azimuth_deg)) return outside("azimuth_deg", s.azimuth_deg, "the finite numbers");
      if (!(std::abs(s.elevation_deg) <= 90.0)) return outside("elevation_deg", s.elevation_deg, "-90..90");
      return Ok{};
    case SunModel::Thesis:
      if (auto st = validateTime(s.time, false); !st) return st;
      return validateThesis(s.thesis);
    case SunModel::Spa:
      if (auto st = validateTime(s.time, true); !st) return st;
      return validateObserver(s);
  }
  return Error{fmt::format("model {} is not a SunModel", int(s.model))};
}

Result<SunState> evaluateSun(const SunSource& s) {
  if (auto st = validateSunSource(s); !st) return st.error();
  switch (s.model) {
    case SunModel::Manual:
      return sunStateFromAngles(s.azimuth_deg, s.elevation_deg);
    case SunModel::Thesis:
      return thesisSun(timeOfDayHours(s) * 3600.0, s.thesis);
    case SunModel::Spa: {
      auto position = spaSunPosition(spaInput(s));
      if (!position) return position.error();
      return sunStateFromSpa(*position);
    }
  }
  return Error{"unreachable"};  // validateSunSource refused any other model
}

SunSource atTimeOfDay(const SunSource& source, double hours) {
  if (source.model == SunModel::Manual) return source;
  double seconds = std::fmod(hours * 3600.0, kSecondsPerDay);
  if (seconds < 0.0) seconds += kSecondsPerDay;
  if (!(seconds < kSecondsPerDay)) seconds = 0.0;  // a tiny negative value rounded up to a whole day, or NaN
  SunSource out = source;
  out.time.hour = int(seconds / 3600.0);
  const double in_hour = seconds - 3600.0 * out.time.hour;
  out.time.minute = std::min(int(in_hour / 60.0), 59);
  // Rounding can leave the remainder a hair outside [0, 60); validateDateTime would refuse it.
  out.time.second = std::clamp(in_hour - 60.0 * out.time.minute, 0.0, std::nextafter(60.0, 0.0));
  return out;
}

double timeOfDayHours(const SunSource& source) {
  const DateTime& t = source.time;
  return double(t.hour) + double(t.minute) / 60.0 + t.second / 3600.0;
}

}  // namespace krajina
