// A raster larger than memory as a tile source (core/tiles.h): any GDAL raster read window by window — a
// virtual mosaic (.vrt of SRTM tiles), a tiled or overviewed GeoTIFF / Cloud-Optimized GeoTIFF, or a
// directory of .hgt (or, with none, .tif) tiles, which is mosaicked by an in-memory VRT (GDALBuildVRT;
// nothing is written beside the user's data).
//
// World placement: the raster's pixel (col, row), row 0 its first (north) row, is global sample (col, row) of
// level 0, so tile (x, z) holds pixels x·(samples−1) − border … and a whole load of the same raster
// (loadHeightmap) has the same sample at the same place: a streamed window equals the whole raster's
// rectangle under it bit for bit when the raster has no voids. Samples beyond the raster repeat its edge
// sample. coverage() is the tiles that hold the raster's samples.
//
// Heights and spacing as loadHeightmap: band 1 as float32, NoData and the mask → voids, scale/offset and feet
// → metres, then heightScale; the spacing from the geotransform and CRS (or the options), measured on the
// whole mosaic; the same warnings. Voids: voidHeight_m when given (as the whole loader), else each tile is
// re-read with `voidMargin` more samples on every side and filled there by fillVoids — close to, but not bit
// for bit, the whole raster's fill, and a void wider than the margin can show a step at a tile seam; a tile
// with no valid sample at all takes 0 m (the sea of a mosaic with missing ocean tiles).
//
// Threads: GDAL datasets are not thread-safe; each load takes a dataset handle of its own from a pool (opened
// on first need, one per concurrent loader), so loader threads never share one.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "krajina/core/heightmap_io.h"
#include "krajina/core/result.h"
#include "krajina/core/tiles.h"

namespace krajina {

struct GdalTileOptions {
  int samples = 129;               // TileLayout::samples
  int border = 1;                  // TileLayout::border
  std::optional<float> spacing_m;  // overrides the raster's own
  float heightScale = 1.0f;
  std::optional<float> voidHeight_m;  // voids take it (before heightScale); unset: filled per tile
  int voidMargin = 32;                // samples read around a tile with voids to fill them from
  // Every tile carries its void mask (TileLayout::voidMasks, Tile::voids: 1 where the raster had NoData or
  // its mask says so, before the fill), for --nodata hole; the tiles' bytes grow by a quarter (5 a sample,
  // not 4).
  bool keepVoids = false;
  // TileLayout::levels: level L holds every 2^L-th pixel of the raster (its sample g is pixel g·2^L), read
  // from an overview of factor 2^L when the raster has one (bilinearly at the sample's place), else from the
  // raster's own pixels, r² of them per sample read (GdalTiles' read()). Its coverage is the raster's.
  int levels = 1;
};

struct GdalMosaicInfo {
  int width = 0, height = 0;  // the whole raster's pixels
  float spacing_m = 0.0f;
  float minHeight_m = 0.0f, maxHeight_m = 0.0f;  // GDAL's approximate statistics (a sample of the raster or
                                                 // its overviews), after the conversions and heightScale
  std::string format;                            // "gdal:VRT", "gdal:GTiff", …
  std::string details;                           // as LoadedHeightmap::details
  std::vector<std::string> warnings;             // as LoadedHeightmap::warnings
  std::size_t sources = 1;                       // files behind it (a mosaic's tiles)
  std::optional<Georeference> georeference;
  std::optional<double> latitude_deg, longitude_deg;  // the south-west sample's, as LoadedHeightmap's
};

class GdalTileSource : public TileSource {
 public:
  const GdalMosaicInfo& info() const { return info_; }

 protected:
  GdalMosaicInfo info_;
};

// Errors, each naming the path: a missing file or directory; a directory without .hgt / .tif files; a file
// GDAL cannot open; a VRT naming a source file that does not exist; a directory's tiles of different pixel
// sizes or CRSs (the two files named); a raster without a band, smaller than 2 × 2 or wider than 2^24
// samples; no valid height in GDAL's statistics sample (no data at all); a spacing that is not positive;
// bad options (samples not 2^n + 1, border, margin). Without GDAL: an Error saying so.
Result<std::unique_ptr<GdalTileSource>> openGdalTileSource(const std::string& path,
                                                           const GdalTileOptions& options = {});

}  // namespace krajina
