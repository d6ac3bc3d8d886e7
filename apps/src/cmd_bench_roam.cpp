// `krajina bench roam`: the thesis's Graphs 1 and 2 (§4.2) — ROAM's time per frame against the triangles it
// makes, for 8, 16 and 32 segments — measured the thesis's way (AdaptModel: a triangle target, τ adapting to
// it; the mesh rebuilt split-only every frame) and with the split/merge queues, along the automatic flight.
#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app.h"
#include "krajina/core/roam.h"
#include "krajina/core/views.h"
#include "render_common.h"

namespace krajina::app {
namespace {

constexpr int kFlightFrames = 1000;  // the flight's length (two laps), as in core/bench: frame f of 1000

struct RoamBenchOptions {
  TerrainOptions terrain;
  std::vector<int> segments{8, 16, 32};
  std::vector<int> targets{1000, 2000, 3000, 4000, 5000, 10000, 20000, 50000};
  int frames = 100;
  int settle = 10;  // frames for AdaptModel's τ to settle before timing
  std::string size = "1024x768";
  std::string csv;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void runRoamBench(AppContext& app, const RoamBenchOptions& o) {
  app.loadSettings();
  if (o.frames < 1 || o.frames > 100000) throw UsageError("--frames: expected 1..100000");
  for (int s : o.segments)
    if (s < 1 || s > 4096) throw UsageError(fmt::format("--segments: {} is not in 1..4096", s));
  for (int t : o.targets)
    if (t < 2 || t > 100000000) throw UsageError(fmt::format("--targets: {} is not in 2..100000000", t));
  const auto [w, h] = parseSize(o.size, "--size");
  if (!o.csv.empty()) checkOutput(o.csv);
  const auto field = loadTerrain(app, o.terrain);
  fmt::print(
      "bench roam: thesis Graphs 1-2 on {}x{} samples at {}x{}, the first {} of {} flight frames per row "
      "after {} "
      "to settle\n"
      "thesis (E5200, 1025², 1024x768, split-only rebuild): about 3000 triangles in 40 ms (Graph 1); the "
      "segment count barely changes the time (Graph 2, 1533..4212 triangles)\n\n",
      field->width(), field->height(), w, h, o.frames, kFlightFrames, o.settle);
  fmt::print("{:>8} {:>8} {:>8} {:>10} {:>8} {:>10} {:>10} {:>10} {:>12}\n", "segments", "target", "mode",
             "triangles", "τ px", "select ms", "adapt ms", "mesh ms", "triangles/ms");
  std::string csv =
      "segments,target,mode,triangles_median,tau_median_px,select_median_ms,adapt_median_ms,emit_median_ms\n";
  for (int segments : o.segments) {
    for (int target : o.targets) {
      for (const auto mode : {LodConfig::RoamMode::Rebuild, LodConfig::RoamMode::Queues}) {
        LodConfig config;
        config.roamSegments = segments;
        config.roamTriangleTarget = target;
        config.roamMode = mode;
        RoamLod roam;
        if (auto st = roam.build(*field, config); !st) throw UsageError(st.error().message);
        std::vector<double> select_ms, adapt_ms, emit_ms, tris, taus;
        DrawList list;
        for (int f = -o.settle; f < o.frames; ++f) {
          const View view = View::fromCamera(flightCamera(*field, std::max(f, 0), kFlightFrames), w, h);
          const auto t0 = std::chrono::steady_clock::now();
          roam.select(view, 2.0f, list);
          const double ms = msSince(t0);
          if (f < 0) continue;
          select_ms.push_back(ms), adapt_ms.push_back(roam.lastAdaptMs()),
              emit_ms.push_back(roam.lastEmitMs());
          tris.push_back(double(list.triangles)), taus.push_back(roam.lastThresholdPx());
        }
        const char* mode_name = mode == LodConfig::RoamMode::Rebuild ? "rebuild" : "queues";
        const double sel = median(select_ms), t = median(tris);
        fmt::print("{:>8} {:>8} {:>8} {:>10.0f} {:>8.3f} {:>10.3f} {:>10.3f} {:>10.3f} {:>12.0f}\n", segments,
                   target, mode_name, t, median(taus), sel, median(adapt_ms), median(emit_ms),
                   sel > 0 ? t / sel : 0.0);
        csv += fmt::format("{},{},{},{:.0f},{:.4f},{:.4f},{:.4f},{:.4f}\n", segments, target, mode_name, t,
                           median(taus), sel, median(adapt_ms), median(emit_ms));
      }
    }
  }
  if (!o.csv.empty()) writeTextFile(o.csv, csv);
}

}  // namespace

void registerBenchRoam(CLI::App& bench, AppContext& app) {
  auto opt = std::make_shared<RoamBenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "roam", "The thesis's Graphs 1-2: ROAM's time per frame against triangles, per segment count");
  addTerrainOptions(*cmd, opt->terrain);
  cmd->add_option("--segments", opt->segments, "Segments per side")->delimiter(',')->default_str("8,16,32");
  cmd->add_option("--targets", opt->targets, "Triangle targets (AdaptModel)")
      ->delimiter(',')
      ->default_str("1000,2000,3000,4000,5000,10000,20000,50000");
  cmd->add_option("--frames", opt->frames, "Flight frames per row")->default_val(100);
  cmd->add_option("--size", opt->size, "Viewport WxH")->default_val("1024x768");
  cmd->add_option("--csv", opt->csv, "Write one row per segment count, target and mode to this CSV file");
  cmd->callback([&app, opt] { runRoamBench(app, *opt); });
}

}  // namespace krajina::app
