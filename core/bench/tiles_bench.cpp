// Streaming's costs off the frame: one procedural tile's synthesis (what a loader thread spends per tile) and
// a 16×16-tile window's assembly from resident tiles (what the window's worker spends before its prepare
// step). Single-threaded by design: each runs on one background thread.
#include <benchmark/benchmark.h>

#include "krajina/core/procedural_tiles.h"
#include "krajina/core/tile_window.h"

namespace krajina {
namespace {

std::shared_ptr<const TileSource> source(int samples) {
  ProceduralTerrainOptions o;
  o.layout.samples = samples;
  auto made = makeProceduralTileSource(o);
  return made ? std::shared_ptr<const TileSource>(std::move(*made)) : nullptr;
}

void BM_ProceduralTile(benchmark::State& state) {
  const auto s = source(int(state.range(0)));
  std::int64_t x = 0;
  for (auto _ : state) {
    Result<Tile> t = s->load({x++, 0, 0});  // a new tile each time
    if (!t) {
      state.SkipWithError(t.error().message.c_str());
      break;
    }
    benchmark::DoNotOptimize(t->heights.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(0));  // samples
}
BENCHMARK(BM_ProceduralTile)->Arg(65)->Arg(129)->Arg(257)->Unit(benchmark::kMillisecond);

void BM_WindowAssembly(benchmark::State& state) {
  TileCacheOptions co;
  co.capacityBytes = std::size_t(256) << 20;
  auto cache = TileCache::create(source(129), co);
  if (!cache) return state.SkipWithError(cache.error().message.c_str());
  auto window = TileWindow::create(**cache, {16, 0, 0});
  if (!window) return state.SkipWithError(window.error().message.c_str());
  // The first fill() loads the tiles; each iteration assembles the same window again from resident tiles.
  if (Status s = (*window)->fill({0.0, 0.0}); !s) return state.SkipWithError(s.error().message.c_str());
  for (auto _ : state) {
    if (Status s = (*window)->fill({0.0, 0.0}); !s) return state.SkipWithError(s.error().message.c_str());
    benchmark::DoNotOptimize((*window)->current().field->heights().data());
  }
}
BENCHMARK(BM_WindowAssembly)->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace
}  // namespace krajina
