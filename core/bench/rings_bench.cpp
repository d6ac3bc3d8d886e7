// The nested rings (rings.h). The thesis's Table 2 — building its ~40 000-triangle mesh with each
// duplicate-vertex search and the height update of that mesh — and the method's per-frame selection along the
// automatic flight, plus its whole build (error analysis + layout + mesh). The thesis (E5200, 1025²): build
// 157 / 8233 / 1051 / 203 / 1736 / 980 ms and update 118 / 115 / 26 / 27 / 25 / 25 ms for none / 1 / 2 / 3 /
// 1+2 / 1+3; the targets: build ≤ 5 ms, update ≤ 0.5 ms. Single-threaded. Run with
//   krajina_core_benchmarks --benchmark_filter=Rings --benchmark_repetitions=9
//   --benchmark_report_aggregates_only
//
// Terrain: the built-in landscape at 1025² (erosion on); 4097² is the same landscape upsampled 4× bilinearly
// (2.5 m spacing; generating it with erosion would take minutes).
#include <benchmark/benchmark.h>

#include <map>
#include <vector>

#include "krajina/core/generator.h"
#include "krajina/core/rings.h"
#include "krajina/core/views.h"

#include "bench_terrain.h"

namespace krajina {
namespace {

using bench::terrain;

RingDuplicateSearch searchArg(const benchmark::State& state) {
  return kRingDuplicateSearches[std::size_t(state.range(0))];
}

// Table 2, "build": the thesis's mesh, quarter + mirroring, with one duplicate search (0..5 = none, 1, 2, 3,
// 1+2, 1+3).
void BM_RingsTable2Build(benchmark::State& state) {
  const RingLayout layout = thesisRingLayout();
  RingMesh mesh;
  for (auto _ : state) {
    mesh = buildRingMesh(layout, searchArg(state), false);
    benchmark::DoNotOptimize(mesh.indices.data());
  }
  state.SetLabel(std::string(ringDuplicateSearchName(searchArg(state))));
  state.counters["vertices"] = double(mesh.vertices());
  state.counters["triangles"] = double(mesh.triangles());
  state.counters["thesis_kB"] = double(mesh.thesisBytes()) / 1024.0;
  state.counters["kB"] = double(mesh.bytes()) / 1024.0;
}
BENCHMARK(BM_RingsTable2Build)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

// Table 2, "update": every vertex's height re-read (with the morph) for the camera over the map's centre.
void BM_RingsTable2Update(benchmark::State& state) {
  const Heightfield& f = terrain(1025);
  const RingLayout layout = thesisRingLayout();
  const RingMesh mesh = buildRingMesh(layout, searchArg(state), false);
  const double cx = 0.5 * f.extentX(), cz = 0.5 * f.extentZ();
  const glm::ivec2 origin = ringOrigin(layout, f.spacing(), cx, cz);
  const glm::vec2 camera(float(cx / f.spacing()), float(cz / f.spacing()));
  std::vector<float> heights(mesh.vertices());
  for (auto _ : state) {
    updateRingHeights(mesh, layout, f, origin, camera, heights);
    benchmark::DoNotOptimize(heights.data());
  }
  state.SetLabel(std::string(ringDuplicateSearchName(searchArg(state))));
  state.counters["vertices"] = double(mesh.vertices());
}
BENCHMARK(BM_RingsTable2Update)->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);

// The LOD method's build with the default settings (error analysis, the layout for the default triangle
// budget, the mesh with variant 3).
void BM_RingsBuild(benchmark::State& state) {
  const Heightfield& f = terrain(int(state.range(0)));
  RingsLod m;
  for (auto _ : state) {
    const Status st = m.build(f, LodConfig{});
    if (!st.ok()) {
      state.SkipWithError(st.error().message.c_str());
      break;
    }
  }
  state.counters["triangles"] = double(m.stats().triangles);
  state.counters["vertices"] = double(m.stats().vertices);
  state.counters["MB"] = double(m.stats().meshBytes) / 1e6;
  state.counters["analysis_ms"] = m.errorProfile().ms;
  state.counters["tau_px"] = m.layoutErrorPx();
}
BENCHMARK(BM_RingsBuild)->Arg(1025)->Arg(4097)->Unit(benchmark::kMillisecond)->Iterations(3);

// Per frame: snap, cull the sections, fill the level table — along the thesis's flight, at 1024×768.
// range(1): 0 = the default build (triangle budget), 1 = the thesis's layout.
void BM_RingsSelectFlight(benchmark::State& state) {
  const Heightfield& f = terrain(int(state.range(0)));
  RingsLod m;
  LodConfig config;
  if (state.range(1) == 1) config.ringTriangles = 0;
  if (!m.build(f, config).ok()) {
    state.SkipWithError("build failed");
    return;
  }
  constexpr int kFrames = 256;
  std::vector<View> views;
  for (int i = 0; i < kFrames; ++i) views.push_back(View::fromCamera(flightCamera(f, i, kFrames), 1024, 768));
  DrawList list;
  std::size_t frame = 0;
  double triangles = 0;
  for (auto _ : state) {
    m.select(views[frame++ % kFrames], 2.0f, list);
    triangles += double(list.triangles);
    benchmark::DoNotOptimize(list.ranges.data());
  }
  state.counters["drawn_triangles"] = triangles / double(state.iterations());
}
BENCHMARK(BM_RingsSelectFlight)
    ->ArgNames({"size", "thesis"})
    ->Args({1025, 0})
    ->Args({1025, 1})
    ->Args({4097, 0})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace krajina
