// The generator as a tile source (procedural_tiles.h).
#include "krajina/core/procedural_tiles.h"

#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "generator/synthesis.h"

namespace krajina {
namespace {

// Global sample indices up to 2^24 convert to float exactly, so x = float(i)·spacing is the same on every
// tile that holds sample i.
constexpr std::int64_t kMaxGlobalIndex = std::int64_t(1) << 24;

class ProceduralTileSource final : public TileSource {
 public:
  explicit ProceduralTileSource(const ProceduralTerrainOptions& o) : o_(o) {}

  const TileLayout& layout() const override { return o_.layout; }
  std::string name() const override {
    return fmt::format("procedural (seed {}, {} m, {} m per sample)", o_.seed, o_.heightRange_m,
                       o_.layout.spacing_m);
  }

  Result<Tile> load(const TileKey& key) const override {
    const TileLayout& l = o_.layout;
    if (key.level < 0 || key.level >= l.levels)
      return Error{fmt::format("{}: {}: the source has levels 0..{}", name(), describe(key), l.levels - 1)};
    const std::int64_t step = l.samples - 1;
    // In the finest grid's indices (a coarser level's sample i is its sample i·2^level).
    const std::int64_t limit = ((kMaxGlobalIndex >> key.level) - l.samples - l.border) / step;
    if (std::llabs(key.x) > limit || std::llabs(key.z) > limit) {
      return Error{fmt::format("{}: {}: beyond the procedural world (tiles −{}..{} on each axis, ±{:.0f} km)",
                               name(), describe(key), limit, limit,
                               double(limit) * l.tileExtent_m(key.level) / 1000.0)};
    }
    Tile tile;
    tile.key = key;
    tile.samples = l.samples;
    tile.border = l.border;
    const int stride = l.stride();
    tile.heights.resize(std::size_t(stride) * std::size_t(stride));
    // A coarser level is the finest grid seen every 2^level samples: its samples are the finest level's
    // at the same places, bit for bit (synthesiseRegionStepped).
    generator::synthesiseRegionStepped(o_.seed, l.spacing_m, 1 << key.level, key.x * step - l.border,
                                       key.z * step - l.border, stride, stride, tile.heights, o_.threads);
    const float scale = o_.heightRange_m / (kProceduralRawHigh - kProceduralRawLow);
    for (float& h : tile.heights) h = (h - kProceduralRawLow) * scale;
    tile.updateRange();
    return tile;
  }

 private:
  ProceduralTerrainOptions o_;
};

}  // namespace

Result<std::unique_ptr<TileSource>> makeProceduralTileSource(const ProceduralTerrainOptions& o) {
  if (Status s = validate(o.layout); !s) return s.error();
  if (!std::isfinite(o.heightRange_m) || o.heightRange_m <= 0.0f)
    return Error{
        fmt::format("procedural tiles: height range {} m: must be a finite number > 0", o.heightRange_m)};
  if (o.threads < 1) return Error{fmt::format("procedural tiles: threads = {}: must be >= 1", o.threads)};
  return std::unique_ptr<TileSource>(new ProceduralTileSource(o));
}

}  // namespace krajina
