// `krajina sun`: the sun's position (NREL SPA) for a time and place, plus sunrise, solar noon and sunset, and
// the moon's position and phase (Meeus ch. 47–48).
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app.h"
#include "krajina/core/sun.h"

namespace krajina::app {
namespace {

struct SunOptions {
  std::string time;
  double latitude_deg = 0, longitude_deg = 0;
  double elevation_m = 0, pressure_mbar = 1013.25, temperature_c = 15, delta_t_s = 69;
  bool json = false;
};

// Local hours -> "hh:mm:ss".
std::string clock(const std::optional<double>& hours) {
  if (!hours) return "none";
  const long total = std::lround(*hours * 3600.0);
  return fmt::format("{:02}:{:02}:{:02}", total / 3600 % 24, total / 60 % 60, total % 60);
}

void runSun(const SunOptions& o) {
  SpaInput in;
  in.time = orUsageError(parseDateTime(o.time));
  in.latitude_deg = o.latitude_deg;
  in.longitude_deg = o.longitude_deg;
  in.elevation_m = o.elevation_m;
  in.pressure_mbar = o.pressure_mbar;
  in.temperature_c = o.temperature_c;
  in.delta_t_s = o.delta_t_s;
  const SpaPosition pos = orUsageError(spaSunPosition(in));
  const SunTimes times = orUsageError(spaSunTimes(in));
  const MoonPosition moon = orUsageError(moonPosition(in));
  const char* kind = times.kind == DayKind::PolarDay     ? "polar day"
                     : times.kind == DayKind::PolarNight ? "polar night"
                                                         : "normal";
  if (o.json) {
    nlohmann::json j = {
        {"time", formatDateTime(in.time)},
        {"latitude_deg", in.latitude_deg},
        {"longitude_deg", in.longitude_deg},
        {"zenith_deg", pos.zenith_deg},
        {"azimuth_deg", pos.azimuth_deg},
        {"elevation_deg", pos.elevation_deg},
        {"declination_deg", pos.declination_deg},
        {"equation_of_time_min", pos.equation_of_time_min},
        {"day", kind},
        {"solar_noon", clock(times.transit_h)},
        {"sunrise", times.sunrise_h ? nlohmann::json(clock(times.sunrise_h)) : nlohmann::json()},
        {"sunset", times.sunset_h ? nlohmann::json(clock(times.sunset_h)) : nlohmann::json()},
        {"moon",
         {{"azimuth_deg", moon.azimuth_deg},
          {"elevation_deg", moon.elevation_deg},
          {"distance_km", moon.distance_km},
          {"illuminated_fraction", moon.illuminated_fraction},
          {"phase_angle_deg", moon.phase_angle_deg}}}};
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("time:        {}\n", formatDateTime(in.time));
  fmt::print("place:       {:.6f}° N, {:.6f}° E, {} m\n", in.latitude_deg, in.longitude_deg, in.elevation_m);
  fmt::print("zenith:      {:.6f}°\n", pos.zenith_deg);
  fmt::print("azimuth:     {:.6f}° (from north, eastward)\n", pos.azimuth_deg);
  fmt::print("elevation:   {:.6f}°\n", pos.elevation_deg);
  fmt::print("sunrise:     {}\n", clock(times.sunrise_h));
  fmt::print("solar noon:  {}\n", clock(times.transit_h));
  fmt::print("sunset:      {}{}\n", clock(times.sunset_h),
             times.kind == DayKind::Normal ? "" : fmt::format(" ({})", kind));
  fmt::print("moon:        azimuth {:.4f}°, elevation {:.4f}° (topocentric, no refraction), {:.0f} km\n",
             moon.azimuth_deg, moon.elevation_deg, moon.distance_km);
  fmt::print("moon phase:  {:.1f} % lit (phase angle {:.2f}°)\n", 100.0 * moon.illuminated_fraction,
             moon.phase_angle_deg);
}

}  // namespace

void registerSun(CLI::App& root, AppContext& /*app*/) {
  auto opt = std::make_shared<SunOptions>();
  CLI::App* cmd = root.add_subcommand(
      "sun", "Sun position (NREL SPA), sunrise, solar noon and sunset; moon position and phase");
  cmd->add_option("--time", opt->time, "ISO 8601 time with offset, e.g. 2003-10-17T12:30:30-07:00")
      ->required();
  cmd->add_option("--lat", opt->latitude_deg, "Latitude in degrees, north positive")->required();
  cmd->add_option("--lon", opt->longitude_deg, "Longitude in degrees, east positive")->required();
  cmd->add_option("--elevation", opt->elevation_m, "Observer elevation in metres")->default_val(0);
  cmd->add_option("--pressure", opt->pressure_mbar, "Mean pressure in mbar (refraction)")
      ->default_val(1013.25);
  cmd->add_option("--temperature", opt->temperature_c, "Mean temperature in °C (refraction)")
      ->default_val(15);
  cmd->add_option("--delta-t", opt->delta_t_s, "ΔT = TT − UT in seconds")->default_val(69);
  cmd->add_flag("--json", opt->json, "Print JSON");
  cmd->callback([opt] { runSun(*opt); });
}

}  // namespace krajina::app
