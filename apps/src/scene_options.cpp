// The scene's options (scene_options.h). Sections: [registration] [sky and lighting] [sun] [scene]
#include "scene_options.h"

#include <algorithm>
#include <cassert>
#include <filesystem>
#include <span>
#include <vector>

#include <fmt/format.h>

#include "krajina/core/first_view.h"
#include "krajina/core/splat_files.h"
#include "krajina/gl/splat_cache.h"

namespace krajina::app {
namespace {

CLI::Validator oneOf(std::span<const std::string_view> names) {
  return CLI::IsMember(std::vector<std::string>(names.begin(), names.end()));
}

constexpr std::span<const std::string_view> kShadowsNames = Settings::Lighting::kShadowsNames;

gl::TerrainShadows parseShadows(std::string_view name) {
  const auto named = std::find(kShadowsNames.begin(), kShadowsNames.end(), name);
  assert(named != kShadowsNames.end());  // the option's check, or the settings reader's
  return gl::TerrainShadows(named - kShadowsNames.begin());
}

}  // namespace

// [registration] ---------------------------------------------------------------------------------------

void addSkyOptions(CLI::App& cmd, SkyOptions& opt, const std::string& model_flag) {
  cmd.add_option(model_flag, opt.model, "Sky model: gradient, thesis1, thesis2, thesis3, physical")
      ->check(oneOf(skyModelNames()));
  cmd.add_option("--sky-tier", opt.tier,
                 "How the sky is drawn: auto, vertex (dome), pixel, box (vertex-coloured skybox), cubemap")
      ->check(oneOf(skyTierNames()));
  cmd.add_option("--sun-shape", opt.sun_shape, "Sun: quad (textured sprite), disc, sphere, none")
      ->check(oneOf(sunShapeNames()));
  cmd.add_option("--sun-size", opt.sun_size_deg, "Drawn sun's angular diameter in degrees (real: 0.533)")
      ->check(finiteRange(1e-3, 30));
  cmd.add_option("--exposure", opt.exposure, "Exposure before the tone curve")->check(finiteRange(1e-6, 1e6));
  cmd.add_flag("--fixed-exposure", opt.fixed_exposure,
               "Physical sky: do not adjust the exposure to the sun (--exposure alone)");
  cmd.add_flag("--no-aerial", opt.no_aerial, "Physical sky: no aerial perspective over the terrain");
}

void addLightingOptions(CLI::App& cmd, LightingOptions& opt) {
  cmd.add_option("--shadows", opt.shadows,
                 "Terrain shadows: exact (CPU running-maximum sweep, soft), map (GPU shadow map), off "
                 "(default: settings [lighting] shadows, exact)")
      ->check(oneOf(kShadowsNames));
  cmd.add_flag("--no-ao", opt.no_ao, "No ambient occlusion (sky visibility) on the sky light");
  cmd.add_option("--lighting", opt.model,
                 "Terrain lighting: per-pixel, lightmap (the baked Phong light map, the thesis's method) "
                 "(default: settings [lighting] model, per-pixel)")
      ->check(oneOf(Settings::Lighting::kModelNames));
  cmd.add_option("--materials", opt.materials,
                 "Terrain colouring: vertex, texture (colour map), detail (colour map x detail texture), "
                 "splat (texture splatting) (default: settings [materials] mode, splat)")
      ->check(oneOf(kMaterialModeNames));
  cmd.add_option(
         "--splat-cache", opt.splat_cache,
         "splat: read the layers' blend from a texture-space cache around the camera (gl/splat_cache.h) "
         "instead of per pixel: on, off, auto (on for view and bench flight, off for render) "
         "(default: settings [materials] splat_cache, auto)")
      ->check(oneOf(Settings::Materials::kSplatCacheNames));
}

void addSunSourceOptions(CLI::App& cmd, SunSourceOptions& opt) {
  cmd.add_option("--sun-model", opt.model,
                 "Sun: manual (--sun-azimuth, --sun-elevation), thesis (the thesis's circle at --date's "
                 "time of day), spa (the real sun, NREL SPA, for --date at --lat, --lon); default: settings, "
                 "else implied by the sun options given")
      ->check(oneOf(sunModelNames()));
  cmd.add_option("--date", opt.date, "Local time with its UTC offset, ISO 8601: 2026-06-21T10:00:00+02:00");
  cmd.add_option("--lat", opt.latitude_deg, "Observer's latitude in degrees, north positive (spa)");
  cmd.add_option("--lon", opt.longitude_deg, "Observer's longitude in degrees, east positive (spa)");
  cmd.add_option("--site-altitude", opt.altitude_m, "Observer above sea level in metres, -1000..9000 (spa)");
  addSunOptions(cmd, opt.azimuth_deg, opt.elevation_deg);
}

void addSceneOptions(CLI::App& cmd, SceneOptions& opt) {
  addSkyOptions(cmd, opt.sky);
  addLightingOptions(cmd, opt.lighting);
  cmd.add_option(
         "--fog", opt.fog_density_per_m,
         "Height fog density per metre, 0 = none (default: settings [fog] density, else 0.8 / the map's "
         "longer extent)")
      ->check(finiteRange(0, 1));
  addSunSourceOptions(cmd, opt.sun);
  cmd.add_option("--sea-level", opt.sea_level_m,
                 "Sea surface height in metres, drawn where the terrain lies below it (default 0)")
      ->check(finiteRange(-12000, 9000));
  cmd.add_flag("--no-sea", opt.no_sea, "No sea surface (terrain below sea level is drawn as land)");
}

// [sky and lighting] -----------------------------------------------------------------------------------

gl::SkySettings resolveSky(const AppContext& app, const SkyOptions& opt) {
  const Settings::Sky& s = app.settings.sky;
  gl::SkySettings out;
  // The settings file's values were checked when it was read, the command line's by CLI11.
  out.model = parseSkyModel(opt.model.value_or(s.model)).value_or(SkyModel::Physical);
  out.tier = parseSkyTier(opt.tier.value_or(s.tier)).value_or(SkyTier::Auto);
  out.sunShape = parseSunShape(opt.sun_shape.value_or(s.sun_shape)).value_or(SunShape::Quad);
  out.sunSize_deg = opt.sun_size_deg.value_or(s.sun_size_deg);
  out.exposure = opt.exposure.value_or(s.exposure);
  out.autoExposure = s.auto_exposure && !opt.fixed_exposure;
  out.aerialPerspective = s.aerial_perspective && !opt.no_aerial;
  return out;
}

gl::RendererOptions rendererOptions(const AppContext& app, bool ambient_occlusion) {
  gl::RendererOptions o;
  o.ambientOcclusion = ambient_occlusion;
  o.skyDetail = app.settings.sky.detail;
  o.skyRings = app.settings.sky.rings;
  return o;
}

gl::RendererOptions rendererOptions(AppContext& app, const ResolvedScene& scene,
                                    const PreparedTerrain* terrain) {
  gl::RendererOptions o = rendererOptions(app, scene.ambient_occlusion);
  o.materials = scene.material_options;
  // The built-in landscape has no site: its heights are the generator's range, so its lines are set in it
  // (rulesForRelief); a georeferenced DEM takes its own latitude's lines rather than the sun's site's. Lines
  // the settings name win.
  const Settings::Materials& m = app.settings.materials;
  const auto named = [&](MaterialRules r) {
    r.seed = o.materials.rules->seed;
    if (m.snow_line_m) r.snowLine_m = *m.snow_line_m;
    if (m.tree_line_m) r.treeLine_m = *m.tree_line_m;
    return r;
  };
  if (terrain && terrain->key.id == "procedural")
    o.materials.rules = named(rulesForRelief(terrain->field->minHeight(), terrain->field->maxHeight()));
  else if (terrain && terrain->site)
    o.materials.rules = named(rulesForLatitude(terrain->site->latitude_deg));
  if (terrain) {
    o.cache = &app.cache;
    o.terrain = terrain->key;
    o.materials.holes = terrain->holes;
  }
  return o;
}

std::unique_ptr<gl::Renderer> makeSceneRenderer(AppContext& app, const ResolvedScene& scene,
                                                const PreparedTerrain& terrain, int width, int height,
                                                gl::FrameSettings& fs) {
  auto renderer =
      gl::Renderer::create(*terrain.field, *terrain.method, rendererOptions(app, scene, &terrain));
  if (!renderer) throw InternalError(renderer.error().message);
  fs.width_px = width;
  fs.height_px = height;
  applyScene(scene, *terrain.field, fs);
  return std::move(*renderer);
}

// [sun] ------------------------------------------------------------------------------------------------

namespace {

// One command-line sun option: whether it was given, which models read it, and the SunSource field it sets
// (the name validateSunSource's messages start with).
struct SunFlag {
  const char* option;
  bool given;
  std::vector<SunModel> read_by;
  std::string_view field;
  bool readBy(SunModel model) const {
    return std::find(read_by.begin(), read_by.end(), model) != read_by.end();
  }
};

std::vector<SunFlag> sunFlags(const SunSourceOptions& o) {
  using enum SunModel;
  return {{"--sun-azimuth", o.azimuth_deg.has_value(), {Manual}, "azimuth_deg"},
          {"--sun-elevation", o.elevation_deg.has_value(), {Manual}, "elevation_deg"},
          {"--date", o.date.has_value(), {Thesis, Spa}, "time"},
          {"--lat", o.latitude_deg.has_value(), {Spa}, "latitude_deg"},
          {"--lon", o.longitude_deg.has_value(), {Spa}, "longitude_deg"},
          {"--site-altitude", o.altitude_m.has_value(), {Spa}, "altitude_m"}};
}

// Without --sun-model: the options given pick the model (scene_options.h), else the settings' model.
SunModel impliedModel(const std::vector<SunFlag>& flags, SunModel settings_model) {
  const SunFlag* manual = nullptr;  // the first given option of each kind, for the message
  const SunFlag* spa = nullptr;     // --date included
  bool site = false;                // --lat, --lon, --site-altitude: only SPA reads them
  for (const SunFlag& f : flags) {
    if (!f.given) continue;
    if (f.readBy(SunModel::Manual) && !manual) manual = &f;
    if (f.readBy(SunModel::Spa) && !spa) spa = &f;
    site |= f.read_by == std::vector{SunModel::Spa};
  }
  if (manual && spa) {
    throw UsageError(fmt::format("{} and {}: options of two sun models; choose one with --sun-model",
                                 manual->option, spa->option));
  }
  if (manual) return SunModel::Manual;
  if (site || (spa && settings_model == SunModel::Manual)) return SunModel::Spa;
  return settings_model;
}

}  // namespace

ResolvedSun resolveSun(const AppContext& app, const SunSourceOptions& opt) {
  // The settings' [sun] was checked when it was read (under its model and SPA's).
  SunSource source = orUsageError(sunSource(app.settings.sun));
  const std::vector<SunFlag> flags = sunFlags(opt);
  source.model = opt.model ? parseSunModel(*opt.model).value_or(SunModel::Manual)  // CLI11 checked the name
                           : impliedModel(flags, source.model);
  for (const SunFlag& f : flags) {
    if (!f.given || f.readBy(source.model)) continue;
    std::string readers;
    for (SunModel m : f.read_by) readers += (readers.empty() ? "" : " or ") + std::string(sunModelName(m));
    throw UsageError(fmt::format("{}: read only by --sun-model {}, but the sun model is {}", f.option,
                                 readers, sunModelName(source.model)));
  }
  if (opt.date) {
    auto time = parseDateTime(*opt.date);
    if (!time) throw UsageError("--date: " + time.error().message);
    source.time = *time;
  }
  source.azimuth_deg = opt.azimuth_deg.value_or(source.azimuth_deg);
  source.elevation_deg = opt.elevation_deg.value_or(source.elevation_deg);
  source.latitude_deg = opt.latitude_deg.value_or(source.latitude_deg);
  source.longitude_deg = opt.longitude_deg.value_or(source.longitude_deg);
  source.altitude_m = opt.altitude_m.value_or(source.altitude_m);

  Result<SunState> state = evaluateSun(source);
  if (!state) {
    // Name the option that set the field the message starts with; else it came from the settings.
    const std::string& message = state.error().message;
    for (const SunFlag& f : flags)
      if (f.given && message.starts_with(f.field)) throw UsageError(fmt::format("{}: {}", f.option, message));
    throw UsageError(fmt::format("{}: [sun]: {}", app.config_path, message));
  }
  return {source, *state};
}

bool sunAtTerrainSite(const AppContext& app, const SunSourceOptions& opt,
                      const std::optional<GeoSite>& centre, ResolvedSun& sun) {
  if (!centre || sun.source.model != SunModel::Spa || opt.latitude_deg || opt.longitude_deg ||
      app.settings.sun.site_given)
    return false;
  SunSource source = sun.source;
  source.latitude_deg = centre->latitude_deg;
  source.longitude_deg = centre->longitude_deg;
  Result<SunState> state = evaluateSun(source);
  // The date was accepted at the default site; a site in range cannot make SPA refuse it.
  if (!state) throw UsageError(fmt::format("the real sun at the terrain's site: {}", state.error().message));
  sun = {source, *state};
  return true;
}

bool sunAtTerrainSite(const AppContext& app, const SceneOptions& opt, const PreparedTerrain& terrain,
                      ResolvedScene& scene) {
  ResolvedSun sun{scene.sun_source, scene.sun};
  if (!sunAtTerrainSite(app, opt.sun, terrain.centre, sun)) return false;
  scene.sun_source = sun.source;
  scene.sun = sun.state;
  return true;
}

nlohmann::json sunJson(const SunSource& source, const SunState& state) {
  nlohmann::json j = {{"model", std::string(sunModelName(source.model))},
                      {"azimuth_deg", state.azimuth_deg},
                      {"elevation_deg", state.elevation_deg}};
  if (source.model != SunModel::Manual) {
    j["date"] = formatDateTime(source.time);
    j["latitude_deg"] = source.latitude_deg;
    j["longitude_deg"] = source.longitude_deg;
  }
  return j;
}

// [materials] ------------------------------------------------------------------------------------------

namespace {

// A path from the settings file: relative ones from the file's directory (not the working directory's).
std::string fromSettingsFile(const AppContext& app, const std::string& path) {
  const std::filesystem::path p(path);
  if (path.empty() || p.is_absolute() || app.config_path.empty()) return path;
  const std::filesystem::path dir = std::filesystem::path(app.config_path).parent_path();
  return dir.empty() ? path : (dir / p).string();
}

// The settings were checked when read (names, ranges), the command line by CLI11.
void resolveMaterials(const AppContext& app, const LightingOptions& opt, ResolvedScene& scene) {
  const Settings::Materials& m = app.settings.materials;
  scene.materials = parseMaterialMode(opt.materials.value_or(m.mode)).value_or(MaterialMode::Splat);
  const std::string cache = opt.splat_cache.value_or(m.splat_cache);
  scene.splat_cache = cache == "auto" ? std::nullopt : std::optional<bool>(cache == "on");
  scene.lighting = opt.model.value_or(app.settings.lighting.model) == "lightmap"
                       ? gl::TerrainLightingModel::LightMap
                       : gl::TerrainLightingModel::PerPixel;
  gl::TerrainMaterialsOptions& o = scene.material_options;
  // The lines from the site's latitude (the sun's observer: settings [sun] latitude_deg or --lat).
  MaterialRules rules = rulesForLatitude(scene.sun_source.latitude_deg);
  if (m.snow_line_m) rules.snowLine_m = *m.snow_line_m;
  if (m.tree_line_m) rules.treeLine_m = *m.tree_line_m;
  rules.seed = std::uint32_t(m.seed);
  o.rules = rules;
  o.seed = std::uint32_t(m.seed);
  o.layerSize = m.layer_size;
  o.splatNear_m = m.splat_near_m;
  o.splatFar_m = m.splat_far_m;
  const MaterialSources sources = loadMaterialSources(app);
  o.layers = sources.layers;
  o.userSplat = sources.userSplat;
}

}  // namespace

MaterialSources loadMaterialSources(const AppContext& app) {
  const Settings::Materials& m = app.settings.materials;
  MaterialSources out;
  // Read here, so a bad file is the command's bad input (exit 2) before any rendering.
  std::array<LayerFiles, kMaterialLayers> files;
  bool any = false;
  for (int l = 0; l < kMaterialLayers; ++l) {
    files[std::size_t(l)].path = fromSettingsFile(app, m.layers[std::size_t(l)]);
    any = any || !files[std::size_t(l)].path.empty();
  }
  if (any) {
    auto set = synthesizeLayerSet(m.layer_size, std::uint32_t(m.seed));
    if (!set) throw UsageError(set.error().message);
    if (Status loaded = loadLayerFiles(*set, files); !loaded) throw UsageError(loaded.error().message);
    out.layers = std::make_shared<const MaterialLayerSet>(std::move(*set));
  }
  if (!m.splat_map.empty() || !m.control_map.empty()) {
    auto user = m.control_map.empty() ? loadSplatWeights(fromSettingsFile(app, m.splat_map),
                                                         fromSettingsFile(app, m.splat_map_2))
                                      : loadControlMap(fromSettingsFile(app, m.control_map));
    if (!user) throw UsageError(user.error().message);
    out.userSplat = std::make_shared<const UserSplatMap>(std::move(*user));
  }
  return out;
}

// [scene] ----------------------------------------------------------------------------------------------

ResolvedScene resolveScene(const AppContext& app, const SceneOptions& opt) {
  ResolvedScene scene;
  scene.sky = resolveSky(app, opt.sky);
  scene.terrain_shadows = parseShadows(opt.lighting.shadows.value_or(app.settings.lighting.shadows));
  scene.ambient_occlusion = app.settings.lighting.ambient_occlusion && !opt.lighting.no_ao;
  scene.fog_density_per_m = opt.fog_density_per_m ? opt.fog_density_per_m : app.settings.fog.density;
  if (opt.no_sea) {
    scene.sea_level_m.reset();
  } else {
    scene.sea_level_m = opt.sea_level_m;
  }
  const ResolvedSun sun = resolveSun(app, opt.sun);
  scene.sun_source = sun.source;
  scene.sun = sun.state;
  resolveMaterials(app, opt.lighting, scene);
  return scene;
}

nlohmann::json splatCacheJson(const gl::Renderer& renderer, const gl::FrameSettings& fs) {
  const gl::SplatCache* c = renderer.splatCache();
  const bool used = fs.materials == MaterialMode::Splat && fs.splatCache && c != nullptr;
  return {{"used", used},
          {"bytes", c ? c->gpuBytes() : 0},
          {"texels_filled", c ? c->stats().totalTexels : 0},
          {"valid_levels", used ? c->stats().validLevels : 0},
          {"first_level", used ? c->stats().firstLevel : 0}};
}

double fogDensity(const ResolvedScene& scene, const Heightfield& field) {
  return scene.fog_density_per_m.value_or(fogDensityForExtent(field));
}

void applyScene(const ResolvedScene& scene, const Heightfield& field, gl::FrameSettings& fs) {
  fs.sky = scene.sky;
  fs.terrainShadows = scene.terrain_shadows;
  fs.ambientOcclusion = scene.ambient_occlusion;
  fs.materials = scene.materials;
  fs.lighting = scene.lighting;
  fs.fogDensity_per_m = fogDensity(scene, field);
  fs.aerialDistanceScale = aerialDistanceScaleForExtent(field);
  fs.seaLevel_m = scene.sea_level_m;
  fs.sunDirection = scene.sun.direction;
  // Only the thesis's sun has a colour of its own (its 12); the others leave the sky model its sunlight.
  fs.sunColor = scene.sun_source.model == SunModel::Thesis ? std::optional(scene.sun.color) : std::nullopt;
}

}  // namespace krajina::app
