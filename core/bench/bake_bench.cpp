// The bakes of issue 4 at 1025² and 4097², each beside a memcpy of the bytes it writes (the floor: no bake
// that writes its map can beat copying it). Multi-threaded, so wall-clock time is what counts (UseRealTime).
// The thesis measured 351 ms (normal map), 127 ms (light map) and 184 ms (shadow-volume map) at 1025² on an
// E5200.
//
// Terrain: the built-in landscape at 1025² (erosion on); 4097² is the same landscape upsampled 4× bilinearly
// (generating it with erosion would take minutes, and the bakes' cost does not depend on the relief, except
// sky visibility's a little). Run with
//   krajina_core_benchmarks --benchmark_filter=Bake --benchmark_repetitions=15
//   --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <vector>

#include "krajina/core/generator.h"
#include "krajina/core/light_map.h"
#include "krajina/core/lod.h"
#include "krajina/core/normal_map.h"
#include "krajina/core/relight.h"
#include "krajina/core/shadow_height.h"
#include "krajina/core/sky_visibility.h"

#include "bench_terrain.h"

namespace krajina {
namespace {

using bench::terrain;

template <typename T>
std::vector<T> touched(std::size_t n) {
  return std::vector<T>(n, T(1));  // page-faulted before timing
}

void setBytes(benchmark::State& state, std::size_t bytes_per_iteration) {
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes_per_iteration));
}

// The floor: copy as many bytes as the bake writes (range(1) bytes per texel).
void BM_BakeMemcpyFloor(benchmark::State& state) {
  const std::size_t n =
      std::size_t(state.range(0)) * std::size_t(state.range(0)) * std::size_t(state.range(1));
  std::vector<char> src = touched<char>(n), dst = touched<char>(n);
  for (auto _ : state) {
    std::memcpy(dst.data(), src.data(), n);
    benchmark::ClobberMemory();
  }
  setBytes(state, n);
}
BENCHMARK(BM_BakeMemcpyFloor)
    ->ArgNames({"size", "bytes_per_texel"})
    ->Args({1025, 4})
    ->Args({1025, 8})
    ->Args({4097, 4})
    ->Args({4097, 8})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_BakeNormalMap(benchmark::State& state) {
  const Heightfield& f = terrain(int(state.range(0)));
  std::vector<PackedNormal> out = touched<PackedNormal>(f.sampleCount());
  NormalMapParams p;
  p.plasticity = 1.5f;
  p.threads = int(state.range(1));
  for (auto _ : state) {
    computeNormalMap(f, p, out);
    benchmark::DoNotOptimize(out.data());
  }
  setBytes(state, out.size() * sizeof(PackedNormal));
}
BENCHMARK(BM_BakeNormalMap)
    ->ArgNames({"size", "threads"})
    ->ArgsProduct({{1025, 4097}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Sun visibility in, RGBA8 out (the matte default, and with the specular term).
void BM_BakeLightMap(benchmark::State& state) {
  const Heightfield& f = terrain(int(state.range(0)));
  std::vector<PackedNormal> normals(f.sampleCount());
  computeNormalMap(f, {}, normals);
  std::vector<float> sun(f.sampleCount());
  (void)computeSunShadows(f, {}, {{}, sun});
  std::vector<std::uint32_t> out = touched<std::uint32_t>(f.sampleCount());
  LightMapParams p;
  p.sunDirection = glm::vec3(0.6124f, 0.5f, 0.6124f);  // azimuth 135°, elevation 30°
  p.specularReflectance = state.range(1) ? 0.2f : 0.0f;
  p.threads = int(state.range(2));
  for (auto _ : state) {
    computeLightMap(normals, sun, {}, p, out);
    benchmark::DoNotOptimize(out.data());
  }
  setBytes(state, out.size() * sizeof(std::uint32_t));
}
BENCHMARK(BM_BakeLightMap)
    ->ArgNames({"size", "specular", "threads"})
    ->ArgsProduct({{1025, 4097}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The exact sweep (computeSunShadows) for the sun at azimuth range(1), elevation 20°, on range(2) threads,
// computing the shadow-height map, the sun-visibility map or both.
void benchSunShadows(benchmark::State& state, bool shadow_height, bool visibility) {
  const Heightfield& f = terrain(int(state.range(0)));
  std::vector<float> s = touched<float>(shadow_height ? f.sampleCount() : 0),
                     v = touched<float>(visibility ? f.sampleCount() : 0);
  SunShadowParams p;
  p.sunAzimuth_deg = double(state.range(1));
  p.sunElevation_deg = 20.0;
  p.threads = int(state.range(2));
  for (auto _ : state) {
    (void)computeSunShadows(f, p, {s, v});
    benchmark::DoNotOptimize(s.data());
    benchmark::DoNotOptimize(v.data());
  }
  setBytes(state, (s.size() + v.size()) * sizeof(float));
}

// The exact shadow-height map alone. Azimuths 200° and 135° run their lines down the columns (rows
// contiguous, vector loops); 110°, 90° and 250° run them along the rows (strided: tiles are transposed).
void BM_BakeShadowHeight(benchmark::State& state) {
  benchSunShadows(state, true, false);
}
// Shadow height and soft sun visibility (three elevations, two maps): what a relight needs.
void BM_BakeSunShadows(benchmark::State& state) {
  benchSunShadows(state, true, true);
}
// Soft sun visibility alone (two elevations, one map): what the renderer recomputes when the sun moves.
void BM_BakeSunVisibility(benchmark::State& state) {
  benchSunShadows(state, false, true);
}
// Sizes, the five azimuths above, all cores and one.
void sunShadowArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"size", "azimuth", "threads"})
      ->ArgsProduct({{1025, 4097}, {200, 135, 110, 90, 250}, {0, 1}})
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}
BENCHMARK(BM_BakeShadowHeight)->Apply(sunShadowArgs);
BENCHMARK(BM_BakeSunShadows)->Apply(sunShadowArgs);
BENCHMARK(BM_BakeSunVisibility)->Apply(sunShadowArgs);

// A relight through SunRelighter: request a new sun, wait for its map, take it. The time is the latency from
// request to map; render_thread_us is what the render thread itself spends per relight in request() and
// poll() (it never waits for the computation).
void BM_BakeRelighter(benchmark::State& state) {
  const Heightfield& f = terrain(int(state.range(0)));
  SunShadowParams p;
  p.threads = int(state.range(1));
  SunRelighter relighter(f, p);
  RelitSunVisibility map;
  double render_thread_s = 0.0;
  int k = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    relighter.request(90.0 + 0.37 * (k++ % 100), 20.0);  // east: x-dominant, the transposed terrain
    const auto t1 = std::chrono::steady_clock::now();
    (void)relighter.waitIdle();
    const auto t2 = std::chrono::steady_clock::now();
    if (!relighter.poll(map)) state.SkipWithError("no map");
    const auto t3 = std::chrono::steady_clock::now();
    render_thread_s += std::chrono::duration<double>((t1 - t0) + (t3 - t2)).count();
    benchmark::DoNotOptimize(map.sunVisibility.data());
  }
  state.counters["render_thread_us"] =
      benchmark::Counter(1e6 * render_thread_s / double(std::max<std::int64_t>(1, state.iterations())));
  setBytes(state, f.sampleCount() * sizeof(float));
}
BENCHMARK(BM_BakeRelighter)
    ->ArgNames({"size", "threads"})
    ->ArgsProduct({{1025, 4097}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The thesis's march, 64 samples 2 texels apart (reach 128 texels), shadow height only.
void BM_BakeShadowMarch(benchmark::State& state) {
  const Heightfield& f = terrain(int(state.range(0)));
  std::vector<float> out = touched<float>(f.sampleCount());
  SunShadowParams p;
  p.sunAzimuth_deg = 200.0;
  p.sunElevation_deg = 20.0;
  for (auto _ : state) {
    (void)computeSunShadowsMarch(f, p, {64, 2.0f}, {out, {}});
    benchmark::DoNotOptimize(out.data());
  }
  setBytes(state, out.size() * sizeof(float));
}
BENCHMARK(BM_BakeShadowMarch)->ArgName("size")->Arg(1025)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BakeSkyVisibility(benchmark::State& state) {
  const Heightfield& f = terrain(int(state.range(0)));
  std::vector<float> out = touched<float>(f.sampleCount());
  SkyVisibilityParams p;
  p.directions = int(state.range(1));
  for (auto _ : state) {
    computeSkyVisibility(f, p, out);
    benchmark::DoNotOptimize(out.data());
  }
  setBytes(state, out.size() * sizeof(float));
}
BENCHMARK(BM_BakeSkyVisibility)
    ->ArgNames({"size", "directions"})
    ->Args({1025, 8})
    ->Args({1025, 16})
    ->Args({4097, 16})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Per-vertex normals of the reference mesh (every sample a vertex, two triangles per quad).
void BM_BakeMeshNormals(benchmark::State& state) {
  const Heightfield& f = terrain(int(state.range(0)));
  auto method = makeLodMethod("reference");
  if (!method.ok() || !(*method)->build(f, LodConfig{}).ok()) {
    state.SkipWithError("reference mesh");
    return;
  }
  const StaticMesh& mesh = *(*method)->staticMesh();
  std::vector<glm::vec3> out = touched<glm::vec3>(mesh.positions.size());
  for (auto _ : state) {
    computeMeshNormals(mesh, out);
    benchmark::DoNotOptimize(out.data());
  }
  setBytes(state, out.size() * sizeof(glm::vec3));
}
BENCHMARK(BM_BakeMeshNormals)->ArgName("size")->Arg(1025)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace krajina
