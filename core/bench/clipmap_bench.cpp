// Geometry clipmaps (clipmap.h): the per-frame work along the automatic flight path (views.h: flightCamera),
// 1920×1080, 60°: the toroidal height update alone and the whole select() (corners, update, block culling).
// Target (issue 14): update ≤ 0.5 ms per frame at flying speed. Args: terrain size, path frames (16384: the
// lab's fine path, a few metres a frame — flying; 1000: ~16× faster), τ for the ring size.
// Counters: median / max ms of the update and of select(), the camera's step per frame (m), texel lines
// rewritten per frame (mean), triangles per frame (mean), the ring size n and level count.
//   build/<dir>/core/krajina_core_benchmarks --benchmark_filter=Clipmap
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "krajina/core/clipmap.h"
#include "krajina/core/views.h"

#include "bench_terrain.h"

namespace krajina {
namespace {

constexpr int kWidth = 1920, kHeight = 1080;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

void BM_ClipmapFlight(benchmark::State& state) {
  const int size = int(state.range(0)), frames = int(state.range(1));
  const float tau = float(state.range(2));
  const Heightfield& f = bench::terrain(size);
  static std::map<std::pair<int, int>, std::unique_ptr<ClipmapLod>> built;
  auto& method = built[{size, int(tau)}];
  if (!method) {
    method = std::make_unique<ClipmapLod>();
    LodConfig config;
    config.clipmapErrorPx = tau;
    config.ringProjectionScale_px =
        float(kHeight) / (2.0f * std::tan(0.5f * float(60.0 * 3.14159265358979 / 180.0)));
    if (!method->build(f, config).ok()) {
      state.SkipWithError("build failed");
      return;
    }
  }
  DrawList list;
  std::vector<double> update_ms, select_ms;
  double lines = 0.0, triangles = 0.0, step_m = 0.0;
  int frame = 0;
  glm::dvec3 last = flightCamera(f, 0, frames).position_m;
  method->select(View::fromCamera(flightCamera(f, 0, frames), kWidth, kHeight), tau, list);
  for (auto _ : state) {
    frame = (frame + 1) % frames;
    const Camera cam = flightCamera(f, frame, frames);
    const View view = View::fromCamera(cam, kWidth, kHeight);
    const auto t0 = std::chrono::steady_clock::now();
    method->select(view, tau, list);
    select_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    update_ms.push_back(method->lastUpdateMs());
    lines += double(method->heights().lastLines().size());
    triangles += double(list.triangles);
    step_m += std::hypot(cam.position_m.x - last.x, cam.position_m.z - last.z);
    last = cam.position_m;
  }
  const double runs = double(std::max<std::size_t>(select_ms.size(), 1));
  state.counters["update_median_ms"] = median(update_ms);
  state.counters["update_max_ms"] =
      update_ms.empty() ? 0.0 : *std::max_element(update_ms.begin(), update_ms.end());
  state.counters["select_median_ms"] = median(select_ms);
  state.counters["select_max_ms"] =
      select_ms.empty() ? 0.0 : *std::max_element(select_ms.begin(), select_ms.end());
  state.counters["step_m"] = step_m / runs;
  state.counters["lines"] = lines / runs;
  state.counters["triangles"] = triangles / runs;
  state.counters["n"] = method->layout().ringSize;
  state.counters["levels"] = method->layout().levels;
}
BENCHMARK(BM_ClipmapFlight)
    ->ArgNames({"size", "frames", "tau"})
    ->Args({4097, 16384, 2})
    ->Args({4097, 1000, 2})
    ->Args({4097, 16384, 4})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2000);

}  // namespace
}  // namespace krajina
