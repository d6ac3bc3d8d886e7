// Heightmap loading and saving (SPEC §1.1).
//
// Formats: 8/16-bit greyscale PNG, Mapbox terrain-RGB and Terrarium PNG, headerless RAW (8/16-bit unsigned
// integer or 32-bit float, little/big endian), SRTM .hgt, and GeoTIFF / other rasters through GDAL (when built
// with KRAJINA_HAVE_GDAL). Every failure is an Error naming the file and the problem; nothing is allocated for
// a raster larger than LoadOptions::maxBytes. NaN/Inf and format void values are voids, filled by interpolation.
//
// Heights in metres:
//  - greyscale PNG / integer RAW: h = code / (2^bits - 1) · heightRange_m, unless the PNG carries krajina's own
//    metadata (written by saveHeightmapPng16), which gives the exact min, max and spacing back;
//  - float RAW, .hgt, GDAL, terrain-RGB, Terrarium: the file's own metres;
//  - then every format: h · heightScale.
// Spacing: LoadOptions::spacing_m when set, else the file's own (krajina PNG metadata, HGT from the tile's arc
// step, GDAL geotransform), else 10 m.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "krajina/core/heightfield.h"
#include "krajina/core/result.h"

namespace krajina {

enum class HeightmapFormat {
  Auto,        // by signature and extension
  Png,         // greyscale 8/16-bit
  TerrainRgb,  // Mapbox: h = -10000 + (R·65536 + G·256 + B)·0.1
  Terrarium,   // h = R·256 + G + B/256 - 32768
  Raw,
  Hgt,
  Gdal,
};

struct RawOptions {
  int width = 0;   // 0 with height 0: square, inferred from the byte count
  int height = 0;
  int bits = 16;   // 8, 16 (unsigned integers) or 32 (IEEE float)
  bool bigEndian = false;
};

struct LoadOptions {
  HeightmapFormat format = HeightmapFormat::Auto;
  RawOptions raw;
  bool flipVertical = false;            // row 0 of the file becomes the southern edge
  std::optional<float> spacing_m;       // overrides the file's spacing
  float heightRange_m = 1000.0f;        // full integer code range of greyscale PNG / integer RAW, in metres
  float heightScale = 1.0f;             // multiplies every height after decoding
  std::size_t maxBytes = std::size_t(1) << 30;  // limit on the decoded float heights (1 GiB)
};

struct LoadedHeightmap {
  Heightfield field;
  std::string format;        // "png16", "png8", "raw16le", "hgt", "gdal:GTiff", "terrain-rgb", ...
  std::size_t voidCount = 0; // samples that were void (NaN/Inf, -32768 in HGT, GDAL NoData) and were filled
};

Result<LoadedHeightmap> loadHeightmap(const std::string& path, const LoadOptions& options = {});

HeightmapFormat parseHeightmapFormat(const std::string& name, bool* ok);  // "auto", "png", "raw", ...

// Fills voids (NaN entries) in place by interpolation from the nearest valid samples along rows and columns;
// returns how many there were. All-void input is an error (nothing to interpolate from).
Result<std::size_t> fillVoids(std::span<float> heights, int width, int height);

// Writes a 16-bit greyscale PNG with krajina metadata (tEXt chunks: spacing, min and max height in metres), so
// loadHeightmap returns the same spacing and the heights to within (max - min) / 65535 / 2.
Status saveHeightmapPng16(const std::string& path, const Heightfield& field);

struct HeightStats {
  float min_m = 0, max_m = 0;
  double mean_m = 0;
};
HeightStats computeStats(const Heightfield& field);

}  // namespace krajina
