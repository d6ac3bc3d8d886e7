// `krajina bench flight`: the thesis's automatic camera (chapter 4) flown headless; one CSV row per frame and
// a summary. Frame time is wall time from the start of LOD selection to glFinish, so it includes the GPU (or,
// on llvmpipe, the CPU rasteriser).
#include <algorithm>
#include <numeric>
#include <optional>
#include <thread>

#include <glm/matrix.hpp>

#include <epoxy/gl.h>
#include <fmt/format.h>

#include "infinite_terrain.h"
#include "krajina/core/clipmap.h"
#include "krajina/core/first_view.h"
#include "krajina/core/lod_checks.h"
#include "krajina/core/rings.h"
#include "krajina/core/sun.h"
#include "krajina/core/views.h"
#include "krajina/gl/context.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"
#include "krajina/gl/splat_cache.h"
#include "render_common.h"
#include "scene_options.h"

namespace krajina::app {
namespace {

struct FlightOptions {
  TerrainOptions terrain;
  MethodOptions method;
  int frames = 300;
  std::string size = "1024x768";  // the thesis's resolution
  std::string csv;
  SceneOptions scene;
  double sun_step_deg =
      0.0;                // the sun's azimuth moves this much per frame (relighting off the render thread)
  std::string path;       // "auto" (the thesis's camera), "straight"; empty: auto, straight with --infinite
  double speed_m = 20.0;  // straight: metres per frame
  double fps = 0.0;       // > 0: each frame is padded to 1/fps s (after it is timed), as a display's would be
  bool pass_times = false;  // time every pass apart (gl::FrameSettings::timePasses)
  InfiniteOptions infinite;
  std::optional<std::size_t>
      splat_cache_budget;  // texels a frame; 0: every level at once; unset: by the size
  CameraOptions camera;    // --path still: the view (render's first view, --camera, --yaw, --pitch, --fov)
};

// The straight path: east at a constant height and heading, 12° down. Over a finite map from 5 % to 95 % of
// its width along its middle row, 15 % of its relief above its highest point; over a streamed terrain
// (--infinite, --tiles) from its flightStart() at speed_m a frame.
Camera straightCamera(const FlightOptions& o, const Heightfield& field, int frame,
                      const glm::dvec3* stream_start) {
  Camera c;
  c.yaw_deg = 90.0;
  c.pitch_deg = -12.0;
  if (stream_start) {
    c.position_m = *stream_start + glm::dvec3(double(frame) * o.speed_m, 0.0, 0.0);
    return c;
  }
  const double t = o.frames > 1 ? double(frame) / double(o.frames - 1) : 0.0;
  const double relief = std::max(1.0, double(field.maxHeight() - field.minHeight()));
  c.position_m = {(0.05 + 0.9 * t) * field.extentX(), double(field.maxHeight()) + 0.15 * relief,
                  0.5 * field.extentZ()};
  return c;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p * double(v.size() - 1);
  const std::size_t k = std::size_t(pos);
  const double f = pos - double(k);
  return k + 1 < v.size() ? v[k] * (1 - f) + v[k + 1] * f : v[k];
}

void runFlight(AppContext& app, const FlightOptions& o) {
  app.loadSettings();
  if (o.frames < 1 || o.frames > 1000000) throw UsageError("--frames: expected 1..1000000");
  const auto [w, h] = parseSize(o.size, "--size");
  ResolvedScene scene = resolveScene(app, o.scene);
  if (!o.csv.empty()) checkOutput(o.csv);
  if (!o.path.empty() && o.path != "auto" && o.path != "straight" && o.path != "still")
    throw UsageError(fmt::format("--path '{}': expected auto, straight or still", o.path));
  if (o.infinite.streams() && o.path == "still")
    throw UsageError("--path still: a streamed terrain (--infinite, --tiles) flies --path straight");
  const bool still = o.path == "still";
  if (!still && (!o.camera.position.empty() || o.camera.yaw_deg || o.camera.pitch_deg || o.camera.fov_deg))
    throw UsageError("--camera, --yaw, --pitch, --fov: the view of --path still");
  if (o.infinite.streams() && o.path == "auto")
    throw UsageError(
        "--path auto: the automatic camera circles a finite map; a streamed terrain (--infinite, --tiles) "
        "flies --path straight");
  const bool straight = o.infinite.streams() || o.path == "straight";
  auto ctx = gl::HeadlessContext::create();
  if (!ctx) throw InternalError(ctx.error().message);
  std::unique_ptr<InfiniteTerrain> infinite;
  PreparedTerrain terrain;
  if (o.infinite.streams()) {
    InfiniteOptions io = o.infinite;
    io.start_at_flight = true;
    io.ambient_occlusion = scene.ambient_occlusion;  // the tiles' bakes
    infinite = InfiniteTerrain::create(app, o.terrain, o.method, io, std::nullopt);
    terrain = infinite->prepared();
  } else {
    terrain = prepareTerrain(app, o.terrain, o.method, w, h);
  }
  sunAtTerrainSite(app, o.scene, terrain, scene);
  const glm::dvec3 stream_start = infinite ? infinite->flightStart() : glm::dvec3(0.0);
  // The world camera of frame f (the streamed terrain's window moves under it).
  const Camera still_camera = still ? resolveCamera(app, o.camera, *terrain.field) : Camera{};
  const auto camera_at = [&](int f) {
    if (still) return still_camera;
    return straight ? straightCamera(o, *terrain.field, f, infinite ? &stream_start : nullptr)
                    : flightCamera(*terrain.field, f, o.frames);
  };
  if (const std::string line = lodGuaranteeLine(terrain, View::fromCamera(camera_at(0), w, h));
      !line.empty() && !app.quiet)
    fmt::print("{}\n", line);
  gl::FrameSettings fs;
  std::unique_ptr<gl::Renderer> renderer;
  if (infinite) {
    auto made = gl::Renderer::create(*terrain.field, *terrain.method, infinite->rendererOptions(app, scene));
    if (!made) throw InternalError(made.error().message);
    renderer = std::move(*made);
    infinite->attach(*renderer);
    fs.width_px = w;
    fs.height_px = h;
    applyScene(scene, *terrain.field, fs);
    infinite->adjustFrame(scene, fs);
  } else {
    renderer = makeSceneRenderer(app, scene, terrain, w, h, fs);
  }
  fs.splatCache = scene.splatCacheFor(true);
  fs.splatCacheBudget_texels = o.splat_cache_budget.value_or(splatCacheBudgetTexels(w, h));
  std::vector<double> cache_texels;    // filled per frame
  std::size_t cache_start_texels = 0;  // by the warm-up frame
  gl::RenderTarget target(w, h);
  std::vector<bool> moved_at;
  std::vector<double> move_ms_all;  // the render thread's part of each window move (its last upload slice)
  std::vector<double> upload_ms;    // the render thread's update() in every frame that uploaded a slice
  std::size_t upload_bytes = 0;

  std::string csv;
  if (!o.csv.empty()) {
    csv =
        "frame,select_ms,draw_ms,frame_ms,gpu_terrain_ms,gpu_sky_ms,triangles,vertices,mesh_bytes,"
        "sun_azimuth_deg,sun_elevation_deg,window_moved,window_ms,tiles_resident,cache_bytes,cpu_ms,"
        "upload_bytes\n";
  }
  std::vector<double> frame_ms, shadow_ms, cpu_ms, far_triangles;
  frame_ms.reserve(std::size_t(o.frames));
  const auto [azimuth0, elevation0] = anglesFromDirection(fs.sunDirection);
  fs.waitForShadows = o.sun_step_deg == 0.0;
  fs.timePasses = o.pass_times;
  // --pass-times: each step's wall and CPU ms per frame, by name, in the order they first ran.
  std::vector<std::string> step_names;
  std::vector<std::vector<double>> step_wall, step_cpu;
  DrawList list;
  // One warm-up frame (shader compilation on first use is not part of the flight).
  for (int f = -1; f < o.frames; ++f) {
    const Camera world = camera_at(std::max(f, 0));
    if (o.sun_step_deg != 0.0)
      fs.sunDirection = directionFromAngles(azimuth0 + o.sun_step_deg * double(std::max(f, 0)), elevation0);
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = processCpuMs();
    // The window's move is part of the frame: its uploads (the worker prepared the rest).
    const bool moved = infinite && infinite->update(world.position_m, *renderer);
    const double move_ms = msSince(t0);
    if (moved) terrain = infinite->prepared();
    fs.camera = infinite ? infinite->toLocal(world) : world;
    terrain.method->select(View::fromCamera(fs.camera, w, h), terrain.error_px, list);
    if (infinite) {
      infinite->prepareFrame(world, w, h);
      if (const FarFieldStream* far = infinite->farField()) far_triangles.push_back(double(far->triangles()));
    }
    const double select_ms = msSince(t0);
    const auto t1 = std::chrono::steady_clock::now();
    target.bind();
    const gl::GpuTimings gpu = renderer->render(fs, list, true);
    const double draw_ms = msSince(t1);
    glFinish();
    const double total_ms = msSince(t0);
    const double frame_cpu_ms = processCpuMs() - cpu0;
    if (o.fps > 0.0 && total_ms < 1000.0 / o.fps)
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(1000.0 / o.fps - total_ms));
    const gl::SplatCache* cache = renderer->splatCache();
    const std::size_t cache_filled = cache && fs.splatCache ? cache->stats().lastTexels : 0;
    if (f < 0) {
      cache_start_texels = cache_filled;
      continue;
    }
    for (const gl::PassTime& step : renderer->lastPassTimes()) {
      auto at = std::find(step_names.begin(), step_names.end(), step.name);
      if (at == step_names.end()) {
        step_names.emplace_back(step.name);
        step_wall.emplace_back();
        step_cpu.emplace_back();
        at = step_names.end() - 1;
      }
      const auto k = std::size_t(at - step_names.begin());
      step_wall[k].push_back(step.wall_ms);
      step_cpu[k].push_back(step.cpu_ms);
    }
    cache_texels.push_back(double(cache_filled));
    frame_ms.push_back(total_ms);
    cpu_ms.push_back(frame_cpu_ms);
    shadow_ms.push_back(gpu.shadowUpdate_ms);
    moved_at.push_back(moved);
    if (moved) move_ms_all.push_back(move_ms);
    const std::size_t uploaded = infinite ? infinite->lastUploadBytes() : 0;
    if (uploaded > 0) {
      upload_ms.push_back(move_ms);
      upload_bytes = std::max(upload_bytes, uploaded);
    }
    if (!o.csv.empty()) {
      const SunAngles sun = anglesFromDirection(fs.sunDirection);
      const TileCacheStats cs = infinite ? infinite->cache().stats() : TileCacheStats{};
      csv += fmt::format(
          "{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},{},{},{:.6f},{:.6f},{},{:.4f},{},{},{:.4f},{}\n", f,
          select_ms, draw_ms, total_ms, gpu.terrain_ms, gpu.sky_ms, list.triangles, list.vertices,
          terrain.method->stats().meshBytes, sun.azimuth_deg, sun.elevation_deg, moved ? 1 : 0, move_ms,
          cs.residentTiles, cs.residentBytes, frame_cpu_ms, uploaded);
    }
  }
  if ((*ctx)->debug().errorCount() != 0)
    throw InternalError(fmt::format("{} OpenGL errors during the flight", (*ctx)->debug().errorCount()));
  const double mean = std::accumulate(frame_ms.begin(), frame_ms.end(), 0.0) / double(frame_ms.size());
  const double worst = *std::max_element(frame_ms.begin(), frame_ms.end());
  fmt::print("flight: {} frames at {}x{}, method {}, sky {} ({} tier), {} ({}x{} samples)\n", o.frames, w, h,
             terrain.method->name(), skyModelName(fs.sky.model), skyTierName(renderer->sky().tier()),
             (*ctx)->info().renderer, terrain.field->width(), terrain.field->height());
  const double median = percentile(frame_ms, 0.5);
  fmt::print("  fps mean {:.1f}, min {:.1f}; frame ms median {:.2f}, p99 {:.2f}, max {:.2f}\n", 1000.0 / mean,
             1000.0 / worst, median, percentile(frame_ms, 0.99), worst);
  // CPU time of every thread (the software rasteriser's included): the work a frame takes, which the
  // machine's other load leaves nearly alone, unlike the wall time.
  fmt::print("  process CPU ms per frame (all threads) median {:.2f}\n", percentile(cpu_ms, 0.5));
  if (o.pass_times) {
    fmt::print(
        "  pass times (each waited for; wall / process CPU ms, the median and the minimum over the frames it "
        "ran in):\n");
    for (std::size_t k = 0; k < step_names.size(); ++k)
      fmt::print("    {:<22} {:>4} frames  wall {:8.2f}  CPU {:8.2f}  min wall {:8.2f}  CPU {:8.2f}\n",
                 step_names[k], step_wall[k].size(), percentile(step_wall[k], 0.5),
                 percentile(step_cpu[k], 0.5), percentile(step_wall[k], 0.0), percentile(step_cpu[k], 0.0));
  }
  if (straight) {
    int hitches = 0, moved_hitches = 0, moves = 0;
    double worst_moved = 0.0;
    for (std::size_t k = 0; k < frame_ms.size(); ++k) {
      hitches += frame_ms[k] > 2.0 * median;
      moves += moved_at[k];
      if (moved_at[k]) {
        moved_hitches += frame_ms[k] > 2.0 * median;
        worst_moved = std::max(worst_moved, frame_ms[k]);
      }
    }
    const double step_m = infinite ? o.speed_m : 0.9 * terrain.field->extentX() / std::max(1, o.frames - 1);
    fmt::print(
        "  straight path, {:.1f} m a frame: {} frames above 2× the median ({} of them where the window "
        "moved)\n",
        step_m, hitches, moved_hitches);
    if (infinite)
      fmt::print(
          "  {} window moves: frame {:.2f} ms at the slowest ({:.2f}× the median); the move's own part on "
          "the render thread median {:.2f} ms, max {:.2f} ms\n",
          moves, worst_moved, worst_moved / median, move_ms_all.empty() ? 0.0 : percentile(move_ms_all, 0.5),
          move_ms_all.empty() ? 0.0 : *std::max_element(move_ms_all.begin(), move_ms_all.end()));
    if (infinite)
      fmt::print(
          "  window uploads: {} frames uploaded a slice (at most {:.1f} MiB, --tile-upload-mib {}); the "
          "render thread's window update in those frames median {:.2f} ms, p99 {:.2f} ms, max {:.2f} ms\n",
          upload_ms.size(), double(upload_bytes) / 1048576.0, o.infinite.upload_mib,
          upload_ms.empty() ? 0.0 : percentile(upload_ms, 0.5),
          upload_ms.empty() ? 0.0 : percentile(upload_ms, 0.99),
          upload_ms.empty() ? 0.0 : *std::max_element(upload_ms.begin(), upload_ms.end()));
  }
  if (infinite) {
    const TileCacheStats cs = infinite->cache().stats();
    fmt::print("  {}: {}\n", o.infinite.tiles ? "tiles" : "infinite", infinite->describe());
    fmt::print(
        "  tile cache: {} loaded, {} evicted, {} resident ({:.1f} MiB), peak {:.1f} MiB of the {:.1f} MiB "
        "cap\n",
        cs.loaded, cs.evicted, cs.residentTiles, double(cs.residentBytes) / 1048576.0,
        double(cs.peakBytes) / 1048576.0, double(infinite->cache().capacityBytes()) / 1048576.0);
    if (const FarFieldStream* far = infinite->farField()) {
      const TileCacheStats fc = far->cache().stats();
      fmt::print(
          "  far field: {} moves, triangles median {:.0f}, max {:.0f} (beside the fine window's); its cache "
          "{} loaded, {} evicted, peak {:.1f} MiB of its {:.1f} MiB cap\n",
          far->window().shifts(), percentile(far_triangles, 0.5),
          far_triangles.empty() ? 0.0 : *std::max_element(far_triangles.begin(), far_triangles.end()),
          fc.loaded, fc.evicted, double(fc.peakBytes) / 1048576.0,
          double(far->cache().capacityBytes()) / 1048576.0);
    }
  }
  fmt::print("  terrain shadows on the render thread ({}): median {:.2f} ms, max {:.2f} ms per frame\n",
             fmt::format("{}, {}",
                         o.sun_step_deg != 0.0 ? fmt::format("sun moving {}° a frame", o.sun_step_deg)
                                               : std::string("sun still"),
                         fs.terrainShadows == gl::TerrainShadows::Off   ? "shadows off"
                         : fs.terrainShadows == gl::TerrainShadows::Map ? "GPU shadow map"
                                                                        : "CPU sweep relit off the thread"),
             percentile(shadow_ms, 0.5), *std::max_element(shadow_ms.begin(), shadow_ms.end()));
  if (fs.materials == MaterialMode::Splat)
    fmt::print("  splat cache: {}\n",
               fs.splatCache && renderer->splatCache()
                   ? fmt::format("on, {:.1f} MiB, texels filled per frame median {:.0f}, max "
                                 "{:.0f} (budget {}), {} at the warm-up frame; {}",
                                 double(renderer->splatCache()->gpuBytes()) / 1048576.0,
                                 percentile(cache_texels, 0.5),
                                 *std::max_element(cache_texels.begin(), cache_texels.end()),
                                 fs.splatCacheBudget_texels, cache_start_texels,
                                 splatCacheJson(*renderer, fs).dump())
                   : std::string(fs.splatCache ? "failed: " + renderer->splatCacheError() : "off"));
  fmt::print("  sun: {}\n", sunJson(scene.sun_source, scene.sun).dump());
  fmt::print("  triangles last frame {}, mesh {:.1f} MB\n", list.triangles,
             double(terrain.method->stats().meshBytes) / 1e6);
  if (!o.csv.empty()) {
    writeTextFile(o.csv, csv);
    fmt::print("  per-frame rows in {}\n", o.csv);
  }
}

struct LodBenchOptions {
  TerrainOptions terrain;
  std::vector<std::string> methods;
  std::vector<float> errors{1.0f, 2.0f, 4.0f};
  int frames = 200;
  int error_every = 20;  // measure the screen-space error on every n-th frame (it costs a mesh walk)
  int error_stride = 4;  // ... at every k-th heightmap sample
  std::string size = "1024x768";
  std::string csv;
  int cdlod_grid = LodConfig{}.cdlodGridQuads;
  int clipmap_size = LodConfig{}.clipmapRingSize;
  int rustic_cluster = LodConfig{}.rusticClusterDepth;
  std::string ring_layout = "error";  // error: one layout from the whole map's bounds; region: per view
};

// `krajina bench lod`: per method and τ, along the flight path (CPU only, no GL): LOD update time, what is
// drawn, memory, and the screen-space error measured against the true surface.
void runLodBench(AppContext& app, const LodBenchOptions& o) {
  app.loadSettings();
  if (o.frames < 1 || o.frames > 1000000) throw UsageError("--frames: expected 1..1000000");
  for (float tau : o.errors)
    if (!(tau > 0) || !std::isfinite(tau))
      throw UsageError(fmt::format("--errors: {} is not a positive number", tau));
  const auto [w, h] = parseSize(o.size, "--size");
  const std::vector<std::string> methods = o.methods.empty() ? lodMethodNames() : o.methods;
  for (const std::string& name : methods) orUsageError(makeLodMethod(name));  // unknown names fail up front
  if (!o.csv.empty()) checkOutput(o.csv);
  const auto field = loadTerrain(app, o.terrain);
  std::string csv;
  if (!o.csv.empty()) {
    csv =
        "method,error_px,build_ms,select_median_ms,select_max_ms,triangles_median,vertices_median,mesh_bytes,"
        "measured_error_max_px,measured_error_mean_px\n";
  }
  fmt::print("bench lod: {}x{} samples, {} frames at {}x{}, error measured every {} frames\n", field->width(),
             field->height(), o.frames, w, h, o.error_every);
  fmt::print("{:<10} {:>5} {:>9} {:>10} {:>9} {:>10} {:>10} {:>10} {:>9} {:>9}\n", "method", "τ px",
             "build ms", "select med", "max ms", "triangles", "vertices", "MB", "err max", "err mean");
  for (const std::string& name : methods) {
    for (float tau : o.errors) {
      auto method = orUsageError(makeLodMethod(name));
      // Every method is held to τ: the rings (whose extents are fixed at build time) are built for this τ and
      // viewport rather than for their default triangle budget.
      LodConfig config;
      config.cdlodGridQuads = o.cdlod_grid;
      config.clipmapRingSize = o.clipmap_size;
      config.rusticClusterDepth = o.rustic_cluster;
      config.ringErrorPx = tau;
      config.ringRegionBounds = o.ring_layout == "region";
      config.clipmapErrorPx = tau;
      config.ringProjectionScale_px =
          projectionScalePx(View::fromCamera(flightCamera(*field, 0, o.frames), w, h));
      if (auto st = method->build(*field, config); !st) throw UsageError(st.error().message);
      std::vector<double> select_ms, tris, verts;
      double err_max = 0, err_sum = 0;
      int err_n = 0;
      DrawList list;
      for (int f = 0; f < o.frames; ++f) {
        const View view = View::fromCamera(flightCamera(*field, f, o.frames), w, h);
        const auto t0 = std::chrono::steady_clock::now();
        method->select(view, tau, list);
        select_ms.push_back(msSince(t0));
        tris.push_back(double(list.triangles));
        verts.push_back(double(list.vertices));
        if (f % std::max(o.error_every, 1) == 0) {
          TriangleMesh mesh;
          method->drawnTriangles(view, list, mesh);
          const ScreenErrorReport e = measureScreenSpaceError(*field, mesh, view, o.error_stride);
          err_max = std::max(err_max, e.maxErrorPx);
          err_sum += e.meanErrorPx;
          ++err_n;
        }
      }
      const LodStats st = method->stats();
      const double mb = double(st.meshBytes) / 1e6;
      fmt::print("{:<10} {:>5} {:>9.1f} {:>10.4f} {:>9.4f} {:>10.0f} {:>10.0f} {:>10.1f} {:>9.3f} {:>9.3f}\n",
                 name, tau, st.buildMs, percentile(select_ms, 0.5),
                 *std::max_element(select_ms.begin(), select_ms.end()), percentile(tris, 0.5),
                 percentile(verts, 0.5), mb, err_max, err_n ? err_sum / err_n : 0.0);
      if (const auto* clipmap = dynamic_cast<const ClipmapLod*>(method.get()))
        fmt::print("  clipmap: ring size {} ({} levels), error bound {:.3f} px\n", clipmap->layout().ringSize,
                   clipmap->layout().levels,
                   clipmap->errorBoundPx(View::fromCamera(flightCamera(*field, 0, o.frames), w, h)));
      if (!o.csv.empty())
        csv += fmt::format("{},{},{:.3f},{:.5f},{:.5f},{:.0f},{:.0f},{},{:.4f},{:.4f}\n", name, tau,
                           st.buildMs, percentile(select_ms, 0.5),
                           *std::max_element(select_ms.begin(), select_ms.end()), percentile(tris, 0.5),
                           percentile(verts, 0.5), st.meshBytes, err_max, err_n ? err_sum / err_n : 0.0);
    }
  }
  if (!o.csv.empty()) writeTextFile(o.csv, csv);
}

struct RingsBenchOptions {
  TerrainOptions terrain;
  int repetitions = 9;
};

// `krajina bench rings`: the thesis's Table 2 — its nested-rings mesh (~40 000 triangles) built with each of
// the six duplicate-vertex searches, timed with its height update, beside the thesis's E5200 numbers.
void runRingsBench(AppContext& app, const RingsBenchOptions& o) {
  app.loadSettings();
  if (o.repetitions < 1 || o.repetitions > 1000) throw UsageError("--repetitions: expected 1..1000");
  const auto field = loadTerrain(app, o.terrain);
  fmt::print("bench rings: thesis Table 2 on {}x{} samples, medians of {} runs (thesis: 1025², E5200)\n\n",
             field->width(), field->height(), o.repetitions);
  const std::vector<RingTable2Row> rows = measureRingTable2(*field, o.repetitions);
  fmt::print("{}", ringTable2Markdown(rows));
}

struct SkyBenchOptions {
  TerrainOptions terrain;
  MethodOptions method;
  int frames = 20;
  std::vector<std::string> sizes{"640x360", "1280x720"};
};

// Per sky model and tier on the default view: the whole frame (wall time to glFinish) with the sun still and
// with the sun moving 0.05° a frame (so the physical sky rebuilds its sky-view LUT and aerial volume every
// frame), against a baseline that draws no sky, medians. The rows take turns frame by frame, each with its
// own renderer, so the machine's noise falls on all of them alike; the sky's cost is the median of the
// per-frame differences to the baseline. Then the physical model's LUT passes, each timed alone.
void runSkyBench(AppContext& app, const SkyBenchOptions& o) {
  app.loadSettings();
  if (o.frames < 1 || o.frames > 100000) throw UsageError("--frames: expected 1..100000");
  auto ctx = gl::HeadlessContext::create();
  if (!ctx) throw InternalError(ctx.error().message);
  const auto [first_w, first_h] = parseSize(o.sizes.empty() ? "1280x720" : o.sizes.front(), "--sizes");
  PreparedTerrain terrain = prepareTerrain(app, o.terrain, o.method, first_w, first_h);
  const Camera camera = defaultCamera(*terrain.field);
  fmt::print("bench sky: default view of {}x{} samples, method {}, {} frames per row, {}\n\n",
             terrain.field->width(), terrain.field->height(), terrain.method->name(), o.frames,
             (*ctx)->info().renderer);
  fmt::print(
      "| size | sky | tier | frame ms, sun still | frame ms, sun moving | sky cost ms, still | "
      "sky cost ms, moving | frame / no-sky frame | sky alone ms |\n|---|---|---|---|---|---|---|---|---|\n");
  struct Row {
    SkyModel model;
    SkyTier tier;
    bool draw;
  };
  const std::vector<Row> rows = {
      {SkyModel::Gradient, SkyTier::Vertex, false}, {SkyModel::Gradient, SkyTier::Pixel, true},
      {SkyModel::Thesis3, SkyTier::Vertex, true},   {SkyModel::Thesis3, SkyTier::Pixel, true},
      {SkyModel::Physical, SkyTier::Vertex, true},  {SkyModel::Physical, SkyTier::Pixel, true},
      {SkyModel::Thesis3, SkyTier::Box, true},      {SkyModel::Physical, SkyTier::Cubemap, true}};
  std::vector<std::unique_ptr<gl::Renderer>> renderers;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    // No ambient-occlusion bake: eight of them would only slow the start; the sky's cost does not depend on
    // it.
    auto r = gl::Renderer::create(*terrain.field, *terrain.method, rendererOptions(app, false));
    if (!r) throw InternalError(r.error().message);
    renderers.push_back(std::move(*r));
  }
  std::vector<std::pair<int, int>> sizes;
  for (const std::string& size : o.sizes) sizes.push_back(parseSize(size, "--sizes"));  // all before any work
  for (const auto& [w, h] : sizes) {
    gl::RenderTarget target(w, h);
    DrawList list;
    terrain.method->select(View::fromCamera(camera, w, h), terrain.error_px, list);
    // ms[pass][row][frame]
    // Pass 0: sun still; 1: sun moving; 2: sun still, no terrain (the sky alone, or a clear for the
    // baseline).
    std::vector<std::vector<std::vector<double>>> ms(3, std::vector<std::vector<double>>(rows.size()));
    const DrawList nothing;
    for (int pass = 0; pass < 3; ++pass) {
      for (int f = -1; f < o.frames; ++f) {  // one warm-up frame
        for (std::size_t k = 0; k < rows.size(); ++k) {
          gl::FrameSettings fs;
          fs.camera = camera;
          fs.width_px = w;
          fs.height_px = h;
          fs.fogDensity_per_m = app.settings.fog.density.value_or(fogDensityForExtent(*terrain.field));
          fs.sky = resolveSky(app, {});
          fs.sky.model = rows[k].model;
          fs.sky.tier = rows[k].tier;
          fs.drawSky = rows[k].draw;
          fs.sunDirection = directionFromAngles(135.0, pass == 1 ? 20.0 + 0.05 * double(f + 2) : 20.0);
          // The sky's cost, not the shadow sweep's (it would relight as the sun moves).
          fs.terrainShadows = gl::TerrainShadows::Off;
          target.bind();
          glFinish();
          const auto t0 = std::chrono::steady_clock::now();
          renderers[k]->render(fs, pass == 2 ? nothing : list, false);
          glFinish();
          if (f >= 0) ms[std::size_t(pass)][k].push_back(msSince(t0));
        }
      }
    }
    auto cost = [&](int pass, std::size_t k) {
      std::vector<double> d;
      for (std::size_t f = 0; f < ms[std::size_t(pass)][k].size(); ++f)
        d.push_back(ms[std::size_t(pass)][k][f] - ms[std::size_t(pass)][0][f]);
      return percentile(d, 0.5);
    };
    const double baseline = percentile(ms[0][0], 0.5);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const double still = percentile(ms[0][k], 0.5);
      fmt::print("| {}x{} | {} | {} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {:.2f} | {:.1f} |\n", w, h,
                 rows[k].draw ? skyModelName(rows[k].model) : "none (baseline)",
                 rows[k].draw ? skyTierName(rows[k].tier) : "-", still, percentile(ms[1][k], 0.5), cost(0, k),
                 cost(1, k), still / baseline, percentile(ms[2][k], 0.5));
    }
  }
  gl::Renderer& renderer = *renderers.back();
  fmt::print("\nPhysical sky LUT passes (wall time, glFinish to glFinish, medians of {} rebuilds):\n\n",
             o.frames);
  fmt::print(
      "| tier | transmittance 256x64 | multiple scattering 32x32 | sky view | irradiance | "
      "aerial 32^3 |\n|---|---|---|---|---|---|\n");
  for (SkyTier tier : {SkyTier::Vertex, SkyTier::Pixel}) {
    gl::SkySettings st = resolveSky(app, {});
    st.model = SkyModel::Physical;
    st.tier = tier;
    gl::SkyFrame frame;
    frame.sunDirection = directionFromAngles(135.0, 20.0);
    frame.viewerAltitude_m = camera.position_m.y;
    frame.invViewProjRel = glm::inverse(camera.viewProjectionRelative(16.0f / 9.0f));
    std::vector<double> t[5];
    for (int k = 0; k < o.frames; ++k) {
      const gl::SkyLutTimings lt = renderer.sky().profileLuts(st, frame);
      t[0].push_back(lt.transmittance_ms), t[1].push_back(lt.multiScattering_ms),
          t[2].push_back(lt.skyView_ms);
      t[3].push_back(lt.irradiance_ms), t[4].push_back(lt.aerial_ms);
    }
    fmt::print("| {} | {:.2f} ms | {:.2f} ms | {:.2f} ms | {:.3f} ms | {:.2f} ms |\n", skyTierName(tier),
               percentile(t[0], 0.5), percentile(t[1], 0.5), percentile(t[2], 0.5), percentile(t[3], 0.5),
               percentile(t[4], 0.5));
  }
  if ((*ctx)->debug().errorCount() != 0)
    throw InternalError(fmt::format("{} OpenGL errors during the sky bench", (*ctx)->debug().errorCount()));
}

}  // namespace

void registerBench(CLI::App& root, AppContext& app) {
  CLI::App* bench = root.add_subcommand("bench", "Measurements (SPEC §5)");
  bench->require_subcommand(1);
  auto opt = std::make_shared<FlightOptions>();
  CLI::App* flight =
      bench->add_subcommand("flight", "Fly the automatic camera headless; per-frame CSV and summary");
  addTerrainOptions(*flight, opt->terrain);
  addMethodOptions(*flight, opt->method);
  flight->add_option("--frames", opt->frames, "Frames to render")->default_val(300);
  flight->add_option("--size", opt->size, "Image size WxH")->default_val("1024x768");
  flight->add_option("--csv", opt->csv, "Write one row per frame to this CSV file");
  addSceneOptions(*flight, opt->scene);
  flight
      ->add_option("--sun-step", opt->sun_step_deg,
                   "Move the sun's azimuth this many degrees per frame (shadows relit off the render thread)")
      ->check(finiteRange(-360, 360));
  flight->add_option(
      "--path", opt->path,
      "auto: the thesis's automatic camera (default); straight: a long straight line east (the "
      "default with --infinite and --tiles); still: every frame from one view (render's first view, or "
      "--camera, --yaw, --pitch, --fov)");
  addCameraOptions(*flight, opt->camera);
  flight->add_option("--speed", opt->speed_m, "--path straight with --infinite/--tiles: metres per frame")
      ->default_val(20.0)
      ->check(finiteRange(0.01, 10000));
  flight
      ->add_option("--fps", opt->fps,
                   "Pace the flight: pad each frame to 1/FPS s after timing it, as a display would (the "
                   "background threads get the idle time); 0 = as fast as possible")
      ->default_val(0.0)
      ->check(finiteRange(0, 1000));
  flight->add_flag("--pass-times", opt->pass_times,
                   "Time every pass apart (waiting for the GPU after each): median wall and process CPU ms "
                   "per pass; the waits make the frame itself slower");
  flight
      ->add_option("--splat-cache-budget", opt->splat_cache_budget,
                   "With the splat cache: texels it fills a frame at most, 0: every level it needs at once "
                   "(default: a quarter of the frame's pixels)")
      ->check(CLI::Range(std::size_t(0), std::size_t(1) << 26));
  addInfiniteOptions(*flight, opt->infinite);
  flight->callback([&app, opt] { runFlight(app, *opt); });

  auto sky = std::make_shared<SkyBenchOptions>();
  CLI::App* sky_cmd =
      bench->add_subcommand("sky", "Per sky model and tier: sky pass, frame cost and the LUT passes");
  addTerrainOptions(*sky_cmd, sky->terrain);
  addMethodOptions(*sky_cmd, sky->method);
  sky_cmd->add_option("--frames", sky->frames, "Frames per row (and LUT rebuilds)")->default_val(20);
  sky_cmd->add_option("--sizes", sky->sizes, "Image sizes WxH")
      ->delimiter(',')
      ->default_str("640x360,1280x720");
  sky_cmd->callback([&app, sky] { runSkyBench(app, *sky); });

  auto lod = std::make_shared<LodBenchOptions>();
  CLI::App* lod_cmd = bench->add_subcommand(
      "lod", "Per LOD method and error: update time, triangles, memory, measured error");
  addTerrainOptions(*lod_cmd, lod->terrain);
  lod_cmd->add_option("--methods", lod->methods, "Methods (default: all)")->delimiter(',');
  lod_cmd->add_option("--errors", lod->errors, "Screen-space errors τ in pixels")
      ->delimiter(',')
      ->default_str("1,2,4");
  lod_cmd->add_option("--frames", lod->frames, "Frames of the flight path")->default_val(200);
  lod_cmd->add_option("--size", lod->size, "Viewport WxH")->default_val("1024x768");
  lod_cmd->add_option("--error-every", lod->error_every, "Measure the error every N frames")->default_val(20);
  lod_cmd->add_option("--error-stride", lod->error_stride, "... at every K-th sample")->default_val(4);
  lod_cmd->add_option("--csv", lod->csv, "Write one row per method and error to this CSV file");
  lod_cmd
      ->add_option("--cdlod-grid", lod->cdlod_grid,
                   "CDLOD node grid in quads per side; 0: auto, by the map's size (8 up to 4097², then the "
                   "longer side / 256)")
      ->default_val(LodConfig{}.cdlodGridQuads)
      ->check(CLI::IsMember({0, 8, 16, 32, 64, 128}));
  lod_cmd
      ->add_option("--clipmap-size", lod->clipmap_size, "Clipmap ring size n (0: the smallest that holds τ)")
      ->default_val(LodConfig{}.clipmapRingSize)
      ->check(CLI::IsMember({0, 15, 31, 63, 127, 255, 511, 1023}));
  lod_cmd
      ->add_option("--rustic-cluster", lod->rustic_cluster,
                   "RUSTiC cluster depth in bintree levels (2^depth triangles a cluster)")
      ->default_val(LodConfig{}.rusticClusterDepth)
      ->check(CLI::IsMember({2, 4, 6, 8, 10}));
  lod_cmd
      ->add_option("--ring-layout", lod->ring_layout,
                   "Nested rings built for each τ: error (one layout from the whole map's bounds) or region "
                   "(each view's layout from per-region bounds, rebuilt as the view needs)")
      ->default_val("error")
      ->check(CLI::IsMember({"error", "region"}));
  lod_cmd->callback([&app, lod] { runLodBench(app, *lod); });

  auto rings = std::make_shared<RingsBenchOptions>();
  CLI::App* rings_cmd =
      bench->add_subcommand("rings", "The thesis's Table 2: nested rings per duplicate-vertex variant");
  addTerrainOptions(*rings_cmd, rings->terrain);
  rings_cmd->add_option("--repetitions", rings->repetitions, "Runs per variant (median)")->default_val(9);
  rings_cmd->callback([&app, rings] { runRingsBench(app, *rings); });
}

}  // namespace krajina::app
