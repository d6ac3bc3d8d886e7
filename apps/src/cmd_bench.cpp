// `krajina bench flight`: the thesis's automatic camera (chapter 4) flown headless; one CSV row per frame and
// a summary. Frame time is wall time from the start of LOD selection to glFinish, so it includes the GPU (or,
// on llvmpipe, the CPU rasteriser).
#include <algorithm>
#include <fstream>
#include <numeric>

#include <epoxy/gl.h>
#include <fmt/format.h>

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

  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv) throw UsageError(fmt::format("{}: cannot open for writing", o.csv));
    csv << "frame,select_ms,draw_cpu_ms,frame_ms,gpu_terrain_ms,gpu_sky_ms,triangles,vertices,mesh_bytes\n";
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
    if (csv)
      csv << fmt::format("{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},{},{}\n", f, select_ms, draw_ms, total_ms,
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
  if (!o.csv.empty()) fmt::print("  per-frame rows in {}\n", o.csv);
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
  flight->add_option("--sun-azimuth", opt->sun_azimuth_deg, "Sun azimuth in degrees from north");
  flight->add_option("--sun-elevation", opt->sun_elevation_deg, "Sun elevation in degrees");
  flight->callback([&app, opt] { runFlight(app, *opt); });
}

}  // namespace krajina::app
