// HeightmapIoBenchmark: load/save costs on a 1025² field (the thesis's heightmap size) and void filling.
//   build/<dir>/core/krajina_core_benchmarks --benchmark_filter=HeightmapIo
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "krajina/core/heightmap_io.h"

namespace krajina {
namespace {

constexpr int kSide = 1025;

Heightfield makeField() {
  std::vector<float> heights(std::size_t(kSide) * kSide);
  for (int j = 0; j < kSide; ++j) {
    for (int i = 0; i < kSide; ++i) {
      heights[std::size_t(j) * kSide + i] =
          600.0f * std::sin(0.013f * float(i)) * std::cos(0.021f * float(j)) +
          40.0f * std::sin(0.17f * float(i + j));
    }
  }
  return Heightfield(kSide, kSide, 2.0f, std::move(heights));
}

std::string benchPath(const char* name) {
  return (std::filesystem::temp_directory_path() /
          ("krajina_bench_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void BM_HeightmapIoSavePng16(benchmark::State& state) {
  const Heightfield field = makeField();
  const std::string path = benchPath("save.png");
  for (auto _ : state) {
    if (!saveHeightmapPng16(path, field).ok()) state.SkipWithError("save failed");
  }
  state.counters["bytes"] = double(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_HeightmapIoSavePng16)->Unit(benchmark::kMillisecond);

void BM_HeightmapIoLoadPng16(benchmark::State& state) {
  const std::string path = benchPath("load.png");
  if (!saveHeightmapPng16(path, makeField()).ok()) state.SkipWithError("save failed");
  for (auto _ : state) {
    auto loaded = loadHeightmap(path);
    if (!loaded.ok()) state.SkipWithError(loaded.error().message.c_str());
    benchmark::DoNotOptimize(loaded);
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_HeightmapIoLoadPng16)->Unit(benchmark::kMillisecond);

void BM_HeightmapIoLoadRaw16(benchmark::State& state) {
  const std::string path = benchPath("load.r16");
  {
    std::vector<std::uint16_t> codes(std::size_t(kSide) * kSide);
    for (std::size_t k = 0; k < codes.size(); ++k) codes[k] = std::uint16_t(k * 2654435761u >> 16);
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(codes.data()), std::streamsize(codes.size() * 2));
  }
  for (auto _ : state) {
    auto loaded = loadHeightmap(path);
    if (!loaded.ok()) state.SkipWithError(loaded.error().message.c_str());
    benchmark::DoNotOptimize(loaded);
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_HeightmapIoLoadRaw16)->Unit(benchmark::kMillisecond);

// Arg: per-mille of samples void, scattered; 0 = one 300 x 300 hole instead.
void BM_HeightmapIoFillVoids(benchmark::State& state) {
  const Heightfield field = makeField();
  std::vector<float> holed(field.heights().begin(), field.heights().end());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (state.range(0) == 0) {
    for (int j = 400; j < 700; ++j) {
      for (int i = 300; i < 600; ++i) holed[std::size_t(j) * kSide + i] = nan;
    }
  } else {
    std::mt19937 rng(1);
    const auto count = std::size_t(double(holed.size()) * double(state.range(0)) / 1000.0);
    for (std::size_t k = 0; k < count; ++k) holed[rng() % holed.size()] = nan;
  }
  std::vector<float> work;
  for (auto _ : state) {
    state.PauseTiming();
    work = holed;
    state.ResumeTiming();
    auto filled = fillVoids(work, kSide, kSide);
    benchmark::DoNotOptimize(filled);
  }
}
BENCHMARK(BM_HeightmapIoFillVoids)->Arg(0)->Arg(10)->Arg(300)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace krajina
