// Writing images and GIS rasters: PNG through libspng (zlib level 1 by default: a bake's PNGs are written
// ~4× faster than by stb's encoder for ~15 % larger files) and GeoTIFF through GDAL (with the source's
// geotransform and CRS, so a GIS overlays a bake on its DEM).
//
// Samples are interleaved (pixel by pixel, channel by channel), the top row first, 8- or 16-bit unsigned
// integers (16-bit in the machine's byte order) or 32-bit floats (GeoTIFF only).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "krajina/core/heightmap_io.h"
#include "krajina/core/result.h"

namespace krajina {

enum class SampleType { UInt8, UInt16, Float32 };

struct RasterView {
  int width = 0, height = 0;
  int channels = 1;  // 1 (grey), 3 (RGB); GeoTIFF: any >= 1 bands
  SampleType type = SampleType::UInt8;
  std::span<const std::byte> data;  // width · height · channels samples
};

// PNG (grey or RGB, 8 or 16 bits). zlib_level 0..9. Errors name the file. Writes the whole file at once.
Status writePng(const std::string& path, const RasterView& image, int zlib_level = 1);

// Whether writeGeoTiff can work (krajina built with GDAL).
bool geoTiffAvailable();

// A GeoTIFF (uncompressed, pixel-interleaved) with `georef`'s geotransform and CRS when given. Errors name
// the file (GDAL's message included); without GDAL always an error.
Status writeGeoTiff(const std::string& path, const RasterView& image, const Georeference* georef);

}  // namespace krajina
