// Streaming's costs off the frame: one procedural tile's synthesis (what a loader thread spends per tile) and
// a 16×16-tile window's assembly from resident tiles (what the window's worker spends before its prepare
// step). Single-threaded by design: each runs on one background thread. And one GDAL tile's read from a VRT
// mosaic (4 × 4 copies of the fixture jacksboro_3s.tif), by 1 and 2 threads sharing the source (each load on
// a dataset handle of its own): whether concurrent loaders serialise.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "krajina/core/gdal_tiles.h"

#include "krajina/core/procedural_tiles.h"
#include "krajina/core/shadow_height.h"
#include "krajina/core/tile_bakes.h"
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

// A loader's load with ambient occlusion (core/tile_bakes.h): the tile synthesised with a border of 64
// samples and its sky visibility baked over the (samples + 128)² patch (one thread, 16 directions), against
// BM_ProceduralTile's load with a border of 1. Args: samples, border.
void BM_ProceduralTileWithSkyVisibility(benchmark::State& state) {
  const int samples = int(state.range(0)), border = int(state.range(1));
  ProceduralTerrainOptions o;
  o.layout.samples = samples;
  o.layout.border = border;
  auto inner = makeProceduralTileSource(o);
  if (!inner) return state.SkipWithError(inner.error().message.c_str());
  auto baked = withSkyVisibility(std::shared_ptr<const TileSource>(std::move(*inner)), {border, 1, 16});
  if (!baked) return state.SkipWithError(baked.error().message.c_str());
  std::int64_t x = 0;
  for (auto _ : state) {
    Result<Tile> t = (*baked)->load({x++, 0, 0});
    if (!t) return state.SkipWithError(t.error().message.c_str());
    benchmark::DoNotOptimize(t->skyVisibility.data());
  }
  state.SetItemsProcessed(state.iterations() * samples * samples);
}
BENCHMARK(BM_ProceduralTileWithSkyVisibility)
    ->Args({65, 64})
    ->Args({129, 64})
    ->Args({129, 32})
    ->Unit(benchmark::kMillisecond);

// The exact sweep over a 16 × 16-tile window (2049²) on one thread: what the window's worker adds to its
// prepare step with exact shadows, for the sun of the last frame (azimuth 135°, elevation 30°).
void BM_WindowSunSweep(benchmark::State& state) {
  TileCacheOptions co;
  co.capacityBytes = std::size_t(256) << 20;
  auto cache = TileCache::create(source(129), co);
  if (!cache) return state.SkipWithError(cache.error().message.c_str());
  auto window = TileWindow::create(**cache, {16, 0, 0});
  if (!window) return state.SkipWithError(window.error().message.c_str());
  if (Status s = (*window)->fill({0.0, 0.0}); !s) return state.SkipWithError(s.error().message.c_str());
  const Heightfield& field = *(*window)->current().field;
  std::vector<float> visibility(field.sampleCount());
  SunShadowParams p;
  p.threads = 1;
  for (auto _ : state) {
    if (Status s = computeSunShadows(field, p, {{}, visibility}); !s)
      return state.SkipWithError(s.error().message.c_str());
    benchmark::DoNotOptimize(visibility.data());
  }
}
BENCHMARK(BM_WindowSunSweep)->Unit(benchmark::kMillisecond)->Iterations(5);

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

#ifdef KRAJINA_HAVE_GDAL
std::shared_ptr<const TileSource> mosaic() {
  static const std::shared_ptr<const TileSource> made = [] {
    const std::string vrt = (std::filesystem::temp_directory_path() / "krajina_bench_mosaic.vrt").string();
    std::ofstream out(vrt);
    out << "<VRTDataset rasterXSize=\"1612\" "
           "rasterYSize=\"1376\"><SRS>EPSG:4326</SRS><GeoTransform>-84.41375, "
           "0.000833333333333333, 0, 36.7329166666667, 0, -0.000833333333333333</GeoTransform>"
           "<VRTRasterBand dataType=\"Int16\" band=\"1\">";
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        out << "<SimpleSource><SourceFilename>" KRAJINA_TEST_DATA_DIR "/jacksboro_3s.tif</SourceFilename>"
            << "<SourceBand>1</SourceBand><SrcRect xOff=\"0\" yOff=\"0\" xSize=\"403\" ySize=\"344\"/>"
            << "<DstRect xOff=\"" << c * 403 << "\" yOff=\"" << r * 344
            << "\" xSize=\"403\" ySize=\"344\"/></SimpleSource>";
    out << "</VRTRasterBand></VRTDataset>";
    out.close();
    auto source = openGdalTileSource(vrt, {});
    return source ? std::shared_ptr<const TileSource>(std::move(*source)) : nullptr;
  }();
  return made;
}

void BM_GdalTile(benchmark::State& state) {
  const auto s = mosaic();
  if (!s) return state.SkipWithError("the mosaic did not open");
  std::int64_t k = state.thread_index();
  for (auto _ : state) {
    Result<Tile> t = s->load({k % 12, (k / 12) % 10, 0});  // 12 × 10 tiles of 129² cover the mosaic
    k += state.threads();
    if (!t) return state.SkipWithError(t.error().message.c_str());
    benchmark::DoNotOptimize(t->heights.data());
  }
  state.SetItemsProcessed(state.iterations());  // tiles
}
BENCHMARK(BM_GdalTile)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond);
#endif

}  // namespace
}  // namespace krajina
