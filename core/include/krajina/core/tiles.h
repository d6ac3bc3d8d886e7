// Terrain in tiles: the seam between where heights come from (a tile source: the procedural generator, later
// a GDAL mosaic) and what keeps them in memory (core/tile_cache.h) and shows them (core/tile_window.h).
//
// The tiled world: tile (x, z) at level L holds samples×samples heights at spacing_m·2^L; neighbours share
// their edge samples, so tile (x, z)'s sample (i, j), 0 ≤ i, j < samples, is the world's global sample
// (x·(samples−1) + i, z·(samples−1) + j) of its level, at world x = that · spacing_m·2^L metres (z likewise;
// krajina's axes: x east, z south). A tile also carries `border` samples beyond its edges on every side:
// copies of its neighbours' samples (for normals and filters that reach across the seam).
#pragma once

#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "krajina/core/result.h"

namespace krajina {

struct TileKey {
  std::int64_t x = 0, z = 0;  // tile column (east) and row (south)
  int level = 0;              // 0: the finest; level L has 2^L times the spacing and extent
  auto operator<=>(const TileKey&) const = default;
};

struct TileKeyHash {
  std::size_t operator()(const TileKey& k) const {
    std::size_t h = std::hash<std::int64_t>{}(k.x);
    h ^= std::hash<std::int64_t>{}(k.z) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    return h ^ (std::size_t(k.level) * 0xff51afd7ed558ccdull);
  }
};

std::string describe(const TileKey& key);  // "tile (x, z) level L"

struct TileLayout {
  int samples = 129;  // per side, both shared edges included; 2^n + 1 (so a tile suits every LOD method)
  int border = 1;     // samples beyond each edge, copied from the neighbours (at most 256)
  float spacing_m = 10.0f;  // level 0's metres per sample
  int levels = 1;           // levels 0 .. levels − 1
  bool voidMasks = false;   // every tile carries its void mask (Tile::voids; --nodata hole)
  // Every tile carries its sky visibility (Tile::skyVisibility, 2 bytes a sample; core/tile_bakes.h).
  bool skyVisibility = false;

  int stride() const { return samples + 2 * border; }  // stored samples per row
  std::size_t tileBytes() const {
    return std::size_t(stride()) * std::size_t(stride()) * (sizeof(float) + (voidMasks ? 1 : 0)) +
           (skyVisibility ? std::size_t(samples) * std::size_t(samples) * sizeof(std::uint16_t) : 0);
  }
  double spacingAt(int level) const { return double(spacing_m) * double(std::int64_t(1) << level); }
  double tileExtent_m(int level) const { return double(samples - 1) * spacingAt(level); }
};

// Errors: samples not 2^n + 1 in [17, 4097], border outside [0, 256], spacing not finite in (0, 100 km],
// levels outside [1, 16].
Status validate(const TileLayout& layout);

struct Tile {
  TileKey key;
  int samples = 0, border = 0;
  std::vector<float> heights;  // stride² (stride = samples + 2·border), row-major, north-west border first
  float minHeight = 0.0f, maxHeight = 0.0f;  // over the samples inside the edges
  // With TileLayout::voidMasks: stride², like heights, 1 where the source had no data (the height there is
  // filled); empty otherwise.
  std::vector<std::uint8_t> voids;
  // With TileLayout::skyVisibility: samples², row-major, the samples inside the edges only (no border),
  // the fraction of the sky visible as value / 65535 (core/tile_bakes.h); empty otherwise.
  std::vector<std::uint16_t> skyVisibility;

  int stride() const { return samples + 2 * border; }
  // Sample (i, j) of the tile, −border ≤ i, j < samples + border.
  float at(int i, int j) const {
    return heights[std::size_t(j + border) * std::size_t(stride()) + std::size_t(i + border)];
  }
  // Row j's samples from column −border on (stride() of them).
  const float* row(int j) const { return heights.data() + std::size_t(j + border) * std::size_t(stride()); }
  std::size_t bytes() const {
    return heights.size() * sizeof(float) + voids.size() + skyVisibility.size() * sizeof(std::uint16_t);
  }
  void updateRange();
};

// The tiles of a level that hold a finite world's samples: [x0, x1) × [z0, z1); the world's samples from
// tile (x0, z0)'s first: samplesX × samplesZ (a window spanning the world is cut there).
struct TileRange {
  std::int64_t x0 = 0, z0 = 0, x1 = 0, z1 = 0;
  std::int64_t samplesX = 0, samplesZ = 0;
  bool contains(const TileKey& k) const { return k.x >= x0 && k.x < x1 && k.z >= z0 && k.z < z1; }
};

// Where tiles come from. load() is called from the cache's loader threads at once: it must be thread-safe,
// and deterministic (the same key gives the same heights on every call), and must not depend on what was
// loaded before. A key the source does not cover (outside its levels or its world) is an Error naming it.
class TileSource {
 public:
  virtual ~TileSource() = default;
  virtual const TileLayout& layout() const = 0;
  virtual Result<Tile> load(const TileKey& key) const = 0;
  virtual std::string name() const = 0;  // for messages and reports
  // A finite world (a raster): the tiles that hold its samples. The window stays inside them where it fits,
  // requests no prefetch beyond them, and, where it spans the whole world, ends at its last sample; a tile
  // outside may still be loaded (a window wider than the world), and holds the world's edge samples
  // repeated. None: the world is endless.
  virtual std::optional<TileRange> coverage(int /*level*/) const { return std::nullopt; }
};

}  // namespace krajina
