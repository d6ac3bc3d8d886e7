// ROAM (roam.h): the error map, the split-only rebuild and the frame-coherent queues along the automatic
// flight (views.h: flightCamera, 1000 frames for two laps; RoamViewerSpeed: the same path at the viewer's
// flying speed), 1280×720, 60°. Issue 13's targets: the error map
// of 1025² ≤ 5 ms; the rebuild ≥ 20 000 triangles per ms; the queues ≤ 0.2 ms per frame at τ = 2 px on 1025²
// and ≤ 0.5 ms on 4097².
//
// Terrains: bench::terrain (the built-in 1025² landscape; 4097² resampled from it bilinearly).
// Counters: median_ms / max_ms per frame of the part named, triangles (drawn, mean), changes and checks per
// frame (queues), triangles_per_ms (rebuild: drawn triangles / the whole select), bytes_per_sample; the
// queues' stream: stream_frames (the part of frames that drew it, not the fallback), places_per_triangle
// (page places drawn per triangle drawn), runs (draws) and written_kb (pages written) per frame.
//   build/<dir>/core/krajina_core_benchmarks --benchmark_filter=Roam
#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_terrain.h"
#include "krajina/core/roam.h"
#include "krajina/core/views.h"

namespace krajina {
namespace {

constexpr int kFlightFrames = 1000;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void BM_RoamErrorMap(benchmark::State& state) {
  const Heightfield& f = bench::terrain(int(state.range(0)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    Result<RoamErrorMap> map = buildRoamErrorMap(f);
    bytes = map->bytes();
    benchmark::DoNotOptimize(map);
  }
  state.counters["bytes_per_sample"] = double(bytes) / double(f.sampleCount());
}
BENCHMARK(BM_RoamErrorMap)->Arg(1025)->Arg(4097)->Unit(benchmark::kMillisecond);

// RUSTiC's build: the error map raised to cluster errors (rustic.h) and the library; arg 1: cluster depth.
void BM_RusticBuild(benchmark::State& state) {
  const Heightfield& f = bench::terrain(int(state.range(0)));
  LodConfig c;
  c.rusticClusterDepth = int(state.range(1));
  std::size_t bytes = 0;
  for (auto _ : state) {
    RoamLod m(/*clusters=*/true);
    if (!m.build(f, c).ok()) {
      state.SkipWithError("build failed");
      return;
    }
    bytes = m.stats().meshBytes;
  }
  state.counters["bytes_per_sample"] = double(bytes) / double(f.sampleCount());
}
BENCHMARK(BM_RusticBuild)->Args({1025, 6})->Unit(benchmark::kMillisecond);

// One flight frame after another, each select() timed; mode 0 = queues, 1 = rebuild; arg 2: τ in px; arg 3:
// 0 for ROAM, else RUSTiC with clusters of that depth (rustic.h). path_frames: the frames of the whole path
// (two laps of 3.77 map widths: at 1025², 10.24 km wide, 1000 frames are 38.6 m a frame).
void roamFlight(benchmark::State& state, int path_frames) {
  const Heightfield& f = bench::terrain(int(state.range(0)));
  LodConfig c;
  c.roamMode = state.range(1) == 0 ? LodConfig::RoamMode::Queues : LodConfig::RoamMode::Rebuild;
  const float tau = float(state.range(2));
  c.rusticClusterDepth = int(state.range(3));
  RoamLod m(/*clusters=*/state.range(3) > 0);
  if (!m.build(f, c).ok()) {
    state.SkipWithError("build failed");
    return;
  }
  std::vector<double> adapt, emit, total;
  double triangles = 0.0, changes = 0.0, checks = 0.0, select_ms = 0.0;
  // The queues' stream (MeshStream): page places drawn, runs (draws) and bytes of pages written per frame.
  double places = 0.0, stream_triangles = 0.0, runs = 0.0, written_bytes = 0.0, stream_frames = 0.0;
  int frame = 0;
  DrawList list;
  m.select(View::fromCamera(flightCamera(f, 0, path_frames), 1280, 720), tau, list);  // the first frame
  for (auto _ : state) {
    ++frame;
    const View view = View::fromCamera(flightCamera(f, frame % path_frames, path_frames), 1280, 720);
    const auto t0 = std::chrono::steady_clock::now();
    m.select(view, tau, list);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    total.push_back(ms), adapt.push_back(m.lastAdaptMs()), emit.push_back(m.lastEmitMs());
    triangles += double(list.triangles), changes += double(m.lastChanges()), checks += double(m.lastChecks());
    select_ms += ms;
    if (list.stream.generation != 0) {
      const MeshStream& s = list.stream;
      for (const DrawRange& r : list.ranges) places += double(r.indexCount / 3);
      runs += double(list.ranges.size()), stream_triangles += double(list.triangles);
      written_bytes += double(s.vertexPages.size() * MeshStream::kVertexPage * sizeof(StreamVertex) +
                              s.indexPages.size() * MeshStream::kTrianglePage * 3 * sizeof(std::uint32_t));
      stream_frames += 1.0;
    }
  }
  const double frames = double(std::max<std::size_t>(1, total.size()));
  state.counters["adapt_median_ms"] = median(adapt);
  state.counters["adapt_max_ms"] = adapt.empty() ? 0.0 : *std::max_element(adapt.begin(), adapt.end());
  state.counters["emit_median_ms"] = median(emit);
  state.counters["select_median_ms"] = median(total);
  state.counters["triangles"] = triangles / frames;
  state.counters["changes"] = changes / frames;
  state.counters["checks"] = checks / frames;
  state.counters["triangles_per_ms"] = select_ms > 0.0 ? triangles / select_ms : 0.0;
  state.counters["bytes_per_sample"] = double(m.stats().meshBytes) / double(f.sampleCount());
  if (stream_frames > 0.0) {
    state.counters["stream_frames"] = stream_frames / frames;  // the rest: the fallback (after jumps)
    state.counters["places_per_triangle"] = places / std::max(1.0, stream_triangles);
    state.counters["runs"] = runs / stream_frames;
    state.counters["written_kb"] = written_bytes / stream_frames / 1024.0;
  }
  state.counters["m_per_frame"] = 2.0 * 2.0 * 3.14159265358979 * 0.3 * f.extentX() / double(path_frames);
}
void BM_RoamFlight(benchmark::State& state) {
  roamFlight(state, kFlightFrames);
}
// The same path at the viewer's flying speed (settings' camera.speed_mps, 50 m/s) at 60 frames a second:
// 0.83 m a frame, so 46 320 frames for the path at 1025² (the first 1000 of them run, 830 m). The viewer
// has no automatic flight of its own; `krajina bench flight`'s (300 frames by default) is 129 m a frame.
void BM_RoamViewerSpeed(benchmark::State& state) {
  const Heightfield& f = bench::terrain(int(state.range(0)));
  const double path_m = 2.0 * 2.0 * 3.14159265358979 * 0.3 * f.extentX();
  roamFlight(state, int(path_m / (50.0 / 60.0)));
}
BENCHMARK(BM_RoamViewerSpeed)
    ->ArgNames({"size", "rebuild", "tau", "clusters"})
    ->Args({1025, 0, 2, 0})
    ->Args({1025, 1, 2, 0})
    ->Args({4097, 0, 2, 0})
    ->Iterations(kFlightFrames)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RoamFlight)
    ->ArgNames({"size", "rebuild", "tau", "clusters"})
    ->Args({1025, 0, 2, 0})
    ->Args({1025, 1, 2, 0})
    ->Args({1025, 0, 2, 4})
    ->Args({1025, 1, 2, 4})
    ->Args({1025, 0, 2, 6})
    ->Args({1025, 1, 2, 6})
    ->Args({4097, 0, 2, 0})
    ->Args({4097, 1, 2, 0})
    ->Args({4097, 0, 2, 6})
    ->Iterations(kFlightFrames)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace krajina
