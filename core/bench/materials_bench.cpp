// The materials' CPU builds (core/materials.h, core/material_layers.h): the procedural layer set per layer
// and the splat and colour maps, each beside a memcpy of the bytes it writes (run in the same process, the
// floor).
#include <benchmark/benchmark.h>

#include <cstring>
#include <ctime>
#include <memory>
#include <vector>

#include "bake/parallel_items.h"  // private: the maps' threads (core/src)
#include "bench_terrain.h"
#include "krajina/core/material_layers.h"
#include "krajina/core/materials.h"
#include "materials/splat_kernels.h"  // private: the kernel named (core/src)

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

// The process's CPU time (every thread's), ms.
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

// The kernel of the second argument: 0 the best this CPU runs (materials.h's), 1 the scalar reference, 2
// SSE2, 3 AVX2 (where the best is AVX-512).
materials::SplatKernel benchKernel(std::int64_t arg) {
  return arg == 1   ? materials::SplatKernel::Scalar
         : arg == 2 ? materials::SplatKernel::Sse2
         : arg == 3 ? materials::SplatKernel::Avx2
                    : materials::bestSplatKernel();
}

// The splat map by a kernel (benchKernel); cpu_ms: the process's CPU time per map, all threads (the CPU
// column is the calling thread's only).
void BM_SplatMap(benchmark::State& state) {
  const Heightfield& field = bench::terrain(int(state.range(0)));
  const MaterialRules rules = rulesForRelief(field.minHeight(), field.maxHeight());
  const auto kernel = benchKernel(state.range(1));
  double cpu = 0.0;
  for (auto _ : state) {
    const double t0 = processCpuMs();
    SplatMap splat = materials::computeSplatMapWith(kernel, field, {}, rules, 0, {});
    cpu += processCpuMs() - t0;
    benchmark::DoNotOptimize(splat.layers0123.data());
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(field.sampleCount() * 8));
  state.counters["cpu_ms"] = cpu / double(state.iterations());
}
BENCHMARK(BM_SplatMap)
    ->ArgsProduct({{1025, 4097}, {0, 1, 2, 3}})
    ->ArgNames({"", "kernel"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_ColourMap(benchmark::State& state) {
  const Heightfield& field = bench::terrain(int(state.range(0)));
  const SplatMap splat = computeSplatMap(field, {}, rulesForRelief(field.minHeight(), field.maxHeight()));
  std::array<glm::vec3, kMaterialLayers> albedo{};
  for (int l = 0; l < kMaterialLayers; ++l) albedo[std::size_t(l)] = glm::vec3(0.1f * float(l + 1));
  const auto kernel = benchKernel(state.range(1));
  double cpu = 0.0;
  for (auto _ : state) {
    const double t0 = processCpuMs();
    auto colour = materials::computeColourMapWith(kernel, splat, albedo, 0);
    cpu += processCpuMs() - t0;
    benchmark::DoNotOptimize(colour.data());
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(field.sampleCount() * 4));
  state.counters["cpu_ms"] = cpu / double(state.iterations());
}
BENCHMARK(BM_ColourMap)
    ->ArgsProduct({{1025, 4097}, {0, 1, 2, 3}})
    ->ArgNames({"", "kernel"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The best kernels into the last iteration's memory (computeSplatMapInto, computeColourMapInto): the maps'
// arithmetic without fresh pages, as the memcpy row below reuses its own.
void BM_SplatMapReused(benchmark::State& state) {
  const Heightfield& field = bench::terrain(int(state.range(0)));
  const MaterialRules rules = rulesForRelief(field.minHeight(), field.maxHeight());
  SplatMap splat = computeSplatMap(field, {}, rules);
  double cpu = 0.0;
  for (auto _ : state) {
    const double t0 = processCpuMs();
    computeSplatMapInto(splat, field, {}, rules);
    cpu += processCpuMs() - t0;
    benchmark::DoNotOptimize(splat.layers0123.data());
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(field.sampleCount() * 8));
  state.counters["cpu_ms"] = cpu / double(state.iterations());
}
BENCHMARK(BM_SplatMapReused)->Arg(1025)->Arg(4097)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ColourMapReused(benchmark::State& state) {
  const Heightfield& field = bench::terrain(int(state.range(0)));
  const SplatMap splat = computeSplatMap(field, {}, rulesForRelief(field.minHeight(), field.maxHeight()));
  std::array<glm::vec3, kMaterialLayers> albedo{};
  for (int l = 0; l < kMaterialLayers; ++l) albedo[std::size_t(l)] = glm::vec3(0.1f * float(l + 1));
  MapTexels colour = computeColourMap(splat, albedo);
  double cpu = 0.0;
  for (auto _ : state) {
    const double t0 = processCpuMs();
    computeColourMapInto(colour, splat, albedo);
    cpu += processCpuMs() - t0;
    benchmark::DoNotOptimize(colour.data());
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(field.sampleCount() * 4));
  state.counters["cpu_ms"] = cpu / double(state.iterations());
}
BENCHMARK(BM_ColourMapReused)->Arg(1025)->Arg(4097)->Unit(benchmark::kMillisecond)->UseRealTime();

// The floor for both: a memcpy of the splat and colour maps' 12 bytes per sample.
void BM_MemcpyOfSplatAndColourBytes(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0)) * std::size_t(state.range(0)) * 12;
  std::vector<std::uint8_t> src(n, 1), dst(n);
  double cpu = 0.0;
  for (auto _ : state) {
    const double t0 = processCpuMs();
    std::memcpy(dst.data(), src.data(), n);
    cpu += processCpuMs() - t0;
    benchmark::DoNotOptimize(dst.data());
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(n));
  state.counters["cpu_ms"] = cpu / double(state.iterations());
}
BENCHMARK(BM_MemcpyOfSplatAndColourBytes)->Arg(1025)->Arg(4097)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same memcpy into memory allocated anew each time, as a fresh map is (the fresh builds' like for like:
// BM_SplatMap and BM_ColourMap allocate their output; the reused builds compare with the memcpy above). The
// destination is left uninitialised, so the memcpy is the first touch of its pages; timed with their release.
void BM_MemcpyOfSplatAndColourBytesIntoFreshMemory(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0)) * std::size_t(state.range(0)) * 12;
  const std::vector<std::uint8_t> src(n, 1);
  double cpu = 0.0;
  for (auto _ : state) {
    const double t0 = processCpuMs();
    {
      const std::unique_ptr<std::uint8_t[]> dst(new std::uint8_t[n]);
      std::memcpy(dst.get(), src.data(), n);
      benchmark::DoNotOptimize(dst.get());
    }
    cpu += processCpuMs() - t0;
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(n));
  state.counters["cpu_ms"] = cpu / double(state.iterations());
}
BENCHMARK(BM_MemcpyOfSplatAndColourBytesIntoFreshMemory)
    ->Arg(1025)
    ->Arg(4097)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What fresh output costs before any arithmetic: the maps' three texels per sample allocated anew and
// written (memset) row by row on the maps' threads, as the builders first touch their pages (the memcpy
// above reuses pages that are already mapped).
void BM_FirstTouchOfSplatAndColourBytes(benchmark::State& state) {
  const int size = int(state.range(0));
  const std::size_t row = std::size_t(size);
  double cpu = 0.0;
  for (auto _ : state) {
    const double t0 = processCpuMs();
    {
      MapTexels a(row * row), b(row * row), c(row * row);
      bake::parallelItems(size, bake::resolveThreads(0, row * row), [&](int j) {
        for (MapTexels* t : {&a, &b, &c}) std::memset(t->data() + std::size_t(j) * row, 1, row * 4);
      });
      benchmark::DoNotOptimize(a.data()), benchmark::DoNotOptimize(b.data()),
          benchmark::DoNotOptimize(c.data());
    }
    cpu += processCpuMs() - t0;  // with the pages' release
  }
  state.SetBytesProcessed(state.iterations() * std::int64_t(row * row * 12));
  state.counters["cpu_ms"] = cpu / double(state.iterations());
}
BENCHMARK(BM_FirstTouchOfSplatAndColourBytes)
    ->Arg(1025)
    ->Arg(4097)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace krajina
