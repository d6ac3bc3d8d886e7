// The materials' CPU builds (core/materials.h, core/material_layers.h): the procedural layer set per layer
// and the splat and colour maps, each beside a memcpy of the bytes it writes (run in the same process, the
// floor).
#include <benchmark/benchmark.h>

#include <cstring>
#include <vector>

#include "bench_terrain.h"
#include "krajina/core/material_layers.h"
#include "krajina/core/materials.h"

namespace krajina {
namespace {

// One procedural layer set of size² per layer; reported per layer (items = layers).
void BM_ProceduralLayerSet(benchmark::State& state) {
  const int size = int(state.range(0));
  for (auto _ : state) {
    auto set = synthesizeLayerSet(size, 1);
    benchmark::DoNotOptimize(set);
  }
  state.SetItemsProcessed(state.iterations() * kMaterialLayers);
  state.counters["ms_per_layer"] =
      benchmark::Counter(double(kMaterialLayers) * 1e-3 * double(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ProceduralLayerSet)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SplatMap(benchmark::State& state) {
  const Heightfield& field = bench::terrain(int(state.range(0)));
  const MaterialRules rules = rulesForRelief(field.minHeight(), field.maxHeight());
  for (auto _ : state) {
    SplatMap splat = computeSplatMap(field, {}, rules);
    benchmark::DoNotOptimize(splat.layers0123.data());
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(field.sampleCount() * 8));
}
BENCHMARK(BM_SplatMap)->Arg(1025)->Arg(4097)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ColourMap(benchmark::State& state) {
  const Heightfield& field = bench::terrain(int(state.range(0)));
  const SplatMap splat = computeSplatMap(field, {}, rulesForRelief(field.minHeight(), field.maxHeight()));
  std::array<glm::vec3, kMaterialLayers> albedo{};
  for (int l = 0; l < kMaterialLayers; ++l) albedo[std::size_t(l)] = glm::vec3(0.1f * float(l + 1));
  for (auto _ : state) {
    auto colour = computeColourMap(splat, albedo);
    benchmark::DoNotOptimize(colour.data());
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(field.sampleCount() * 4));
}
BENCHMARK(BM_ColourMap)->Arg(1025)->Arg(4097)->Unit(benchmark::kMillisecond)->UseRealTime();

// The floor for both: a memcpy of the splat and colour maps' 12 bytes per sample.
void BM_MemcpyOfSplatAndColourBytes(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0)) * std::size_t(state.range(0)) * 12;
  std::vector<std::uint8_t> src(n, 1), dst(n);
  for (auto _ : state) {
    std::memcpy(dst.data(), src.data(), n);
    benchmark::DoNotOptimize(dst.data());
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(n));
}
BENCHMARK(BM_MemcpyOfSplatAndColourBytes)->Arg(1025)->Arg(4097)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace krajina
