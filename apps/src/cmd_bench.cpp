// `krajina bench flight`: the thesis's automatic camera (chapter 4) flown headless; one CSV row per frame and
// a summary. Frame time is wall time from the start of LOD selection to glFinish, so it includes the GPU (or,
// on llvmpipe, the CPU rasteriser).
#include <algorithm>
#include <numeric>

#include <epoxy/gl.h>
#include <fmt/format.h>

#include "krajina/core/lod_checks.h"
#include "krajina/core/rings.h"
#include "krajina/core/views.h"
#include "krajina/gl/context.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"
#include "render_common.h"

namespace krajina::app {
namespace {

struct FlightOptions {
  TerrainOptions terrain;
  MethodOptions method;
  int frames = 300;
  std::string size = "1024x768";  // the thesis's resolution
  std::string csv;
  std::optional<double> sun_azimuth_deg, sun_elevation_deg;
};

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
  auto ctx = gl::HeadlessContext::create();
  if (!ctx) throw InternalError(ctx.error().message);
  PreparedTerrain terrain = prepareTerrain(app, o.terrain, o.method);
  auto renderer = gl::Renderer::create(*terrain.field, *terrain.method);
  if (!renderer) throw InternalError(renderer.error().message);
  CameraOptions sun;
  sun.sun_azimuth_deg = o.sun_azimuth_deg;
  sun.sun_elevation_deg = o.sun_elevation_deg;
  gl::FrameSettings fs;
  fs.width_px = w;
  fs.height_px = h;
  fs.sunDirection = resolveSunDirection(app, sun);
  fs.fogDensity_per_m = app.settings.fog.density;
  gl::RenderTarget target(w, h);

  if (!o.csv.empty()) checkOutput(o.csv);
  std::string csv;
  if (!o.csv.empty()) {
    csv = "frame,select_ms,draw_ms,frame_ms,gpu_terrain_ms,gpu_sky_ms,triangles,vertices,mesh_bytes\n";
  }
  std::vector<double> frame_ms;
  frame_ms.reserve(std::size_t(o.frames));
  DrawList list;
  // One warm-up frame (shader compilation on first use is not part of the flight).
  for (int f = -1; f < o.frames; ++f) {
    fs.camera = flightCamera(*terrain.field, std::max(f, 0), o.frames);
    const auto t0 = std::chrono::steady_clock::now();
    terrain.method->select(View::fromCamera(fs.camera, w, h), terrain.error_px, list);
    const double select_ms = msSince(t0);
    const auto t1 = std::chrono::steady_clock::now();
    target.bind();
    const gl::GpuTimings gpu = (*renderer)->render(fs, list, true);
    const double draw_ms = msSince(t1);
    glFinish();
    const double total_ms = msSince(t0);
    if (f < 0) continue;
    frame_ms.push_back(total_ms);
    if (!o.csv.empty())
      csv += fmt::format("{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},{},{}\n", f, select_ms, draw_ms, total_ms,
                         gpu.terrain_ms, gpu.sky_ms, list.triangles, list.vertices,
                         terrain.method->stats().meshBytes);
  }
  if ((*ctx)->debug().errorCount() != 0)
    throw InternalError(fmt::format("{} OpenGL errors during the flight", (*ctx)->debug().errorCount()));
  const double mean = std::accumulate(frame_ms.begin(), frame_ms.end(), 0.0) / double(frame_ms.size());
  const double worst = *std::max_element(frame_ms.begin(), frame_ms.end());
  fmt::print("flight: {} frames at {}x{}, method {}, {} ({}x{} samples)\n", o.frames, w, h,
             terrain.method->name(), (*ctx)->info().renderer, terrain.field->width(),
             terrain.field->height());
  fmt::print("  fps mean {:.1f}, min {:.1f}; frame ms median {:.2f}, p99 {:.2f}\n", 1000.0 / mean,
             1000.0 / worst, percentile(frame_ms, 0.5), percentile(frame_ms, 0.99));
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
      config.ringErrorPx = tau;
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
  addSunOptions(*flight, opt->sun_azimuth_deg, opt->sun_elevation_deg);
  flight->callback([&app, opt] { runFlight(app, *opt); });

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
  lod_cmd->callback([&app, lod] { runLodBench(app, *lod); });

  auto rings = std::make_shared<RingsBenchOptions>();
  CLI::App* rings_cmd =
      bench->add_subcommand("rings", "The thesis's Table 2: nested rings per duplicate-vertex variant");
  addTerrainOptions(*rings_cmd, rings->terrain);
  rings_cmd->add_option("--repetitions", rings->repetitions, "Runs per variant (median)")->default_val(9);
  rings_cmd->callback([&app, rings] { runRingsBench(app, *rings); });
}

}  // namespace krajina::app
