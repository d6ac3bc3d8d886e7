// Shared by the subcommands: the app-boundary error, terrain source options, camera and sun options.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "krajina/core/camera.h"
#include "krajina/core/heightfield.h"
#include "krajina/core/heightmap_io.h"
#include "krajina/core/resource_cache.h"
#include "krajina/core/result.h"
#include "krajina/core/settings.h"

namespace krajina::app {

// Thrown by subcommands for bad input or usage: main prints the one line and exits with code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// For internal failures (GL context, write errors): exit code 1.
struct InternalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <typename T>
T orUsageError(Result<T> r) {
  if (!r) throw UsageError(r.error().message);
  return std::move(r).value();
}

// Options every command that reads a terrain shares.
struct TerrainOptions {
  std::string path;  // empty: the built-in generator
  std::string format = "auto";
  std::string raw_size;         // "WxH"
  std::optional<int> raw_bits;  // unset: from the extension (.r8/.r16/.r32), else 16
  bool big_endian = false;
  bool flip = false;
  std::optional<float> spacing_m;
  std::optional<float> height_range_m;
  std::optional<float> height_scale;
  std::optional<float> nodata_height_m;  // --nodata-height: voids take it instead of being filled
  std::string nodata = "fill";  // --nodata: "fill" (interpolated) or "hole" (render, view, bench flight)
  std::optional<std::int64_t> seed;
  std::optional<int> size;
  double max_gib = 1.0;
};

// Common state: the settings file (global --config) and the resource cache.
struct AppContext {
  std::string config_path;
  Settings settings;
  ResourceCache cache;
  bool quiet = false;
  // Reads the settings file once, if --config was given.
  void loadSettings();
};

// Where a georeferenced map lies (LoadedHeightmap's latitude and longitude): its south-west sample's centre.
struct GeoSite {
  double latitude_deg = 0.0;   // north positive
  double longitude_deg = 0.0;  // east positive
};

void addTerrainOptions(CLI::App& cmd, TerrainOptions& opt, bool positional = true);
void addMaxGibOption(CLI::App& cmd, TerrainOptions& opt);
void addSunOptions(CLI::App& cmd, std::optional<double>& azimuth_deg, std::optional<double>& elevation_deg);
// Loads (or generates) through the cache; throws UsageError with the loader's message on bad input.
// key_out: the terrain's key in app.cache, for what is derived from it (bakes, LOD builds).
// holes_out: with --nodata hole and a raster with voids, where they are (one byte per sample, nonzero in a
// void; gl::TerrainMaterialsOptions::holes), also cached; else null. The field's voids are filled all the
// same. site_out: a georeferenced map's south-west sample (GDAL rasters with a CRS, .hgt tiles by name); else
// unset.
std::shared_ptr<const Heightfield> loadTerrain(
    AppContext& app, const TerrainOptions& opt, std::string* format_out = nullptr,
    std::size_t* voids_out = nullptr, ResourceKey* key_out = nullptr,
    std::optional<Georeference>* georef_out = nullptr, std::optional<GeoSite>* site_out = nullptr,
    std::shared_ptr<const std::vector<std::uint8_t>>* holes_out = nullptr);

// The centre of a map whose south-west sample lies at `south_west`, from the field's extent on a sphere of
// the Earth's mean radius (the real sun's observer: --sun-model spa at a georeferenced map's own site). A
// geographic raster's field has one spacing, its N–S one, so the longitude can be off by a few hundredths of
// a degree (jacksboro_3s.tif: 0.04°, a tenth of a minute of the sun's time).
GeoSite siteCentre(const GeoSite& south_west, const Heightfield& field);
// The same from the map's extent in metres (east–west, north–south): a streamed raster's (--tiles), which no
// one field holds.
GeoSite siteCentre(const GeoSite& south_west, double extent_x_m, double extent_z_m);

struct CameraOptions {
  std::string position;  // "X,Y,Z"
  std::optional<double> yaw_deg, pitch_deg, fov_deg;
};
// --camera, --yaw, --pitch, --fov (the sun's options are the scene's, scene_options.h).
void addCameraOptions(CLI::App& cmd, CameraOptions& opt);
// The first view of `field` (first_view.h), then settings, then the command line on top.
Camera resolveCamera(const AppContext& app, const CameraOptions& opt, const Heightfield& field);
// A warning on stderr when the camera stands over the terrain but below its surface.
void warnIfBelowTerrain(const Camera& camera, const Heightfield& field);
// --camera's X,Y,Z (unset when empty); UsageError when malformed.
std::optional<glm::dvec3> parseCameraPosition(const std::string& position);

// CLI11 validators that also refuse NaN and infinity (CLI11's Range lets NaN through), with short messages.
CLI::Validator finiteRange(double lo, double hi);
CLI::Validator positiveFinite();
CLI::Validator nonNegativeFinite();

// Refuses (UsageError) an output path that is a directory, FIFO or device, before any work is done.
void checkOutput(const std::string& path);
// Writes text to a file whole; throws UsageError naming the file on failure.
void writeTextFile(const std::string& path, std::string_view text);

// "WxH" -> (w, h); throws UsageError naming the option.
std::pair<int, int> parseSize(const std::string& text, const char* option);

// Portable float map: `channels` 1 ("Pf") or 3 ("PF"), little endian (scale −1), rows written bottom to top
// as the format wants; `values` holds width·height·channels floats, top row first (so a PFM viewer shows the
// image as a PNG of the same data would). Through checkOutput and writeWholeFile; throws UsageError.
void writePfm(const std::string& path, int width, int height, int channels, const std::vector<float>& values);

// RGB8, top row first (libspng, zlib level 1: raster_write.h).
void writePngRgb(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);
// Radiance RGBE (.hdr) of linear RGB floats, top row first (stb's writer, run-length encoded).
void writeRadianceHdr(const std::string& path, int width, int height, const std::vector<float>& rgb);

void registerRender(CLI::App& root, AppContext& app);
void registerInfo(CLI::App& root, AppContext& app);
void registerGenerate(CLI::App& root, AppContext& app);
void registerMesh(CLI::App& root, AppContext& app);
void registerView(CLI::App& root, AppContext& app);
void registerBench(CLI::App& root, AppContext& app);
void registerSun(CLI::App& root, AppContext& app);
void registerSky(CLI::App& root, AppContext& app);
void registerBake(CLI::App& root, AppContext& app);
void registerLab(CLI::App& root, AppContext& app);
// Adds `bake` under the existing `bench` subcommand.
void registerBenchBake(CLI::App& bench, AppContext& app);
// Adds `roam` (the thesis's Graphs 1-2) under `bench`.
void registerBenchRoam(CLI::App& bench, AppContext& app);

}  // namespace krajina::app
