// `krajina bake`: the CPU bakes of issue 4 for one sun — normal map, sky visibility, shadow height and sun
// visibility, light map, the materials' colour map (issue 12) — written as images (normals.png, light.png,
// colour.png, ao.png) and a float map
// (shadow-height.pfm), or (--format tif, the default for georeferenced input) as GeoTIFFs carrying the
// input's geotransform and CRS.
// `krajina bench bake`: per map, the median time at 1025² and 4097² (or one given size / heightmap), a memcpy
// of the bytes the map writes in the same run (the floor; into fresh memory for the maps built into fresh
// memory), their ratio, and the thesis's time on its E5200.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "app.h"
#include "bake_bench.h"
#include "krajina/core/light_map.h"
#include "krajina/core/material_layers.h"
#include "krajina/core/materials.h"
#include "krajina/core/normal_map.h"
#include "krajina/core/raster_write.h"
#include "krajina/core/roam.h"
#include "krajina/core/shadow_height.h"
#include "krajina/core/sky_gradient.h"
#include "krajina/core/sky_visibility.h"
#include "krajina/core/sun.h"
#include "scene_options.h"

namespace krajina::app {
namespace {

// ---------------------------------------------------------------------------------------------------------------
// Options shared by the two commands

struct BakeParams {
  SunSourceOptions sun;
  std::string method = "exact";
  float plasticity = 1.0f;
  double sun_radius_deg = 0.2665;
  int march_samples = 64;
  float march_step_texels = 2.0f;
  int ao_directions = 16;
  bool no_ao = false;
  int threads = 0;
};

void addBakeParams(CLI::App& cmd, BakeParams& p) {
  addSunSourceOptions(cmd, p.sun);
  cmd.add_option("--method", p.method, "Shadow height: exact (running maximum) or march (the thesis's)")
      ->check(CLI::IsMember({"exact", "march"}))
      ->default_val("exact");
  cmd.add_option("--plasticity", p.plasticity, "Normal map relief exaggeration (1 = true normals)")
      ->default_val(1.0f);
  cmd.add_option("--sun-radius", p.sun_radius_deg,
                 "Sun's angular radius for the soft shadow, degrees (0..45)")
      ->default_val(0.2665);
  cmd.add_option("--march-samples", p.march_samples, "Thesis march: samples per texel")->default_val(64);
  cmd.add_option("--march-step", p.march_step_texels, "Thesis march: texels between samples")
      ->default_val(2.0f);
  cmd.add_option("--ao-directions", p.ao_directions, "Sky visibility: 8 or 16 horizon directions")
      ->check(CLI::IsMember({8, 16}))
      ->default_val(16);
  cmd.add_flag("--no-ao", p.no_ao,
               "Skip sky visibility (ao.png; the light map's ambient is then unoccluded)");
  cmd.add_option("--threads", p.threads, "Threads (0 = all cores)")->default_val(0);
}

void checkParams(const BakeParams& p) {
  if (!std::isfinite(p.plasticity) || !(p.plasticity > 0.0f))
    throw UsageError(fmt::format("--plasticity: expected a positive number, got {}", p.plasticity));
  if (!std::isfinite(p.sun_radius_deg) || p.sun_radius_deg < 0.0 || p.sun_radius_deg > 45.0)
    throw UsageError(fmt::format("--sun-radius: expected 0..45 degrees, got {}", p.sun_radius_deg));
  if (p.march_samples < 1)
    throw UsageError(fmt::format("--march-samples: expected >= 1, got {}", p.march_samples));
  if (!std::isfinite(p.march_step_texels) || !(p.march_step_texels > 0.0f))
    throw UsageError(fmt::format("--march-step: expected a positive number, got {}", p.march_step_texels));
  if (p.threads < 0) throw UsageError(fmt::format("--threads: expected >= 0, got {}", p.threads));
}

SunShadowParams shadowParams(const SunState& sun, const BakeParams& p) {
  SunShadowParams s;
  s.sunAzimuth_deg = sun.azimuth_deg;
  s.sunElevation_deg = sun.elevation_deg;
  s.sunAngularRadius_deg = p.sun_radius_deg;
  s.threads = p.threads;
  return s;
}

// The light of the foundation's sky for this sun (sky_gradient.h), Phong with a matte surface.
LightMapParams lightParams(const SunState& sun, int threads) {
  LightMapParams l;
  l.sunDirection = sun.direction;
  const SkyGradient sky = skyGradientForSun(l.sunDirection);
  l.sunColor = sky.sunColor;
  l.ambientColor = sky.ambient;
  l.threads = threads;
  return l;
}

Status computeShadows(const Heightfield& field, const SunShadowParams& s, const BakeParams& p,
                      const SunShadowMaps& maps) {
  if (p.method == "march")
    return computeSunShadowsMarch(field, s, {p.march_samples, p.march_step_texels}, maps);
  return computeSunShadows(field, s, maps);
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// ---------------------------------------------------------------------------------------------------------------
// krajina bake

std::uint8_t unitToByte(float v) {
  return std::uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

// The outputs, as GeoTIFFs (the source's geotransform and CRS) or as PNG + PFM.
class BakeWriter {
 public:
  BakeWriter(std::string dir, bool tif, const std::optional<Georeference>& georef)
      : dir_(std::move(dir)), tif_(tif), georef_(georef) {}
  std::string name(const char* stem, const char* png_extension = ".png") const {
    return std::string(stem) + (tif_ ? ".tif" : png_extension);
  }
  // 8-bit RGB or grey, or 16-bit grey (AO in GeoTIFF), top row first.
  void image(const char* stem, int w, int h, int channels, SampleType type, std::span<const std::byte> data) {
    const std::string path = (std::filesystem::path(dir_) / name(stem)).string();
    checkOutput(path);
    const RasterView view{w, h, channels, type, data};
    const Status st = tif_ ? writeGeoTiff(path, view, georef_ ? &*georef_ : nullptr) : writePng(path, view);
    if (!st) throw UsageError(st.error().message);
  }
  void floats(const char* stem, int w, int h, const std::vector<float>& values) {
    if (!tif_) return writePfm((std::filesystem::path(dir_) / name(stem, ".pfm")).string(), w, h, 1, values);
    image(stem, w, h, 1, SampleType::Float32, std::as_bytes(std::span(values)));
  }

 private:
  std::string dir_;
  bool tif_;
  std::optional<Georeference> georef_;
};

void runBake(AppContext& app, const TerrainOptions& terrain, const BakeParams& p, const std::string& out_dir,
             const std::string& format) {
  app.loadSettings();
  checkParams(p);
  ResolvedSun resolved = resolveSun(app, p.sun);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec || !std::filesystem::is_directory(out_dir))
    throw UsageError(fmt::format("{}: cannot create the output directory ({})", out_dir, ec.message()));
  std::optional<Georeference> georef;
  std::optional<GeoSite> site;
  auto field = loadTerrain(app, terrain, nullptr, nullptr, nullptr, &georef, &site);
  sunAtTerrainSite(app, p.sun, site ? std::optional(siteCentre(*site, *field)) : std::nullopt, resolved);
  const SunState sun = resolved.state;
  // auto: GeoTIFF when the input says where it lies and GDAL can write it.
  const bool tif = format == "tif" || (format == "auto" && georef && geoTiffAvailable());
  if (tif && !geoTiffAvailable())
    throw UsageError(
        "--out-format tif: this krajina was built without GDAL (KRAJINA_WITH_GDAL=OFF); use png");
  BakeWriter out(out_dir, tif, georef);
  const std::size_t n = field->sampleCount();
  const int w = field->width(), h = field->height();
  const auto report = [&](const char* what, double ms, std::size_t bytes) {
    if (!app.quiet) fmt::print("  {:<28} {:8.2f} ms  {:7.1f} MB\n", what, ms, double(bytes) / 1e6);
  };
  if (!app.quiet)
    fmt::print("bake: {}x{} samples, sun azimuth {:.6g}°, elevation {:.6g}°, shadow method {}\n", w, h,
               sun.azimuth_deg, sun.elevation_deg, p.method);

  std::vector<PackedNormal> normals(n);
  auto t0 = std::chrono::steady_clock::now();
  computeNormalMap(*field, {p.plasticity, p.threads}, normals);
  report("normal map", msSince(t0), n * sizeof(PackedNormal));

  std::vector<float> sky;
  if (!p.no_ao) {
    sky.resize(n);
    t0 = std::chrono::steady_clock::now();
    computeSkyVisibility(*field, {p.ao_directions, p.threads}, sky);
    report("sky visibility", msSince(t0), n * sizeof(float));
  }

  std::vector<float> shadow(n), sun_visibility(n);
  t0 = std::chrono::steady_clock::now();
  if (auto st = computeShadows(*field, shadowParams(sun, p), p, {shadow, sun_visibility}); !st)
    throw UsageError(st.error().message);
  report("shadow height + visibility", msSince(t0), 2 * n * sizeof(float));

  std::vector<std::uint32_t> light(n);
  t0 = std::chrono::steady_clock::now();
  computeLightMap(normals, sun_visibility, sky, lightParams(sun, p.threads), light);
  report("light map", msSince(t0), n * sizeof(std::uint32_t));

  std::vector<std::uint8_t> rgb(n * 3);
  // Normal (x, y, z) in [−1, 1] → RGB, y up: flat ground is (128, 255, 128).
  for (std::size_t k = 0; k < n; ++k) {
    const glm::vec3 v = unpackNormal(normals[k]);
    for (int c = 0; c < 3; ++c) rgb[3 * k + std::size_t(c)] = unitToByte(0.5f * v[c] + 0.5f);
  }
  out.image("normals", w, h, 3, SampleType::UInt8, std::as_bytes(std::span(rgb)));
  for (std::size_t k = 0; k < n; ++k) {
    rgb[3 * k] = lightRed(light[k]);
    rgb[3 * k + 1] = lightGreen(light[k]);
    rgb[3 * k + 2] = lightBlue(light[k]);
  }
  out.image("light", w, h, 3, SampleType::UInt8, std::as_bytes(std::span(rgb)));
  out.floats("shadow-height", w, h, shadow);
  {
    // The thesis's colour texture: the materials' rules (materials.h), or the user's splat map over them, at
    // one texel per sample in the layers' mean colours (the renderer's --materials texture and splat's far
    // field).
    t0 = std::chrono::steady_clock::now();
    const Settings::Materials& m = app.settings.materials;
    MaterialRules rules = terrain.path.empty() && app.settings.terrain.source.empty()
                              ? rulesForRelief(field->minHeight(), field->maxHeight())
                              : rulesForLatitude(site ? site->latitude_deg : app.settings.sun.latitude_deg);
    if (m.snow_line_m) rules.snowLine_m = *m.snow_line_m;
    if (m.tree_line_m) rules.treeLine_m = *m.tree_line_m;
    rules.seed = std::uint32_t(m.seed);
    // The user's layers and splat map as the renderer takes them (loadMaterialSources).
    const MaterialSources sources = loadMaterialSources(app);
    std::array<glm::vec3, kMaterialLayers> albedo{};
    if (sources.layers) {
      albedo = sources.layers->meanAlbedo;
    } else {
      auto layers = synthesizeLayerSet(m.layer_size, std::uint32_t(m.seed), p.threads);
      if (!layers) throw UsageError(layers.error().message);
      albedo = layers->meanAlbedo;
    }
    SplatMap splat = computeSplatMap(*field, sky, rules, p.threads);
    if (sources.userSplat) splat = applyUserSplatMap(*sources.userSplat, splat);
    const MapTexels colour = computeColourMap(splat, albedo, p.threads);
    for (std::size_t k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c) rgb[3 * k + std::size_t(c)] = std::uint8_t(colour[k] >> (8 * c));
    report("colour map (materials)", msSince(t0), n * 3);
    out.image("colour", w, h, 3, SampleType::UInt8, std::as_bytes(std::span(rgb)));
  }
  if (!p.no_ao) {
    if (tif) {  // 16-bit grey: sky visibility 0..1 as 0..65535
      std::vector<std::uint16_t> ao(n);
      for (std::size_t k = 0; k < n; ++k)
        ao[k] = std::uint16_t(std::clamp(sky[k], 0.0f, 1.0f) * 65535.0f + 0.5f);
      out.image("ao", w, h, 1, SampleType::UInt16, std::as_bytes(std::span(ao)));
    } else {
      for (std::size_t k = 0; k < n; ++k) rgb[k] = unitToByte(sky[k]);
      out.image("ao", w, h, 1, SampleType::UInt8, std::as_bytes(std::span(rgb).first(n)));
    }
  }
  if (!app.quiet) {
    std::size_t lit = 0;
    for (std::size_t k = 0; k < n; ++k) lit += sun_visibility[k] >= 0.5f;
    fmt::print("  {:.1f} % of the terrain in sunlight\n", 100.0 * double(lit) / double(n));
    fmt::print(
        "wrote {}, {}, {}, {}{} in {}{}\n", out.name("normals"), out.name("light"), out.name("colour"),
        out.name("shadow-height", ".pfm"), p.no_ao ? "" : ", " + out.name("ao"), out_dir,
        tif ? (georef ? " (GeoTIFF with the input's georeference)" : " (GeoTIFF, no georeference)") : "");
  }
}

// ---------------------------------------------------------------------------------------------------------------
// krajina bench bake

struct BenchOptions {
  TerrainOptions terrain;
  BakeParams params;
  std::optional<int> size;
  int repetitions = 11;
};

}  // namespace

Heightfield resampledHeightfield(const Heightfield& base, int size) {
  const float scale_x = float(base.width() - 1) / float(size - 1);
  const float scale_z = float(base.height() - 1) / float(size - 1);
  Heightfield f(size, size, base.spacing() * scale_x);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i)
      f.at(i, j) =
          base.sampleBilinear(float(i) * scale_x * base.spacing(), float(j) * scale_z * base.spacing());
  f.updateRange();
  return f;
}

namespace {

using Row = BakeTiming;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// How a row's memcpy writes: into a kept buffer (the bakes that write into memory they were given), or into
// memory allocated anew each run and released after it, first touched by the memcpy (the builds that
// allocate their output: like for like).
enum class CopyInto { KeptMemory, FreshMemory };

// Runs `bake` and a memcpy of `bytes` alternately, so both see the same machine state; one warm-up each.
Row measure(const std::string& map, std::size_t bytes, double thesis_ms, int repetitions,
            const std::function<void()>& bake, CopyInto into = CopyInto::KeptMemory) {
  std::vector<char> src(bytes, 1), kept(into == CopyInto::KeptMemory ? bytes : 0, 2);
  std::vector<double> bake_ms, copy_ms;
  for (int r = -1; r < repetitions; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    bake();
    const double b = msSince(t0);
    t0 = std::chrono::steady_clock::now();
    char check = 0;
    if (into == CopyInto::KeptMemory) {
      std::memcpy(kept.data(), src.data(), bytes);
      check = kept[bytes / 2];
    } else {
      const std::unique_ptr<char[]> fresh(new char[bytes]);  // uninitialised: the memcpy touches it first
      std::memcpy(fresh.get(), src.data(), bytes);
      check = fresh[bytes / 2];
    }
    const double c = msSince(t0);
    if (check != 1) throw InternalError("memcpy check");
    if (r < 0) continue;
    bake_ms.push_back(b);
    copy_ms.push_back(c);
  }
  return {map, bytes, median(bake_ms), median(copy_ms), thesis_ms};
}

std::vector<Row> bakeRows(const Heightfield& field, const BakeParams& p, int repetitions,
                          const SunState& sun) {
  const std::size_t n = field.sampleCount();
  const bool thesis_size = field.width() == 1025 && field.height() == 1025;
  const auto thesis = [&](double ms) {
    return thesis_size ? ms : 0.0;
  };
  std::vector<PackedNormal> normals(n);
  std::vector<float> shadow(n), visibility(n), sky(n);
  std::vector<std::uint32_t> light(n);
  const SunShadowParams sp = shadowParams(sun, p);
  const LightMapParams lp = lightParams(sun, p.threads);
  computeNormalMap(field, {p.plasticity, p.threads}, normals);
  (void)computeSunShadows(field, sp, {shadow, visibility});
  const auto check = [](Status st) {
    if (!st) throw UsageError(st.error().message);
  };

  std::vector<Row> rows;
  rows.push_back(measure("normal map", n * 4, thesis(351), repetitions, [&] {
    computeNormalMap(field, {p.plasticity, p.threads}, normals);
  }));
  rows.push_back(measure("light map", n * 4, thesis(127), repetitions,
                         [&] { computeLightMap(normals, visibility, {}, lp, light); }));
  // The exact sweep has two kernels: lines down the columns (a sun nearer north or south: rows stay
  // contiguous) and lines along the rows (nearer east or west: tiles are transposed). One azimuth each.
  for (const double az : {200.0, 110.0}) {
    SunShadowParams axis = sp;
    axis.sunAzimuth_deg = az;
    rows.push_back(
        measure(fmt::format("shadow height (exact, az {:.0f})", az), n * 4, thesis(184), repetitions, [&] {
          check(computeSunShadows(field, axis, {shadow, {}}));
        }));
  }
  rows.push_back(measure("shadow height + soft (exact)", n * 8, 0, repetitions, [&] {
    check(computeSunShadows(field, sp, {shadow, visibility}));
  }));
  rows.push_back(measure("relight: soft shadow + light", n * 12, 0, repetitions, [&] {
    check(computeSunShadows(field, sp, {shadow, visibility}));
    computeLightMap(normals, visibility, {}, lp, light);
  }));
  // The thesis's march and sky visibility are tens to thousands of times slower; fewer runs.
  const int slow = std::max(1, std::min(repetitions, field.width() > 2048 ? 1 : 3));
  rows.push_back(measure(
      fmt::format("shadow height (march {}x{})", p.march_samples, p.march_step_texels), n * 4, thesis(184),
      slow, [&] {
        check(computeSunShadowsMarch(field, sp, {p.march_samples, p.march_step_texels}, {shadow, {}}));
      }));
  rows.push_back(measure(fmt::format("sky visibility ({} dirs)", p.ao_directions), n * 4, 0, slow, [&] {
    computeSkyVisibility(field, {p.ao_directions, p.threads}, sky);
  }));
  // The materials (issue 12): the rules into the splat map (8 B per sample), its colour map (4 B).
  const MaterialRules rules = rulesForRelief(field.minHeight(), field.maxHeight());
  SplatMap splat;
  // Built into fresh memory, as a renderer and `krajina bake` build them: against a memcpy into fresh memory.
  rows.push_back(measure(
      "splat map (materials)", n * 8, 0, repetitions,
      [&] { splat = computeSplatMap(field, sky, rules, p.threads); }, CopyInto::FreshMemory));
  std::array<glm::vec3, kMaterialLayers> albedo{};
  albedo.fill(glm::vec3(0.2f));
  rows.push_back(measure(
      "colour map (materials)", n * 4, 0, repetitions,
      [&] { (void)computeColourMap(splat, albedo, p.threads); }, CopyInto::FreshMemory));
  // The same into the last build's memory (after the warm-up build, no fresh pages), against a memcpy into
  // kept memory.
  SplatMap reused;
  rows.push_back(measure("splat map (reused memory)", n * 8, 0, repetitions,
                         [&] { computeSplatMapInto(reused, field, sky, rules, p.threads); }));
  MapTexels reused_colour;
  rows.push_back(measure("colour map (reused memory)", n * 4, 0, repetitions,
                         [&] { computeColourMapInto(reused_colour, splat, albedo, p.threads); }));
  // Table 3's ROAM row: the error map of every bintree triangle (roam.h), on maps of 2^n + 1 samples a side.
  if (buildRoamErrorMap(field).ok())
    rows.push_back(measure("ROAM error map", n * sizeof(RoamErrorMap::Entry), thesis(10282), repetitions,
                           [&] { (void)buildRoamErrorMap(field); }));
  return rows;
}

void benchOne(const Heightfield& field, const BakeParams& p, int repetitions, const SunState& sun,
              const std::string& source) {
  const std::vector<Row> rows = bakeRows(field, p, repetitions, sun);
  fmt::print("\n{}x{} samples ({}), sun azimuth {:.6g}°, elevation {:.6g}°, {} runs (median), {} threads\n",
             field.width(), field.height(), source, sun.azimuth_deg, sun.elevation_deg, repetitions,
             p.threads > 0 ? fmt::format("{}", p.threads) : std::string("all"));
  fmt::print("  {:<32} {:>9} {:>10} {:>11} {:>7}  {}\n", "map", "MB out", "median ms", "memcpy ms", "ratio",
             "thesis ms (E5200, 1025²)");
  for (const Row& r : rows) {
    const double speedup = r.thesis_ms / r.median_ms;
    const std::string thesis_col = r.thesis_ms <= 0 ? "-"
                                   : speedup >= 10
                                       ? fmt::format("{:.0f} ({:.0f}x faster)", r.thesis_ms, speedup)
                                       : fmt::format("{:.0f} ({:.2f}x)", r.thesis_ms, speedup);
    fmt::print("  {:<32} {:>9.1f} {:>10.3f} {:>11.3f} {:>7.2f}  {}\n", r.map, double(r.bytes) / 1e6,
               r.median_ms, r.memcpy_ms, r.median_ms / r.memcpy_ms, thesis_col);
  }
}

}  // namespace

std::vector<BakeTiming> measureBakeTimings(const Heightfield& field, int repetitions, const SunState& sun) {
  return bakeRows(field, BakeParams{}, repetitions, sun);
}

void registerBake(CLI::App& root, AppContext& app) {
  auto terrain = std::make_shared<TerrainOptions>();
  auto params = std::make_shared<BakeParams>();
  auto out_dir = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("auto");
  CLI::App* cmd = root.add_subcommand(
      "bake", "Bake the normal map, shadow height, sun and sky visibility and the light map for one sun");
  addTerrainOptions(*cmd, *terrain);
  cmd->add_option("--out-dir", *out_dir,
                  "Directory for normals, light, shadow-height and ao (.png/.pfm, or .tif GeoTIFFs)")
      ->required();
  cmd->add_option("--out-format", *format,
                  "Outputs: tif (GeoTIFFs with the input's geotransform and CRS: RGB8 normals and light, "
                  "16-bit AO, float32 shadow height), png (PNG + PFM), auto (tif when the input is "
                  "georeferenced and GDAL is built in, else png)")
      ->check(CLI::IsMember({"auto", "tif", "png"}))
      ->default_val("auto");
  addBakeParams(*cmd, *params);
  cmd->callback(
      [&app, terrain, params, out_dir, format] { runBake(app, *terrain, *params, *out_dir, *format); });
}

void registerBenchBake(CLI::App& bench, AppContext& app) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "bake",
      "Time the bakes at 1025² and 4097² (or one size or heightmap) against a memcpy of their output");
  addTerrainOptions(*cmd, opt->terrain);
  cmd->add_option("--size", opt->size, "Only this size (the built-in landscape, resampled)");
  cmd->add_option("--repetitions", opt->repetitions, "Runs per map (median)")->default_val(11);
  addBakeParams(*cmd, opt->params);
  cmd->callback([&app, opt] {
    app.loadSettings();
    checkParams(opt->params);
    if (opt->repetitions < 1) throw UsageError("--repetitions: expected >= 1");
    if (opt->size && (*opt->size < 17 || *opt->size > 16385))
      throw UsageError(fmt::format("--size: expected 17..16385, got {}", *opt->size));
    const SunState sun = resolveSun(app, opt->params.sun).state;
    if (!opt->terrain.path.empty()) {  // a heightmap: its own size only
      benchOne(*loadTerrain(app, opt->terrain), opt->params, opt->repetitions, sun, opt->terrain.path);
      return;
    }
    auto base = loadTerrain(app, opt->terrain);  // the built-in landscape
    std::vector<int> sizes = opt->size ? std::vector<int>{*opt->size} : std::vector<int>{1025, 4097};
    for (const int size : sizes) {
      if (size == base->width() && size == base->height())
        benchOne(*base, opt->params, opt->repetitions, sun, "built-in landscape");
      else
        benchOne(resampledHeightfield(*base, size), opt->params, opt->repetitions, sun,
                 fmt::format("built-in landscape, resampled from {}x{}", base->width(), base->height()));
    }
  });
}

}  // namespace krajina::app
