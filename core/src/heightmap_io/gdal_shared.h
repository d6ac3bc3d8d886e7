// Private to core/src: the parts of the GDAL loader (gdal.cpp) that the GDAL tile source
// (tiles/gdal_tiles.cpp) shares, so a streamed tile converts units, NoData, masks and the CRS exactly as the
// whole-raster loader does.
#pragma once

#ifdef KRAJINA_HAVE_GDAL

#include <gdal.h>

#include <memory>
#include <span>
#include <string>

#include "heightmap_io/gdal_errors.h"
#include "heightmap_io/heightmap_io_internal.h"

namespace krajina::heightmap_io {

void registerGdalDriversOnce();

struct DatasetCloser {
  void operator()(void* dataset) const { GDALClose(static_cast<GDALDatasetH>(dataset)); }
};
using DatasetPtr = std::unique_ptr<void, DatasetCloser>;

// Fills raster.spacing_m (when the file has a usable geotransform), the position, the georeference and the
// details (raster.width and raster.height must be set).
void georeference(GDALDatasetH dataset, Raster& raster);

// How band 1's stored values become metres.
struct BandUnits {
  bool has_nodata = false;
  double nodata = 0.0;
  bool scaled = false;
  double scale = 1.0, offset = 0.0;
  std::string unit;  // as the file names it
  double unit_m = 1.0;
};
BandUnits bandUnits(GDALRasterBandH band);
// Samples read as float32 equal to NoData → NaN.
void applyNoData(const BandUnits& units, std::span<float> heights);
// Scale, offset and vertical unit → metres.
void applyScaleAndUnit(const BandUnits& units, std::span<float> heights);
// ", NoData …, scale …, heights in 'ft' converted to metres" (what applies).
std::string describeUnits(const BandUnits& units);
// Voids (NaN) from the band's mask when it is not the NoData value: an alpha band, a per-dataset mask or an
// explicit mask band, read for the window (x0, y0, w, h); value 0 = invalid.
Status applyMask(const std::string& path, GDALRasterBandH band, int x0, int y0, int w, int h,
                 std::span<float> heights, const ScopedGdalErrors& errors);

}  // namespace krajina::heightmap_io

#endif
