// CPU cost of the physically based sky (Hillaire 2020 LUTs, double precision, one thread) and of the
// thesis's dome colouring. The CPU LUTs are the reference for the GPU passes; these numbers say what a
// CPU-only tier could afford (e.g. rebuilding the sky-view LUT only when the sun has moved).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "krajina/core/atmosphere.h"
#include "krajina/core/skydome.h"
#include "krajina/core/sun.h"

namespace krajina {
namespace {

const Atmosphere& sharedAtmosphere() {
  static const Atmosphere atmosphere = buildAtmosphere();
  return atmosphere;
}

glm::dvec3 sunAt(double elevation_deg) {
  return glm::dvec3(directionFromAngles(200.0, elevation_deg));
}

// 256×64 texels, 500 midpoint steps each.
void BM_TransmittanceLut(benchmark::State& state) {
  const AtmosphereParams params;
  for (auto _ : state) {
    Lut2D lut = buildTransmittanceLut(params);
    benchmark::DoNotOptimize(lut.texels.data());
  }
}
BENCHMARK(BM_TransmittanceLut)->Unit(benchmark::kMillisecond);

// 32×32 texels, 64 directions × 20 segments each.
void BM_MultiScatteringLut(benchmark::State& state) {
  const Atmosphere& a = sharedAtmosphere();
  for (auto _ : state) {
    Lut2D lut = buildMultiScatteringLut(a.params, a.transmittance);
    benchmark::DoNotOptimize(lut.texels.data());
  }
}
BENCHMARK(BM_MultiScatteringLut)->Unit(benchmark::kMillisecond);

// 192×108 texels, range(0) segments each (64: the reference default; 30: Hillaire's GPU count).
void BM_SkyViewLut(benchmark::State& state) {
  const Atmosphere& a = sharedAtmosphere();
  const glm::dvec3 sun = sunAt(30.0);
  for (auto _ : state) {
    SkyViewLut sky = buildSkyViewLut(a, 1500.0, sun, 192, 108, int(state.range(0)));
    benchmark::DoNotOptimize(sky.lut.texels.data());
  }
}
BENCHMARK(BM_SkyViewLut)->Arg(64)->Arg(30)->Unit(benchmark::kMillisecond);

// One lookup of the sky in a world direction (what a per-vertex cheap tier pays per vertex).
void BM_SkyViewLookup(benchmark::State& state) {
  const Atmosphere& a = sharedAtmosphere();
  const SkyViewLut sky = buildSkyViewLut(a, 1500.0, sunAt(30.0), 192, 108, 30);
  double azimuth = 0.0;
  for (auto _ : state) {
    azimuth = azimuth > 359.0 ? 0.0 : azimuth + 0.7;
    const glm::dvec3 dir(directionFromAngles(azimuth, 20.0));
    glm::dvec3 l = sampleSkyViewLut(sky, a.params, dir);
    benchmark::DoNotOptimize(l);
  }
}
BENCHMARK(BM_SkyViewLookup);

// One direct ray march of the sky (64 segments), for comparison with the lookup.
void BM_SkyRadianceDirect(benchmark::State& state) {
  const Atmosphere& a = sharedAtmosphere();
  const glm::dvec3 sun = sunAt(30.0);
  double azimuth = 0.0;
  for (auto _ : state) {
    azimuth = azimuth > 359.0 ? 0.0 : azimuth + 0.7;
    glm::dvec3 l = skyRadiance(a, 1500.0, glm::dvec3(directionFromAngles(azimuth, 20.0)), sun);
    benchmark::DoNotOptimize(l);
  }
}
BENCHMARK(BM_SkyRadianceDirect)->Unit(benchmark::kMicrosecond);

// The sun's colour from the direct transmittance (once per frame when the sun moves).
void BM_SunColorFromTransmittance(benchmark::State& state) {
  const AtmosphereParams params;
  double elevation = 0.0;
  for (auto _ : state) {
    elevation = elevation > 89.0 ? 0.0 : elevation + 0.37;
    glm::vec3 c = sunColorFromTransmittance(params, elevation);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_SunColorFromTransmittance)->Unit(benchmark::kMicrosecond);

// The thesis's eq. (15) over the default dome (32 segments × 16 rings + 1 = 513 vertices).
void BM_ThesisDomeColours(benchmark::State& state) {
  const SkyMesh dome = buildSkydome(32, 16);
  std::vector<glm::vec3> colors(dome.positions.size());
  const ThesisSkyParams params;
  const glm::vec3 sun = directionFromAngles(200.0, 30.0);
  for (auto _ : state) {
    colorSkyVertices(dome.positions, sun, glm::vec3(1.0f, 0.95f, 0.85f), params, colors);
    benchmark::DoNotOptimize(colors.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(colors.size()));
}
BENCHMARK(BM_ThesisDomeColours);

}  // namespace
}  // namespace krajina
