#include "app.h"

#include <stb/stb_image_write.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "krajina/core/file_io.h"
#include "krajina/core/first_view.h"
#include "krajina/core/generator.h"
#include "krajina/core/raster_write.h"
#include "krajina/core/sun.h"
#include "krajina/core/views.h"

namespace krajina::app {

CLI::Validator finiteRange(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0;
        const char* b = text.data();
        const auto [ptr, ec] = std::from_chars(b, b + text.size(), v);
        if (ec != std::errc() || ptr != b + text.size() || !std::isfinite(v))
          return fmt::format("'{}' is not a finite number", text);
        if (v < lo || v > hi) return fmt::format("{} is outside {}..{}", text, lo, hi);
        return {};
      },
      fmt::format("in {}..{}", lo, hi));
}

CLI::Validator positiveFinite() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        const char* b = text.data();
        const auto [ptr, ec] = std::from_chars(b, b + text.size(), v);
        if (ec != std::errc() || ptr != b + text.size() || !std::isfinite(v) || v <= 0)
          return fmt::format("'{}' is not a positive finite number", text);
        return {};
      },
      "positive");
}

CLI::Validator nonNegativeFinite() {
  return finiteRange(0.0, 1e300);
}

void checkOutput(const std::string& path) {
  if (auto st = checkOutputPath(path); !st) throw UsageError(st.error().message);
}

void writeTextFile(const std::string& path, std::string_view text) {
  if (auto st = writeWholeFile(path, text); !st) throw UsageError(st.error().message);
}

void AppContext::loadSettings() {
  if (config_path.empty()) return;
  std::vector<std::string> warnings;
  settings = orUsageError(krajina::loadSettings(config_path, warnings));
  for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
}

void addTerrainOptions(CLI::App& cmd, TerrainOptions& opt, bool positional) {
  if (positional)
    cmd.add_option("heightmap", opt.path,
                   "Heightmap file (PNG, RAW, .hgt, GeoTIFF, ...); none = built-in landscape");
  cmd.add_option("--format", opt.format, "auto|png|terrain-rgb|terrarium|raw|hgt|gdal")->default_val("auto");
  cmd.add_option("--raw-size", opt.raw_size,
                 "RAW width and height, WxH (default: square from the byte count)");
  cmd.add_option(
      "--raw-bits", opt.raw_bits,
      "RAW sample bits: 8, 16 (unsigned) or 32 (float); default from the extension (.r8, .r16, .r32), "
      "else 16");
  cmd.add_flag("--big-endian", opt.big_endian, "RAW samples are big endian");
  cmd.add_flag("--flip", opt.flip, "Flip the heightmap vertically");
  cmd.add_option("--spacing", opt.spacing_m, "Metres per sample (overrides the file's)")
      ->check(finiteRange(1e-3, 1e5));
  cmd.add_option("--height-range", opt.height_range_m,
                 "Metres spanned by the full code range of 8/16-bit images; the generator's relief")
      ->check(finiteRange(1e-3, 1e6));
  cmd.add_option("--height-scale", opt.height_scale, "Multiplies every height")
      ->check(finiteRange(1e-6, 1e6));
  cmd.add_option(
         "--nodata-height", opt.nodata_height_m,
         "Voids (NoData) take this height in metres instead of being filled by interpolation (e.g. -1: "
         "under the sea at 0 m)")
      ->check(finiteRange(-12000, 9000));
  cmd.add_option(
         "--nodata", opt.nodata,
         "Voids (NoData): fill (interpolated, or --nodata-height) or hole (render, view and bench flight "
         "leave them open: the sky shows through; a whole-loaded raster only, not --tiles)")
      ->default_str("fill")
      ->check(CLI::IsMember({"fill", "hole"}));
  cmd.add_option("--seed", opt.seed, "Generator seed (built-in landscape), 0..2^63-1")
      ->check(CLI::Range(std::int64_t(0), std::numeric_limits<std::int64_t>::max()));
  cmd.add_option("--terrain-size", opt.size, "Generator samples per side (built-in landscape)");
  addMaxGibOption(cmd, opt);
}

void addMaxGibOption(CLI::App& cmd, TerrainOptions& opt) {
  cmd.add_option("--max-gib", opt.max_gib, "Refuse heightmaps whose heights exceed this many GiB")
      ->default_val(1.0)
      ->check(finiteRange(1e-6, 1024.0));
}

std::pair<int, int> parseSize(const std::string& text, const char* option) {
  const auto x = text.find_first_of("xX");
  int w = 0, h = 0;
  const char* b = text.data();
  const char* e = text.data() + text.size();
  if (x == std::string::npos || std::from_chars(b, b + x, w).ptr != b + x ||
      std::from_chars(b + x + 1, e, h).ptr != e || w <= 0 || h <= 0 || w > 16384 || h > 16384)
    throw UsageError(fmt::format("{}: expected WxH with 1..16384 each, got '{}'", option, text));
  return {w, h};
}

namespace {
// Every terrain, loaded or generated, must stay in the range the maths is built for.
std::shared_ptr<const Heightfield> checkedTerrain(std::shared_ptr<const Heightfield> field,
                                                  const std::string& name) {
  if (auto st = checkPhysicalRange(*field, name); !st) throw UsageError(st.error().message);
  return field;
}
}  // namespace

std::shared_ptr<const Heightfield> loadTerrain(AppContext& app, const TerrainOptions& opt,
                                               std::string* format_out, std::size_t* voids_out,
                                               ResourceKey* key_out, std::optional<Georeference>* georef_out,
                                               std::optional<GeoSite>* site_out,
                                               std::shared_ptr<const std::vector<std::uint8_t>>* holes_out) {
  const Settings::Terrain& st = app.settings.terrain;
  const std::string path = !opt.path.empty() ? opt.path : st.source;
  const float scale = opt.height_scale.value_or(st.height_scale);
  const float range = opt.height_range_m.value_or(st.height_range_m);
  const std::optional<float> spacing = opt.spacing_m ? opt.spacing_m : st.spacing_m;
  if (!(scale > 0) || !std::isfinite(scale)) throw UsageError("--height-scale: must be a positive number");
  if (!(range > 0) || !std::isfinite(range)) throw UsageError("--height-range: must be a positive number");
  if (spacing && (!(*spacing > 0) || !std::isfinite(*spacing)))
    throw UsageError("--spacing: must be positive");
  if (!(opt.max_gib > 0) || opt.max_gib > 1024) throw UsageError("--max-gib: expected 0..1024");
  if (opt.nodata != "fill" && opt.nodata != "hole")
    throw UsageError(fmt::format("--nodata: expected fill or hole, got '{}'", opt.nodata));
  if (opt.nodata == "hole" && opt.nodata_height_m)
    throw UsageError(
        "--nodata hole and --nodata-height: a void is either a hole or at that height; give one");
  if (holes_out) holes_out->reset();

  if (path.empty()) {
    GeneratorOptions g;
    g.size = opt.size.value_or(st.generator_size);
    g.seed = opt.seed ? std::uint64_t(*opt.seed) : st.seed;
    g.heightRange_m = range;
    if (spacing) g.spacing_m = *spacing;
    if (double(g.size) * g.size * 4 > opt.max_gib * double(1u << 30))
      throw UsageError(
          fmt::format("generator size {}: the heights would exceed --max-gib {}", g.size, opt.max_gib));
    const std::string variant = fmt::format("size={} seed={} range={} spacing={} scale={}", g.size, g.seed,
                                            g.heightRange_m, g.spacing_m, scale);
    if (format_out) *format_out = "procedural";
    if (voids_out) *voids_out = 0;
    if (key_out) *key_out = {"procedural", variant};
    auto field = app.cache.acquire<Heightfield>({"procedural", variant}, [&]() -> Result<Heightfield> {
      auto made = generateTerrain(g);
      if (!made) return made.error();
      if (scale != 1.0f) {
        for (float& h : made->heights()) h *= scale;
        made->updateRange();
      }
      return made;
    });
    return checkedTerrain(orUsageError(std::move(field)), "built-in landscape");
  }

  LoadOptions lo;
  bool ok = true;
  lo.format = parseHeightmapFormat(opt.format, &ok);
  if (!ok) throw UsageError(fmt::format("--format: unknown format '{}'", opt.format));
  if (!opt.raw_size.empty()) std::tie(lo.raw.width, lo.raw.height) = parseSize(opt.raw_size, "--raw-size");
  if (opt.raw_bits) {
    if (*opt.raw_bits != 8 && *opt.raw_bits != 16 && *opt.raw_bits != 32)
      throw UsageError(fmt::format("--raw-bits: expected 8, 16 or 32, got {}", *opt.raw_bits));
    lo.raw.bits = *opt.raw_bits;
    lo.raw.bitsFromExtension = false;  // the user said so
  }
  lo.raw.bigEndian = opt.big_endian;
  lo.flipVertical = opt.flip;
  lo.spacing_m = spacing;
  lo.heightRange_m = range;
  lo.heightScale = scale;
  lo.voidHeight_m = opt.nodata_height_m;
  lo.maxBytes = std::size_t(opt.max_gib * double(1u << 30));
  const std::string variant = fmt::format(
      "fmt={} raw={}x{}:{}:{} flip={} spacing={} range={} scale={} nodata={}", opt.format, lo.raw.width,
      lo.raw.height, lo.raw.bits, lo.raw.bigEndian, lo.flipVertical, spacing.value_or(0.0f), range, scale,
      opt.nodata_height_m ? fmt::format("{}", *opt.nodata_height_m) : "fill");
  if (key_out) *key_out = {path, variant};
  const auto load = [&]() -> Result<LoadedHeightmap> {
    auto loaded = loadHeightmap(path, lo);
    if (!loaded && loaded.error().message.find("(LoadOptions::maxBytes)") != std::string::npos) {
      std::string message = loaded.error().message;
      message.replace(message.find("(LoadOptions::maxBytes)"), 23,
                      "(--max-gib); render, view and bench flight stream a GDAL raster larger than memory "
                      "with --tiles");
      return Error{message};
    }
    if (!loaded) return loaded.error();
    if (!app.quiet)
      for (const std::string& warning : loaded->warnings) fmt::print(stderr, "warning: {}\n", warning);
    return loaded;
  };
  // --nodata hole: the void mask is a resource of its own beside the field (the same filled field either
  // way); one load makes both when neither is cached.
  std::optional<LoadedHeightmap> loaded_for_mask;
  if (holes_out && opt.nodata == "hole") {
    lo.keepVoidMask = true;
    auto mask = app.cache.acquire<std::vector<std::uint8_t>>(
        {path, variant + " void-mask"}, [&]() -> Result<std::vector<std::uint8_t>> {
          auto loaded = load();
          if (!loaded) return loaded.error();
          std::vector<std::uint8_t> m = std::move(loaded->voidMask);
          loaded_for_mask = std::move(*loaded);
          return m;
        });
    auto held = orUsageError(std::move(mask));
    if (!held->empty()) *holes_out = std::move(held);
  }
  // The field with what the file said about it, one entry: a second load while the first is held gets the
  // same format, voids and site.
  struct LoadedTerrain {
    Heightfield field;
    std::string format;
    std::size_t voids = 0;
    std::optional<Georeference> georeference;
    std::optional<GeoSite> site;
  };
  auto entry = orUsageError(app.cache.acquire<LoadedTerrain>({path, variant}, [&]() -> Result<LoadedTerrain> {
    auto loaded = loaded_for_mask ? Result<LoadedHeightmap>(std::move(*loaded_for_mask)) : load();
    if (!loaded) return loaded.error();
    LoadedTerrain t{std::move(loaded->field), loaded->format, loaded->voidCount, loaded->georeference, {}};
    if (loaded->latitude_deg && loaded->longitude_deg)
      t.site = GeoSite{*loaded->latitude_deg, *loaded->longitude_deg};
    return t;
  }));
  if (format_out) *format_out = entry->format;
  if (voids_out) *voids_out = entry->voids;
  if (georef_out) *georef_out = entry->georeference;
  if (site_out) *site_out = entry->site;
  std::shared_ptr<const Heightfield> field(entry, &entry->field);  // holds the entry
  return checkedTerrain(std::move(field), path);
}

GeoSite siteCentre(const GeoSite& south_west, const Heightfield& field) {
  return siteCentre(south_west, field.extentX(), field.extentZ());
}

GeoSite siteCentre(const GeoSite& south_west, double extent_x_m, double extent_z_m) {
  constexpr double kEarthRadius_m = 6371008.8;  // the mean radius (IUGG)
  constexpr double kDegPerRad = 57.29577951308232;
  const double lat_deg =
      std::clamp(south_west.latitude_deg + 0.5 * extent_z_m / kEarthRadius_m * kDegPerRad, -90.0, 90.0);
  const double cos_lat = std::max(std::cos(lat_deg / kDegPerRad), 1e-6);
  double lon_deg = south_west.longitude_deg + 0.5 * extent_x_m / (kEarthRadius_m * cos_lat) * kDegPerRad;
  lon_deg = std::remainder(lon_deg, 360.0);  // (−180, 180]
  return {lat_deg, lon_deg};
}

void addCameraOptions(CLI::App& cmd, CameraOptions& opt) {
  cmd.add_option("--camera", opt.position, "Camera position X,Y,Z in metres (default: the default view)");
  cmd.add_option("--yaw", opt.yaw_deg, "Camera heading in degrees, 0 = north, 90 = east")
      ->check(finiteRange(-1e6, 1e6));
  cmd.add_option("--pitch", opt.pitch_deg, "Camera pitch in degrees, positive up")
      ->check(finiteRange(-90, 90));
  cmd.add_option("--fov", opt.fov_deg, "Vertical field of view in degrees")->check(finiteRange(1, 179));
}

void addSunOptions(CLI::App& cmd, std::optional<double>& azimuth_deg, std::optional<double>& elevation_deg) {
  cmd.add_option("--sun-azimuth", azimuth_deg, "Sun azimuth in degrees from north, eastward")
      ->check(finiteRange(-1e6, 1e6));
  cmd.add_option("--sun-elevation", elevation_deg, "Sun elevation in degrees")->check(finiteRange(-90, 90));
}

std::optional<glm::dvec3> parseCameraPosition(const std::string& position) {
  if (position.empty()) return std::nullopt;
  double v[3];
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t end = k < 2 ? position.find(',', start) : position.size();
    if (end == std::string::npos)
      throw UsageError(fmt::format("--camera: expected X,Y,Z in metres, got '{}'", position));
    const char* b = position.data() + start;
    const char* e = position.data() + end;
    auto [ptr, ec] = std::from_chars(b, e, v[k]);
    if (ec != std::errc() || ptr != e || !std::isfinite(v[k]))
      throw UsageError(fmt::format("--camera: expected X,Y,Z in metres, got '{}'", position));
    start = end + 1;
  }
  return glm::dvec3{v[0], v[1], v[2]};
}

Camera resolveCamera(const AppContext& app, const CameraOptions& opt, const Heightfield& field) {
  const FirstView first = firstView(field);
  Camera cam = first.camera;
  const Settings::Camera& sc = app.settings.camera;
  const bool settings_position = !app.config_path.empty() && sc.position;
  if (!app.config_path.empty()) {
    if (sc.position) cam.position_m = *sc.position;
    cam.fovY_deg = sc.fov_deg;
    if (sc.position) cam.yaw_deg = sc.yaw_deg, cam.pitch_deg = sc.pitch_deg;
  }
  const std::optional<glm::dvec3> position = parseCameraPosition(opt.position);
  if (position) cam.position_m = *position;
  if (opt.yaw_deg) cam.yaw_deg = *opt.yaw_deg;
  if (opt.pitch_deg) cam.pitch_deg = *opt.pitch_deg;
  // A heading or pitch without a position turns the first view about what it looks at.
  if (!position && !settings_position && (opt.yaw_deg || opt.pitch_deg) && std::isfinite(cam.yaw_deg) &&
      std::isfinite(cam.pitch_deg))
    cam.position_m = firstViewFacing(field, first, cam.yaw_deg, cam.pitch_deg).position_m;
  if (opt.fov_deg) cam.fovY_deg = *opt.fov_deg;
  if (!std::isfinite(cam.yaw_deg)) throw UsageError("--yaw: must be finite");
  return cam;
}

void warnIfBelowTerrain(const Camera& camera, const Heightfield& field) {
  const glm::dvec3& p = camera.position_m;
  if (!(p.x >= 0.0 && p.z >= 0.0 && p.x <= field.extentX() && p.z <= field.extentZ())) return;
  const double ground = field.sampleBilinear(float(p.x), float(p.z));
  if (p.y < ground)
    fmt::print(
        stderr,
        "warning: the camera (y = {:.1f} m) is below the terrain there ({:.1f} m): the picture shows the "
        "terrain from below\n",
        p.y, ground);
}

void writePfm(const std::string& path, int width, int height, int channels,
              const std::vector<float>& values) {
  checkOutput(path);
  const std::string header = fmt::format("{}\n{} {}\n-1\n", channels == 3 ? "PF" : "Pf", width, height);
  const std::size_t row = std::size_t(width) * std::size_t(channels);
  std::vector<std::uint8_t> bytes(header.begin(), header.end());
  bytes.reserve(header.size() + row * std::size_t(height) * 4);
  for (int y = height - 1; y >= 0; --y) {
    for (std::size_t k = 0; k < row; ++k) {
      std::uint32_t bits;
      std::memcpy(&bits, &values[std::size_t(y) * row + k], 4);
      for (int b = 0; b < 4; ++b) bytes.push_back(std::uint8_t((bits >> (8 * b)) & 0xFFu));  // little endian
    }
  }
  if (auto st = writeWholeFile(path, bytes); !st) throw UsageError(st.error().message);
}

namespace {

// stb's writers encode into memory through this; the file is then written by writeWholeFile, so a failed
// write (full disk) is reported.
void appendBytes(void* ctx, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(ctx);
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

}  // namespace

void writePngRgb(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  checkOutput(path);
  const RasterView image{width, height, 3, SampleType::UInt8, std::as_bytes(std::span(rgb))};
  if (auto st = writePng(path, image); !st) throw UsageError(st.error().message);
}

void writeRadianceHdr(const std::string& path, int width, int height, const std::vector<float>& rgb) {
  checkOutput(path);
  std::vector<std::uint8_t> hdr;
  if (!stbi_write_hdr_to_func(appendBytes, &hdr, width, height, 3, rgb.data()))
    throw InternalError(fmt::format("{}: Radiance HDR encoding failed", path));
  if (auto st = writeWholeFile(path, hdr); !st) throw UsageError(st.error().message);
}

}  // namespace krajina::app
