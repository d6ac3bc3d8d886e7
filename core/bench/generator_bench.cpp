// The built-in landscape's generation time: what a user waits for before the first frame without a
// heightmap. Multi-threaded, so wall-clock time is what counts (UseRealTime).
#include <benchmark/benchmark.h>

#include "krajina/core/generator.h"

namespace krajina {
namespace {

void BM_GenerateTerrain(benchmark::State& state) {
  GeneratorOptions o;
  o.size = int(state.range(0));
  o.erosion = state.range(1) != 0;
  for (auto _ : state) {
    Result<Heightfield> r = generateTerrain(o);
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      break;
    }
    benchmark::DoNotOptimize(r.value().heights().data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(o.size) * o.size);  // samples
}
BENCHMARK(BM_GenerateTerrain)
    ->ArgNames({"size", "erosion"})
    ->Args({257, 1})
    ->Args({1025, 0})
    ->Args({1025, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace krajina
