// Geo-MipMapping selection + crack fixing per frame along the automatic flight path (the number:
// ≤ 0.5 ms on 4097²), for each block size; and the build. Terrains without erosion, to keep setup sane.
//   krajina_core_benchmarks --benchmark_filter=GeoMipMap --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <map>
#include <memory>

#include <benchmark/benchmark.h>

#include "krajina/core/generator.h"
#include "krajina/core/geomipmap.h"
#include "krajina/core/views.h"

namespace krajina {
namespace {

const Heightfield* terrain(int size) {
  static std::map<int, std::unique_ptr<Heightfield>> cache;
  auto& slot = cache[size];
  if (!slot) {
    GeneratorOptions o;
    o.size = size;
    o.erosion = false;
    Result<Heightfield> r = generateTerrain(o);
    if (!r.ok()) return nullptr;
    slot = std::make_unique<Heightfield>(std::move(r).value());
  }
  return slot.get();
}

void BM_GeoMipMapSelect(benchmark::State& state) {
  const Heightfield* f = terrain(int(state.range(0)));
  if (!f) {
    state.SkipWithError("terrain generation failed");
    return;
  }
  GeoMipMapLod m;
  LodConfig c;
  c.blockSize = int(state.range(1));
  if (!m.build(*f, c).ok()) {
    state.SkipWithError("build failed");
    return;
  }
  const float error_px = float(state.range(2));
  constexpr int kFrames = 256;
  DrawList list;
  std::uint64_t frame = 0, triangles = 0, ranges = 0;
  for (auto _ : state) {
    const View view = View::fromCamera(flightCamera(*f, int(frame % kFrames), kFrames), 1920, 1080);
    m.select(view, error_px, list);
    benchmark::DoNotOptimize(list.ranges.data());
    triangles += list.triangles;
    ranges += list.ranges.size();
    ++frame;
  }
  state.counters["blocks"] = double(m.blocks().size());
  state.counters["drawn_blocks"] = double(ranges) / double(frame);
  state.counters["triangles"] = double(triangles) / double(frame);
}
BENCHMARK(BM_GeoMipMapSelect)
    ->ArgNames({"size", "block", "tau"})
    ->Args({1025, 33, 1})
    ->Args({4097, 17, 1})
    ->Args({4097, 33, 1})
    ->Args({4097, 65, 1})
    ->Args({4097, 129, 1})
    ->Args({4097, 33, 4})
    ->Unit(benchmark::kMillisecond);

void BM_GeoMipMapBuild(benchmark::State& state) {
  const Heightfield* f = terrain(int(state.range(0)));
  if (!f) {
    state.SkipWithError("terrain generation failed");
    return;
  }
  LodConfig c;
  c.blockSize = int(state.range(1));
  for (auto _ : state) {
    GeoMipMapLod m;
    if (!m.build(*f, c).ok()) {
      state.SkipWithError("build failed");
      break;
    }
    benchmark::DoNotOptimize(m.staticMesh());
    state.counters["bytes_per_sample"] = double(m.stats().meshBytes) / double(f->sampleCount());
  }
}
BENCHMARK(BM_GeoMipMapBuild)
    ->ArgNames({"size", "block"})
    ->Args({1025, 33})
    ->Args({4097, 33})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace krajina
