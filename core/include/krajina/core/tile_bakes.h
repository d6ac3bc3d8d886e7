// Bakes per tile for streamed terrain (core/tiles.h, core/tile_window.h): each tile's sky visibility (ambient
// occlusion, core/sky_visibility.h) computed by the tile cache's loader threads over the tile and a border of
// its neighbours' samples, so the horizons cross tile seams, and kept with the tile in the cache (counted
// under its cap: 2 bytes a sample), so a window move bakes only the tiles it loads.
//
// withSkyVisibility(inner, options) wraps a source whose layout has border = options.border (it is read with
// that border: B samples beyond each edge) and serves its tiles with border options.keepBorder (the rest
// cut off after the bake) and TileLayout::skyVisibility set. A tile's bake is computeSkyVisibility over its
// (samples + 2B)² patch — cut, for a finite world (TileSource::coverage), to the world's samples, so the
// world's edge is the edge of terrain as for the whole map's bake, not its edge repeated — kept for the
// samples inside the tile's edges. Texels beyond a finite world's samples (a window at its far edge) take 1.
//
// What the border bounds: a texel's horizon is searched over the patch only, at least B samples (B ·
// spacing metres) from a texel on the tile's edge, B + samples − 1 from one on the far edge; an occluder
// beyond that is missed. Against the whole map's bake (no range limit) the difference is that of the far
// horizons; gdal_tiles_test.cpp and tiles_test.cpp measure it and hold it to a tolerance. The stored value
// is quantised to 1/65535.
//
// Cost on a loader thread (one thread per bake): the sweeps of (samples + 2B)² texels with 16 directions;
// core/bench/tiles_bench.cpp measures it.
#pragma once

#include <memory>

#include "krajina/core/result.h"
#include "krajina/core/tiles.h"

namespace krajina {

struct TileSkyVisibilityOptions {
  int border = 64;      // B: the inner source's border, the neighbours' samples each bake sees
  int keepBorder = 1;   // the border of the tiles served (≤ border)
  int directions = 16;  // 8 or 16 (SkyVisibilityParams)
};

// Errors: a null inner source, its layout's border not options.border, a keepBorder outside [0, border],
// directions not 8 or 16, an inner layout that already carries sky visibility.
Result<std::shared_ptr<const TileSource>> withSkyVisibility(std::shared_ptr<const TileSource> inner,
                                                            const TileSkyVisibilityOptions& options = {});

// A tile's sky visibility as a fraction (Tile::skyVisibility's value / 65535).
inline float skyVisibilityValue(std::uint16_t stored) {
  return float(stored) * (1.0f / 65535.0f);
}

}  // namespace krajina
