// The scene's command-line options, declared once for every command that draws a scene (render, view,
// bench flight; the sun part also for bake and sky): the sky, the terrain's lighting, the fog and the sun
// (core/sun_source.h). Each option overrides a key of the settings file (docs/settings.md):
//
//   --sky --sky-tier --sun-shape --sun-size --exposure     [sky] model tier sun_shape sun_size_deg exposure
//   --fixed-exposure --no-aerial                           [sky] auto_exposure aerial_perspective (off only)
//   --shadows exact|map|off --no-ao                        [lighting] shadows ambient_occlusion (off only)
//   --lighting per-pixel|lightmap                          [lighting] model
//   --materials vertex|texture|detail|splat                [materials] mode (and the rest of [materials])
//   --splat-cache on|off|auto                              [materials] splat_cache
//   --fog D                                                [fog] density
//   --sea-level M, --no-sea                                (command line only) the sea surface, gl/sea.h
//   --sun-model manual|thesis|spa --date ISO-8601          [sun] model date
//   --lat --lon --site-altitude                            [sun] latitude_deg longitude_deg altitude_m
//   --sun-azimuth --sun-elevation                          [sun] azimuth_deg elevation_deg
//
// The sun's model: --sun-model when given; else the command line's sun options imply it (--sun-azimuth or
// --sun-elevation: manual; --lat, --lon or --site-altitude: spa; --date alone: the settings' model, spa if
// that is manual); else the settings' [sun] model. An option the resolved model does not read is refused
// (UsageError naming it), as is a sun that evaluateSun refuses (the option that set the bad field named).
//
// Use: addSceneOptions at registration (it declares the sun's --sun-azimuth and --sun-elevation too),
// resolveScene once the settings are loaded (it throws
// UsageError), applyScene into each frame's FrameSettings; the viewer may re-evaluate result.sun_source each
// frame (atTimeOfDay + evaluateSun) for its day cycle.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "app.h"
#include "krajina/core/splat_files.h"
#include "krajina/core/sun_source.h"
#include "krajina/gl/renderer.h"
#include "krajina/gl/sky.h"
#include "render_common.h"

namespace krajina::app {

// The splat cache's fill budget per frame in the viewer and bench flight (texels; render fills whole): a
// quarter of the frame's pixels (230400 at 1280×720), so a small frame does not pay a large frame's fill.
inline std::size_t splatCacheBudgetTexels(int width_px, int height_px) {
  return std::max<std::size_t>(1024,
                               std::size_t(std::max(width_px, 1)) * std::size_t(std::max(height_px, 1)) / 4);
}

// [sky] overrides.
struct SkyOptions {
  std::optional<std::string> model, tier, sun_shape;
  std::optional<double> sun_size_deg, exposure;
  bool no_aerial = false;
  bool fixed_exposure = false;
};

// [lighting] overrides: terrain shadows and ambient occlusion.
struct LightingOptions {
  std::optional<std::string> shadows;  // exact (CPU sweep), map (GPU depth pass), off; unset: settings
  bool no_ao = false;
  std::optional<std::string> model;        // --lighting: per-pixel, lightmap; unset: settings
  std::optional<std::string> materials;    // --materials: vertex, texture, detail, splat; unset: settings
  std::optional<std::string> splat_cache;  // --splat-cache: on, off, auto; unset: settings
};

// [sun] overrides.
struct SunSourceOptions {
  std::optional<std::string> model;                               // --sun-model
  std::optional<std::string> date;                                // --date, ISO 8601 with its UTC offset
  std::optional<double> latitude_deg, longitude_deg, altitude_m;  // --lat, --lon, --site-altitude
  std::optional<double> azimuth_deg, elevation_deg;               // --sun-azimuth, --sun-elevation
};

struct SceneOptions {
  SkyOptions sky;
  LightingOptions lighting;
  std::optional<double> fog_density_per_m;  // --fog
  SunSourceOptions sun;
  double sea_level_m = 0.0;  // --sea-level
  bool no_sea = false;       // --no-sea
};

// The settings, then the command line on top.
struct ResolvedSun {
  SunSource source;  // the description (for the day cycle and the JSON sidecars)
  SunState state;    // evaluated
};

struct ResolvedScene {
  gl::SkySettings sky;
  gl::TerrainShadows terrain_shadows = gl::TerrainShadows::Exact;
  bool ambient_occlusion = true;
  MaterialMode materials = MaterialMode::Splat;
  gl::TerrainLightingModel lighting = gl::TerrainLightingModel::PerPixel;
  gl::TerrainMaterialsOptions material_options;  // the rules' lines, the layer set, the splat distances
  std::optional<bool> splat_cache;               // unset: auto, the command's default (splatCacheFor)
  // The splat cache for a command whose default is `command_default` (view, bench flight: on; render: off).
  bool splatCacheFor(bool command_default) const { return splat_cache.value_or(command_default); }
  std::optional<double> fog_density_per_m;  // unset: by the terrain's extent (fogDensity)
  SunSource sun_source;
  SunState sun;
  std::optional<double> sea_level_m = 0.0;  // unset: no sea (--no-sea)
};

// The user's materials from the settings ([materials.layers], splat_map / splat_map_2 / control_map; paths
// relative to the settings file), read and checked; unset where the settings name none. Throws UsageError
// naming the file at fault.
struct MaterialSources {
  std::shared_ptr<const MaterialLayerSet> layers;
  std::shared_ptr<const UserSplatMap> userSplat;
};
MaterialSources loadMaterialSources(const AppContext& app);

// Every scene option above.
void addSceneOptions(CLI::App& cmd, SceneOptions& opt);
// Settings, then the command line; throws UsageError naming the option (or the settings key) at fault.
ResolvedScene resolveScene(const AppContext& app, const SceneOptions& opt);
// Fills sky, terrainShadows, ambientOcclusion, materials, lighting, fogDensity_per_m, aerialDistanceScale
// (first_view.h), sunDirection and (thesis model only: its 12 colours) sunColor; leaves the rest of the frame
// alone.
void applyScene(const ResolvedScene& scene, const Heightfield& field, gl::FrameSettings& fs);
// --fog, else the settings' [fog] density, else the rule for the terrain's extent (fogDensityForExtent).
double fogDensity(const ResolvedScene& scene, const Heightfield& field);
// The renderer's construction options: the settings' skydome detail and rings, and the ambient-occlusion
// bake only when the scene uses it.
// With the terrain: its derived resources (the sky visibility bake) go through app.cache.
gl::RendererOptions rendererOptions(AppContext& app, const ResolvedScene& scene,
                                    const PreparedTerrain* terrain = nullptr);

// A renderer for `terrain` under `scene` (throws InternalError when it cannot be made), and `fs` set up for a
// width×height frame with the scene applied (the camera is the caller's).
std::unique_ptr<gl::Renderer> makeSceneRenderer(AppContext& app, const ResolvedScene& scene,
                                                const PreparedTerrain& terrain, int width, int height,
                                                gl::FrameSettings& fs);

// The parts, for commands that take only some of the options (bake and sky: the sun; sky: the sky).
// model_flag: "--sky" (render, view, bench) or "--model" (the sky command).
void addSkyOptions(CLI::App& cmd, SkyOptions& opt, const std::string& model_flag = "--sky");
void addLightingOptions(CLI::App& cmd, LightingOptions& opt);
void addSunSourceOptions(CLI::App& cmd, SunSourceOptions& opt);
gl::SkySettings resolveSky(const AppContext& app, const SkyOptions& opt);
ResolvedSun resolveSun(const AppContext& app, const SunSourceOptions& opt);
// The real sun over a georeferenced map: when the sun is SPA's and no site is named (neither --lat nor --lon,
// nor the settings' [sun] latitude_deg or longitude_deg), its observer moves from the settings' default site
// to the map's centre (PreparedTerrain::centre, siteCentre) and the sun is evaluated there. Returns
// whether it moved. The commands call it once the terrain is loaded.
bool sunAtTerrainSite(const AppContext& app, const SunSourceOptions& opt,
                      const std::optional<GeoSite>& centre, ResolvedSun& sun);
bool sunAtTerrainSite(const AppContext& app, const SceneOptions& opt, const PreparedTerrain& terrain,
                      ResolvedScene& scene);

// The sun as the sidecars record it: {"model", "azimuth_deg", "elevation_deg"} and, for spa and thesis,
// {"date", "latitude_deg", "longitude_deg"}.
nlohmann::json sunJson(const SunSource& source, const SunState& state);

// What the last frame did with the splat cache: {"used", "bytes", "texels_filled" (since the renderer was
// made), "valid_levels", "first_level"} (gl/splat_cache.h).
nlohmann::json splatCacheJson(const gl::Renderer& renderer, const gl::FrameSettings& fs);

// The renderer's construction options from the settings (the skydome's detail and rings); ambient_occlusion
// false skips the sky-visibility bake (bench sky).
gl::RendererOptions rendererOptions(const AppContext& app, bool ambient_occlusion = true);

}  // namespace krajina::app
