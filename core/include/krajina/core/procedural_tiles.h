// The built-in generator (core/generator.h) as a tile source: the infinite procedural terrain of
// `--infinite`. Every sample is the generator's synthesis at its global index (the same domain-warped fBm
// hills, ridged multifractal and mountain mask, at the same world coordinates as a generated map), so tiles
// are seamless by construction: a tile's edges and borders hold exactly its neighbours' samples.
//
// Two differences from generateTerrain, both because a tile cannot see the whole world: the heights are
// normalised by fixed bounds of the synthesis (kProceduralRawLow..kProceduralRawHigh below ↦
// 0..heightRange_m) instead of the map's own minimum and maximum, and there is no hydraulic erosion (a
// droplet crosses tile borders; eroding each tile alone would leave steps at the seams).
#pragma once

#include <cstdint>
#include <memory>

#include "krajina/core/result.h"
#include "krajina/core/tiles.h"

namespace krajina {

struct ProceduralTerrainOptions {
  std::uint64_t seed = 1;
  float heightRange_m = 1200.0f;  // the synthesis's fixed bounds map to [0, heightRange_m]
  TileLayout layout;              // tile size, border, spacing (level 0) and levels
  int threads = 1;                // per tile load (the cache's loader threads already run tiles in parallel)
};

// The synthesis's bounds used for the normalisation: over seeds 1..32 × 1025² samples at 10 m it spans
// −0.563..2.214 (a map's own bounds: −0.56..0.06 low, 1.86..2.21 high), rounded out. A rare sample beyond
// them is not clamped: it goes a little below 0 m or above heightRange_m.
inline constexpr float kProceduralRawLow = -0.6f;
inline constexpr float kProceduralRawHigh = 2.25f;

// The world is finite in float terms: global sample indices stay within ±2^24 (at 10 m, ±167 000 km);
// a tile beyond is an Error naming it. Errors: the layout (validate), heightRange_m not finite and > 0,
// threads < 1.
Result<std::unique_ptr<TileSource>> makeProceduralTileSource(const ProceduralTerrainOptions& options);

}  // namespace krajina
