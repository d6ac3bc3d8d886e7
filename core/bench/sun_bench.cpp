// Cost of the sun models per call: the SPA runs once per frame while the day cycle moves.
#include <benchmark/benchmark.h>

#include "krajina/core/sun.h"

namespace krajina {
namespace {

SpaInput goldenColorado() {
  SpaInput in;
  in.time = DateTime{2003, 10, 17, 12, 30, 30.0, -7.0};
  in.delta_t_s = 67.0;
  in.latitude_deg = 39.742476;
  in.longitude_deg = -105.1786;
  in.elevation_m = 1830.14;
  in.pressure_mbar = 820.0;
  in.temperature_c = 11.0;
  return in;
}

// One full topocentric position (L/B/R series: 195 cosines; nutation: 63 sine/cosine pairs).
void BM_SpaSunPosition(benchmark::State& state) {
  SpaInput in = goldenColorado();
  for (auto _ : state) {
    in.time.second = in.time.second < 59.0 ? in.time.second + 0.016 : 0.0;  // a new instant each frame
    auto p = spaSunPosition(in);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_SpaSunPosition);

// Sunrise, transit and sunset (four sun evaluations): once per simulated day.
void BM_SpaSunTimes(benchmark::State& state) {
  const SpaInput in = goldenColorado();
  for (auto _ : state) {
    auto t = spaSunTimes(in);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_SpaSunTimes);

void BM_ThesisSun(benchmark::State& state) {
  const ThesisSunParams params;
  double t_s = 0.0;
  for (auto _ : state) {
    t_s += 16.0;
    SunState s = thesisSun(t_s, params);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_ThesisSun);

}  // namespace
}  // namespace krajina
