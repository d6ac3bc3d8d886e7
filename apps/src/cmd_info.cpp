// `krajina info HEIGHTMAP`: format, dimensions, spacing, min/max/mean height, void count, CRS and units.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app.h"

namespace krajina::app {

void registerInfo(CLI::App& root, AppContext& app) {
  auto opt = std::make_shared<TerrainOptions>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = root.add_subcommand("info", "Describe a heightmap: format, size, spacing, heights, voids");
  addTerrainOptions(*cmd, *opt);
  cmd->add_flag("--json", *json, "Print JSON");
  cmd->callback([&app, opt, json] {
    app.loadSettings();
    std::string format;
    std::size_t voids = 0;
    std::optional<Georeference> georef;
    auto field = loadTerrain(app, *opt, &format, &voids, nullptr, &georef);
    // The CRS and its units, as the file says (GDAL rasters, .hgt tiles); heights in feet were converted.
    const std::string crs = !georef                   ? "none (not georeferenced)"
                            : georef->crsName.empty() ? "none (a geotransform without a CRS)"
                                                      : georef->crsName;
    const std::string horizontal =
        georef && !georef->horizontalUnit.empty() ? georef->horizontalUnit : "unknown";
    const std::string vertical = georef && !georef->verticalUnit.empty() ? georef->verticalUnit : "m";
    const HeightStats s = computeStats(*field);
    const std::string name = opt->path.empty() ? "(built-in landscape)" : opt->path;
    const double void_fraction = double(voids) / double(field->sampleCount());
    if (*json) {
      const nlohmann::json j = {{"file", name},
                                {"format", format},
                                {"width", field->width()},
                                {"height", field->height()},
                                {"spacing_m", field->spacing()},
                                {"extent_m", {field->extentX(), field->extentZ()}},
                                {"min_m", s.min_m},
                                {"max_m", s.max_m},
                                {"mean_m", s.mean_m},
                                {"voids", voids},
                                {"void_fraction", void_fraction},
                                {"crs", georef && !georef->crsName.empty() ? nlohmann::json(georef->crsName)
                                                                           : nlohmann::json(nullptr)},
                                {"horizontal_unit", horizontal},
                                {"horizontal_unit_m", georef ? georef->horizontalUnit_m : 1.0},
                                {"vertical_unit", vertical}};
      fmt::print("{}\n", j.dump());
      return;
    }
    fmt::print("file:       {}\n", name);
    fmt::print("format:     {}\n", format);
    fmt::print("dimensions: {} x {} samples\n", field->width(), field->height());
    fmt::print("spacing:    {} m per sample ({:.1f} x {:.1f} m)\n", field->spacing(), field->extentX(),
               field->extentZ());
    fmt::print("height:     min {:.3f} m, max {:.3f} m, mean {:.3f} m\n", s.min_m, s.max_m, s.mean_m);
    const std::string treated = opt->nodata_height_m    ? fmt::format("set to {} m", *opt->nodata_height_m)
                                : opt->nodata == "hole" ? "holes in render and view, filled for the geometry"
                                                        : "filled by interpolation";
    fmt::print("voids:      {} ({:.3f} % of the samples; {})\n", voids, 100.0 * void_fraction, treated);
    fmt::print("crs:        {}\n", crs);
    if (georef) {
      fmt::print(
          "units:      horizontal {}{}, vertical {}{}\n", horizontal,
          georef->horizontalUnit_m != 1.0 ? fmt::format(" ({} m, converted)", georef->horizontalUnit_m) : "",
          vertical, vertical == "m" || vertical == "metre" ? "" : " (converted to metres)");
    }
  });
}

}  // namespace krajina::app
