// CDLOD selection per frame along the automatic flight path (views.h: flightCamera), 1920×1080, 60°, τ = 1,
// 2, 4 px. Target (issue 3): ≤ 0.1 ms per frame on 16385² (Strugar 2009: 0.075–0.085 ms on an E8500).
//
// Terrains: 4097² is the built-in generator without erosion (10 m spacing, 41 km, 1200 m relief); 16385² is
// the same landscape upsampled ×4 bilinearly to 2.5 m spacing (268 M samples, 1 GiB of floats) — generating
// 16385² with erosion would take minutes. The upsampled map has no detail finer than 10 m, so its fine
// levels' errors are small; the ranges, and so the work, are set by the coarser levels.
//
// Counters: median_ms / max_ms of select() over the frames run (the mean is Google Benchmark's time),
// instances and triangles per frame (mean), build_ms, tree_bytes and tree bytes per sample, the per-node
// bounds' bytes per sample.
//   build/<dir>/core/krajina_core_benchmarks --benchmark_filter=Cdlod
#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "krajina/core/cdlod.h"
#include "krajina/core/generator.h"
#include "krajina/core/views.h"

namespace krajina {
namespace {

constexpr int kFlightFrames = 1000;

Heightfield upsample4(const Heightfield& src) {
  const int w = (src.width() - 1) * 4 + 1, h = (src.height() - 1) * 4 + 1;
  std::vector<float> heights(std::size_t(w) * std::size_t(h));
  for (int j = 0; j < h; ++j) {
    const int j0 = std::min(j / 4, src.height() - 2);
    const float v = float(j - 4 * j0) * 0.25f;
    float* row = heights.data() + std::size_t(j) * std::size_t(w);
    for (int i = 0; i < w; ++i) {
      const int i0 = std::min(i / 4, src.width() - 2);
      const float u = float(i - 4 * i0) * 0.25f;
      const float a = src.at(i0, j0), b = src.at(i0 + 1, j0), c = src.at(i0, j0 + 1),
                  d = src.at(i0 + 1, j0 + 1);
      row[i] = (a * (1 - u) + b * u) * (1 - v) + (c * (1 - u) + d * u) * v;
    }
  }
  return Heightfield(w, h, src.spacing() * 0.25f, std::move(heights));
}

struct Fixture {
  const Heightfield* field = nullptr;  // static storage: outlives the method
  CdlodLod method;
  double buildMs = 0.0;
};

const Heightfield& baseTerrain() {
  static const Heightfield base = [] {
    GeneratorOptions o;
    o.size = 4097;
    o.erosion = false;
    Result<Heightfield> r = generateTerrain(o);
    return r.ok() ? std::move(r).value() : Heightfield(2, 2, 1.0f);
  }();
  return base;
}

// Built once per (size, grid) for all τ; the 16385² heights once for both grids (the setup takes seconds).
Fixture* fixture(int size, int grid_quads) {
  static std::map<std::pair<int, int>, std::unique_ptr<Fixture>> cache;
  static Heightfield big;
  auto& slot = cache[{size, grid_quads}];
  if (slot) return slot.get();
  const Heightfield& base = baseTerrain();
  if (base.width() != 4097) return nullptr;
  if (size != 4097 && big.empty()) big = upsample4(base);
  auto f = std::make_unique<Fixture>();
  f->field = size == 4097 ? &base : &big;
  if (f->field->width() != size) return nullptr;
  LodConfig config;
  config.cdlodGridQuads = grid_quads;
  const auto t0 = std::chrono::steady_clock::now();
  if (!f->method.build(*f->field, config).ok()) return nullptr;
  f->buildMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  slot = std::move(f);
  return slot.get();
}

void BM_CdlodSelectFlight(benchmark::State& state) {
  Fixture* f = fixture(int(state.range(0)), int(state.range(2)));
  if (!f) {
    state.SkipWithError("could not generate or build the terrain");
    return;
  }
  const float error_px = float(state.range(1));
  DrawList list;
  std::vector<double> frame_ms;
  double instances = 0.0, triangles = 0.0;
  std::vector<View> views;
  for (int frame = 0; frame < kFlightFrames; ++frame)
    views.push_back(View::fromCamera(flightCamera(*f->field, frame, kFlightFrames), 1920, 1080));
  std::size_t frame = 0;
  for (auto _ : state) {
    const View& view = views[frame];
    frame = (frame + 1) % views.size();
    const auto t0 = std::chrono::steady_clock::now();
    f->method.select(view, error_px, list);
    frame_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(list.instances.data());
    instances += double(list.instances.size());
    triangles += double(list.triangles);
  }
  std::sort(frame_ms.begin(), frame_ms.end());
  const double n = double(std::max<std::size_t>(frame_ms.size(), 1));
  state.counters["median_ms"] = frame_ms.empty() ? 0.0 : frame_ms[frame_ms.size() / 2];
  state.counters["max_ms"] = frame_ms.empty() ? 0.0 : frame_ms.back();
  state.counters["instances"] = instances / n;
  state.counters["triangles"] = triangles / n;
  state.counters["build_ms"] = f->buildMs;
  state.counters["tree_bytes"] = double(f->method.quadtree().bytes());
  state.counters["tree_B_per_sample"] =
      double(f->method.quadtree().bytes()) / double(f->field->sampleCount());
  state.counters["node_ranges_B_per_sample"] =
      double(f->method.nodeRanges().bytes()) / double(f->field->sampleCount());
}
BENCHMARK(BM_CdlodSelectFlight)
    ->ArgNames({"size", "tau", "grid"})
    ->ArgsProduct({{4097, 16385}, {1, 2, 4}, {16, 32, 64}})
    ->Iterations(kFlightFrames)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace krajina
