// `--infinite` (infinite_terrain.h).
#include "infinite_terrain.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include <fmt/format.h>

#include "krajina/core/far_field.h"
#include "krajina/core/gdal_tiles.h"
#include "krajina/core/materials.h"
#include "krajina/core/procedural_tiles.h"
#include "krajina/core/shadow_height.h"
#include "krajina/core/sun.h"
#include "krajina/core/tile_bakes.h"
#include "window_maps.h"

namespace krajina::app {

void addInfiniteOptions(CLI::App& cmd, InfiniteOptions& opt) {
  cmd.add_flag("--infinite", opt.enabled,
               "Endless procedural terrain streamed in tiles around the camera (LOD method cdlod; ambient "
               "occlusion baked per tile, shadows over the resident window)");
  cmd.add_flag(
      "--tiles", opt.tiles,
      "Stream the heightmap (any GDAL raster: a mosaic .vrt, a tiled GeoTIFF/COG, or a directory of "
      ".hgt tiles) in tiles around the camera instead of loading it whole, for rasters larger than "
      "memory (LOD method cdlod; ambient occlusion baked per tile, shadows over the resident window)");
  cmd.add_option("--tile-size", opt.tile_samples,
                 "--infinite/--tiles: samples per tile side, 2^n+1 (17..1025)")
      ->default_val(129);
  cmd.add_option("--window-tiles", opt.window_tiles,
                 "--infinite/--tiles: resident window, tiles per side (2..32)")
      ->default_val(16);
  cmd.add_option("--tile-cache-mib", opt.cache_mib, "--infinite/--tiles: the tile cache's memory cap in MiB")
      ->default_val(128)
      ->check(positiveFinite());
  cmd.add_option("--tile-threads", opt.loader_threads, "--infinite/--tiles: tile loader threads (1..16)")
      ->default_val(1);
  cmd.add_option("--tile-upload-mib", opt.upload_mib,
                 "--infinite/--tiles: a window move's texture uploads per frame in MiB (the old window is "
                 "drawn until the new one is uploaded); 0: all in one frame")
      ->default_val(4)
      ->check(CLI::Range(0.0, 4096.0));
  cmd.add_option(
         "--far-field", opt.far_field,
         "--infinite/--tiles: the far field, a coarser window drawn beyond the fine one, at this level "
         "(2^level times the spacing; 0: none)")
      ->default_val(3)
      ->check(CLI::Range(0, 4));
  cmd.add_option("--far-field-tiles", opt.far_field_tiles,
                 "--infinite/--tiles: the far field's window, tiles per side")
      ->default_val(8)
      ->check(CLI::Range(2, 32));
}

namespace {

struct PreparedWindow {
  std::shared_ptr<LodMethod> method;
  SplatMap splat;
  MapTexels colour;
  std::vector<std::vector<std::uint32_t>> colour_levels;  // its mip levels (the upload is rows only)
  std::vector<std::uint8_t> holes;  // --nodata hole: the window's void mask (0 / 255), for the renderer
  bool has_maps = false;
  // Exact shadows: the window's sun visibility swept for `sun` (the last frame's when it was prepared).
  std::shared_ptr<const std::vector<float>> sun_visibility;
  glm::vec3 sun{0.0f};
};

}  // namespace

struct InfiniteTerrain::Impl {
  LodConfig config;
  MaterialRules rules;
  gl::TerrainMaterialsOptions materials;  // rendererOptions()'s, for the far field
  std::mutex mutex;
  std::shared_ptr<const MaterialLayerSet> layers;  // set by attach()
  std::optional<glm::vec3> exact_sun;              // the last frame's sun when it drew exact shadows
};

InfiniteTerrain::~InfiniteTerrain() {
  window_.reset();
}  // its worker first: it reads the cache

namespace {

// --tiles: the heightmap as a GDAL tile source with tiles read `border` samples beyond their edges; the
// terrain options that a streamed raster cannot honour are refused.
std::unique_ptr<GdalTileSource> openRasterTiles(AppContext& app, const TerrainOptions& terrain,
                                                const InfiniteOptions& o, int border, bool warn = true) {
  if (terrain.path.empty())
    throw UsageError("--tiles: streams a heightmap file or a directory of .hgt tiles: give its path");
  if (terrain.format != "auto" && terrain.format != "gdal")
    throw UsageError(fmt::format("--tiles reads through GDAL; --format {} cannot stream", terrain.format));
  if (terrain.flip) throw UsageError("--tiles: --flip is not supported for a streamed raster");
  if (!terrain.raw_size.empty() || terrain.raw_bits)
    throw UsageError("--tiles: RAW heightmaps cannot stream (wrap them in a GDAL .vrt or GeoTIFF)");
  GdalTileOptions g;
  g.samples = o.tile_samples;
  g.border = border;
  g.spacing_m = terrain.spacing_m;
  g.heightScale = terrain.height_scale.value_or(1.0f);
  g.voidHeight_m = terrain.nodata_height_m;
  g.keepVoids = terrain.nodata == "hole";  // each window's mask, drawn as holes
  g.levels = o.far_field + 1;              // the far field's level (without voids: none under hole)
  auto source = openGdalTileSource(terrain.path, g);
  if (!source) throw UsageError(source.error().message);
  if (!app.quiet && warn)
    for (const std::string& warning : (*source)->info().warnings)
      fmt::print(stderr, "warning: {}\n", warning);
  return std::move(*source);
}

}  // namespace

std::unique_ptr<InfiniteTerrain> InfiniteTerrain::create(AppContext& app, const TerrainOptions& terrain,
                                                         const MethodOptions& method,
                                                         const InfiniteOptions& o,
                                                         std::optional<glm::dvec2> camera) {
  if (o.enabled && o.tiles)
    throw UsageError(
        "--infinite and --tiles: the first streams the generator, the second a heightmap; give one");
  if (o.enabled && !terrain.path.empty())
    throw UsageError(
        fmt::format("--infinite: the terrain is the built-in generator's; a heightmap ('{}') "
                    "cannot be given with it (--tiles streams a heightmap)",
                    terrain.path));
  const char* flag = o.tiles ? "--tiles" : "--infinite";
  // The settings' method is for loaded maps: a stream takes cdlod unless --method names another (refused).
  const std::string name = method.method.empty() ? "cdlod" : method.method;
  if (name != "cdlod")
    throw UsageError(fmt::format(
        "{}: method '{}' cannot stream tiles (it draws a static mesh of the whole map, or bakes its "
        "layout for it); use --method cdlod",
        flag, name));
  if (o.tile_samples < 17 || o.tile_samples > 1025 || ((o.tile_samples - 1) & (o.tile_samples - 2)) != 0)
    throw UsageError(fmt::format("--tile-size {}: expected 2^n+1 in 17..1025", o.tile_samples));
  if (o.window_tiles < 2 || o.window_tiles > 32)
    throw UsageError(fmt::format("--window-tiles {}: expected 2..32", o.window_tiles));
  if (std::int64_t(o.window_tiles) * (o.tile_samples - 1) + 1 > kMaxWindowSamples)
    throw UsageError(fmt::format("--window-tiles {} of --tile-size {}: a window of {}² samples; at most {}²",
                                 o.window_tiles, o.tile_samples,
                                 std::int64_t(o.window_tiles) * (o.tile_samples - 1) + 1, kMaxWindowSamples));
  if (const std::int64_t far_side = std::int64_t(o.far_field_tiles) * (o.tile_samples - 1) + 1;
      o.far_field > 0 && far_side > kMaxWindowSamples)
    throw UsageError(
        fmt::format("--far-field-tiles {} of {}² samples: a far window of {}² samples; at most {}²",
                    o.far_field_tiles, o.tile_samples, far_side, kMaxWindowSamples));
  if (o.loader_threads < 1 || o.loader_threads > 16)
    throw UsageError(fmt::format("--tile-threads {}: expected 1..16", o.loader_threads));

  std::unique_ptr<InfiniteTerrain> t(new InfiniteTerrain());
  t->upload_budget_bytes_ = o.upload_mib > 0.0
                                ? std::max<std::size_t>(1, std::size_t(o.upload_mib * 1048576.0))
                                : std::numeric_limits<std::size_t>::max();
  // With AO the fine tiles are read with the bake's border (kSkyVisibilityBorder, cut to 1 after it); the far
  // field draws no AO, so its coarse tiles come from a source of its own with a border of 1 (a coarse tile
  // read with 64 more coarse samples a side would cost a level-3 GDAL read 4^3 times those, and the
  // procedural synthesis ~4× its samples).
  const int border = o.ambient_occlusion ? kSkyVisibilityBorder : 1;
  const bool own_far_source = o.far_field > 0 && border != 1;
  std::shared_ptr<const TileSource> source, far_source;
  int window_tiles = o.window_tiles;
  if (o.tiles) {
    std::unique_ptr<GdalTileSource> raster = openRasterTiles(app, terrain, o, border);
    const GdalMosaicInfo& info = raster->info();
    t->min_height_m_ = info.minHeight_m;
    t->latitude_deg_ = info.latitude_deg;
    t->max_height_m_ = info.maxHeight_m;
    const double spacing = raster->layout().spacing_m;
    t->world_extent_m_ = glm::dvec2(double(info.width - 1) * spacing, double(info.height - 1) * spacing);
    if (info.latitude_deg && info.longitude_deg)  // the whole raster's centre: the real sun's site
      t->prepared_.centre =
          siteCentre({*info.latitude_deg, *info.longitude_deg}, t->world_extent_m_->x, t->world_extent_m_->y);
    const auto cov = raster->coverage(0);
    t->raster_fits_ = cov && cov->x1 <= o.window_tiles && cov->z1 <= o.window_tiles;
    // A raster the window holds: the smallest window that does (cut at the raster's last sample, it is the
    // raster itself).
    if (t->raster_fits_) window_tiles = int(std::max<std::int64_t>(2, std::max(cov->x1, cov->z1)));
    t->window_extent_m_ = double(window_tiles) * raster->layout().tileExtent_m(0);
    if (!camera) camera = 0.5 * *t->world_extent_m_;  // the raster's centre
    source = std::shared_ptr<const TileSource>(std::move(raster));
    if (own_far_source) far_source = openRasterTiles(app, terrain, o, 1, false);
  } else {
    const Settings::Terrain& st = app.settings.terrain;
    ProceduralTerrainOptions p;
    p.seed = terrain.seed ? std::uint64_t(*terrain.seed) : st.seed;
    p.heightRange_m = terrain.height_range_m.value_or(st.height_range_m);
    p.layout.samples = o.tile_samples;
    p.layout.border = border;
    p.layout.spacing_m = terrain.spacing_m ? *terrain.spacing_m : st.spacing_m.value_or(10.0f);
    p.layout.levels = o.far_field + 1;
    auto made = makeProceduralTileSource(p);
    if (!made) throw UsageError("--infinite: " + made.error().message);
    t->max_height_m_ = p.heightRange_m;
    source = std::shared_ptr<const TileSource>(std::move(*made));
    if (own_far_source) {
      p.layout.border = 1;
      auto far = makeProceduralTileSource(p);
      if (!far) throw UsageError("--infinite: " + far.error().message);
      far_source = std::shared_ptr<const TileSource>(std::move(*far));
    }
  }
  if (!far_source) far_source = source;  // before the bakes: the far field draws no AO
  if (o.ambient_occlusion) {             // each tile's sky visibility, baked by the loaders over its border
    auto baked = withSkyVisibility(std::move(source), {kSkyVisibilityBorder, 1, 16});
    if (!baked) throw InternalError(baked.error().message);
    source = std::move(*baked);
    t->ambient_occlusion_ = true;
  }
  if (o.start_at_flight) camera = glm::dvec2(t->flightStart().x, t->flightStart().z);
  if (!camera) camera = glm::dvec2(0.0);

  TileCacheOptions co;
  co.capacityBytes = std::size_t(o.cache_mib * 1048576.0);
  co.threads = o.loader_threads;
  auto cache = TileCache::create(std::move(source), co);
  if (!cache) throw UsageError("--tile-cache-mib: " + cache.error().message);
  t->cache_ = std::move(*cache);

  t->impl_ = std::make_shared<Impl>();
  t->impl_->config = method.config;
  // As a loaded map's (rendererOptions): a georeferenced raster's lines from its latitude.
  t->impl_->rules = t->latitude_deg_ ? rulesForLatitude(*t->latitude_deg_)
                                     : rulesForRelief(t->min_height_m_, t->max_height_m_);
  t->prepared_.error_px = method.error_px > 0 ? method.error_px : app.settings.terrain.error_px;
  t->prepared_.config = method.config;
  t->prepared_.key = {"", ""};  // a window is no resource to share

  // On the window's worker: the window's quadtree and, once a renderer gave the layers, its materials.
  const std::shared_ptr<Impl> impl = t->impl_;
  TileWindow::Prepare prepare = [impl](const WindowContents& w) -> Result<std::shared_ptr<void>> {
    auto made = makeLodMethod("cdlod");
    if (!made) return made.error();
    auto out = std::make_shared<PreparedWindow>();
    out->method = std::shared_ptr<LodMethod>(std::move(*made));
    if (Status s = out->method->build(*w.field, impl->config); !s) return s.error();
    if (w.voids) out->holes = *w.voids;
    std::shared_ptr<const MaterialLayerSet> layers;
    std::optional<glm::vec3> sun;
    {
      const std::lock_guard lock(impl->mutex);
      layers = impl->layers;
      sun = impl->exact_sun;
    }
    if (sun) {  // the exact sweep over the window, for the last frame's sun (the relighter's parameters)
      const SunAngles angles = anglesFromDirection(*sun);
      SunShadowParams sp;
      sp.sunAzimuth_deg = angles.azimuth_deg;
      sp.sunElevation_deg = angles.elevation_deg;
      sp.threads = 1;
      auto visibility = std::make_shared<std::vector<float>>(w.field->sampleCount());
      if (computeSunShadows(*w.field, sp, {{}, *visibility})) {
        out->sun_visibility = std::move(visibility);
        out->sun = *sun;
      }
    }
    if (layers) {
      makeWindowMaps(*out, *w.field, impl->rules, *layers, w.origin_m);
    }
    return std::shared_ptr<void>(std::move(out));
  };
  TileWindowOptions wo;
  wo.tiles = window_tiles;
  wo.prefetch = 1;
  auto window = TileWindow::create(*t->cache_, wo, std::move(prepare));
  if (!window)
    throw UsageError(
        "--window-tiles: " + window.error().message +
        (t->ambient_occlusion_
             ? " (each tile holds its sky visibility too, 2 bytes a sample: a larger --tile-cache-mib or "
               "--no-ao)"
             : ""));
  t->window_ = std::move(*window);
  const auto t0 = std::chrono::steady_clock::now();
  t->fillAt(*camera);
  // The far field, where there is an edge to draw beyond (a raster the window holds has none) and no holes.
  if (o.far_field > 0 && !t->raster_fits_ && terrain.nodata != "hole")
    t->far_ = FarFieldStream::create(far_source, o.far_field, o.far_field_tiles, window_tiles, method.config,
                                     *camera);
  t->prepared_.load_ms = msSince(t0);
  return t;
}

void InfiniteTerrain::fillAt(glm::dvec2 world) {
  // A tile that fails to load is the raster's fault (a source unreadable midway), not krajina's.
  if (Status s = window_->fill(world); !s) throw UsageError(s.error().message);
  shown_ = window_->current();
  prepared_.field = shown_.field;
  prepared_.method = std::static_pointer_cast<PreparedWindow>(shown_.prepared)->method;
  prepared_.holes = shown_.voids;
}

glm::dvec3 InfiniteTerrain::flightStart() const {
  if (!world_extent_m_) return {0.0, 1.2 * double(max_height_m_), 0.0};
  const double relief = std::max(1.0, double(max_height_m_ - min_height_m_));
  // Half a window in from the west edge: the window (which stays over the raster) moves from the start.
  return {std::min(0.5 * window_extent_m_, 0.5 * world_extent_m_->x), double(max_height_m_) + 0.15 * relief,
          0.5 * world_extent_m_->y};
}

Camera InfiniteTerrain::toLocal(Camera c) const {
  c.position_m.x -= origin_m().x;
  c.position_m.z -= origin_m().y;
  return c;
}

float InfiniteTerrain::heightAt(glm::dvec2 world) const {
  const glm::dvec2 local = world - origin_m();
  return prepared_.field->sampleBilinear(float(local.x), float(local.y));
}

std::optional<glm::dvec2> InfiniteTerrain::startXZ(const CameraOptions& camera) {
  const auto p = parseCameraPosition(camera.position);
  return p ? std::optional(glm::dvec2(p->x, p->z)) : std::nullopt;
}

Camera InfiniteTerrain::startCamera(const AppContext& app, const CameraOptions& opt) const {
  Camera cam = resolveCamera(app, opt, *prepared_.field);
  if (world_extent_m_) {  // --tiles: the first view of the window, in world coordinates
    if (opt.position.empty()) cam.position_m += glm::dvec3(origin_m().x, 0.0, origin_m().y);
    return cam;
  }
  if (opt.position.empty()) cam.position_m = {0.0, double(heightAt({0.0, 0.0})) + 400.0, 0.0};
  if (!opt.yaw_deg) cam.yaw_deg = 90.0;
  if (!opt.pitch_deg) cam.pitch_deg = -15.0;
  return cam;
}

void InfiniteTerrain::adjustFrame(const ResolvedScene& scene, gl::FrameSettings& fs) const {
  fs.ambientOcclusion = fs.ambientOcclusion && ambient_occlusion_;
  if (raster_fits_) return;  // no window edge to hide: the map's own fog and aerial perspective
  fs.aerialDistanceScale = 1.0;
  const double edge_m =
      far_ ? far_->edge_m()
           : std::max(1.0, double(window_->samplesPerSide() / (cache_->layout().samples - 1)) / 2.0 - 1.0) *
                 window_->tileExtent_m();
  if (!scene.fog_density_per_m) fs.fogDensity_per_m = farFieldFogDensity(edge_m);
}

gl::RendererOptions InfiniteTerrain::rendererOptions(AppContext& app, const ResolvedScene& scene) const {
  gl::RendererOptions o = app::rendererOptions(app, scene, nullptr);
  o.ambientOcclusion = ambient_occlusion_ && shown_.skyVisibility;
  o.skyVisibility = o.ambientOcclusion ? shown_.skyVisibility : nullptr;
  o.materials.holes = prepared_.holes;     // --nodata hole: the first window's mask (the holes programs)
  o.materials.worldOrigin_m = origin_m();  // the materials are the world's: a window move shifts nothing
  MaterialRules rules = impl_->rules;
  if (o.materials.rules) rules.seed = o.materials.rules->seed;
  if (app.settings.materials.snow_line_m) rules.snowLine_m = *app.settings.materials.snow_line_m;
  if (app.settings.materials.tree_line_m) rules.treeLine_m = *app.settings.materials.tree_line_m;
  impl_->rules = rules;  // the windows to come are coloured by the same rules
  o.materials.rules = rules;
  impl_->materials = o.materials;
  return o;
}

void InfiniteTerrain::attach(gl::Renderer& renderer) {
  renderer.reserveStaging();  // the next window's textures, before the first move (not in its frame)
  {
    const std::lock_guard lock(impl_->mutex);
    impl_->layers = renderer.materials().layers();
  }
  attachFarField(renderer);
}

void InfiniteTerrain::attachFarField(gl::Renderer& renderer) {
  if (far_) far_->attach(renderer, impl_->materials);
}

void InfiniteTerrain::prepareFrame(const Camera& world_camera, int width_px, int height_px) {
  if (far_)
    far_->prepareFrame(world_camera, origin_m(), *prepared_.field, width_px, height_px, prepared_.error_px);
}

void InfiniteTerrain::stage(WindowContents w, gl::Renderer& renderer) {
  auto p = std::static_pointer_cast<PreparedWindow>(w.prepared);
  if (!p->has_maps) {  // prepared before attach(): made here, once
    makeWindowMaps(*p, *w.field, impl_->rules, *renderer.materials().layers(), w.origin_m);
  }
  if (Status s = renderer.stageTerrain(*w.field, std::move(p->splat), std::move(p->colour), w.origin_m,
                                       std::move(p->holes), std::move(p->colour_levels),
                                       {w.skyVisibility, p->sun_visibility, p->sun});
      !s)
    throw InternalError(fmt::format("{}: {}", world_extent_m_ ? "--tiles" : "--infinite", s.error().message));
  staged_ = std::move(w);
}

bool InfiniteTerrain::update(glm::dvec3 camera, gl::Renderer& renderer) {
  last_upload_bytes_ = 0;
  if (const auto& frame = renderer.lighting().lastFrame()) {  // the sun the next window is swept for
    const std::lock_guard lock(impl_->mutex);
    impl_->exact_sun =
        frame->shadows == gl::TerrainShadows::Exact ? std::optional(frame->sunDirection) : std::nullopt;
  }
  if (window_->update({camera.x, camera.z})) {
    if (staged_)
      queued_ = window_->current();  // uploads after the one in progress (a newer one replaces it)
    else
      stage(window_->current(), renderer);
  }
  // The far field uploads in the frames the fine window leaves free: one budget a frame.
  if (far_) last_upload_bytes_ += far_->update({camera.x, camera.z}, upload_budget_bytes_, !staged_);
  if (!staged_) return false;
  const std::size_t before = renderer.stagedBytesLeft();
  const bool done = renderer.uploadStaged(upload_budget_bytes_);
  last_upload_bytes_ += before - renderer.stagedBytesLeft();
  if (!done) return false;
  shown_ = std::move(*staged_);
  staged_.reset();
  prepared_.field = shown_.field;
  prepared_.method = std::static_pointer_cast<PreparedWindow>(shown_.prepared)->method;
  prepared_.holes = shown_.voids;
  if (queued_) {
    stage(std::move(*queued_), renderer);
    queued_.reset();
  }
  return true;
}

std::string InfiniteTerrain::describe() const {
  const TileLayout& l = cache_->layout();
  return fmt::format("{}; tiles {}² samples ({:.2f} km), window {}×{} tiles, cache cap {:.0f} MiB",
                     cache_->source().name(), l.samples, l.tileExtent_m(0) / 1000.0,
                     window_->samplesPerSide() / (l.samples - 1), window_->samplesPerSide() / (l.samples - 1),
                     double(cache_->capacityBytes()) / 1048576.0) +
         (far_ ? "; " + far_->describe() : std::string("; no far field"));
}

}  // namespace krajina::app
