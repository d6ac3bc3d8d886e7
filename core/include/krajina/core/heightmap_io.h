// Heightmap loading and saving (SPEC §1.1).
//
// Formats: 8/16-bit greyscale PNG, Mapbox terrain-RGB and Terrarium PNG, headerless RAW (8/16-bit unsigned
// integer or 32-bit float, little/big endian), SRTM .hgt, and GeoTIFF / other rasters through GDAL (when
// built with KRAJINA_HAVE_GDAL). Every failure is an Error naming the file and the problem; nothing is
// allocated for a raster larger than LoadOptions::maxBytes. NaN/Inf and format void values are voids, filled
// by interpolation.
//
// Heights in metres:
//  - greyscale PNG / integer RAW: h = code / (2^bits - 1) · heightRange_m, unless the PNG carries
//    krajina's own metadata (written by saveHeightmapPng16), which gives the exact min, max and spacing back;
//  - float RAW, .hgt, GDAL, terrain-RGB, Terrarium: the file's own metres;
//  - then every format: h · heightScale.
// Spacing: LoadOptions::spacing_m when set, else the file's own (krajina PNG metadata, HGT from the tile's
// arc step, GDAL geotransform), else 10 m. A Heightfield has one spacing for both axes:
//  - SRTM .hgt: the arc step (3" or 1") in metres along the meridian of the WGS 84 ellipsoid at the tile's
//    centre latitude (45° if the name gives none; 1" ≈ 30.87 m there, 30.72 m at the equator). The E–W
//    spacing, which shrinks by cos(latitude), is approximated by the N–S spacing: at 45° N the terrain comes
//    out about 1.41× too wide east–west.
//  - GDAL, geographic CRS (degrees): the pixel size converted to metres at the raster's centre latitude on
//    the CRS's ellipsoid; when the X and Y sizes in metres differ (they do for a square-degree grid away from
//    the equator) the Y (N–S) size is used and `details` says so. Projected CRS: the pixel size times the
//    CRS's linear unit in metres. Band heights in feet (GDAL unit "ft", "US survey foot") become metres.
//
// Detection (HeightmapFormat::Auto): the PNG signature first; then the extension: .png (without the
// signature: an error), .hgt, .r8/.r16/.r32/.raw/.bin, .tif/.tiff/.dem/.asc/.bil/.vrt/.img/.nc/... (GDAL);
// any other file goes to GDAL when built with it, else (or when GDAL cannot open it) "unknown or unsupported
// format".
//
// Memory: the file's size is checked against the limits before anything is read. RAW and HGT are decoded in
// place in the float array (no second copy). A PNG's compressed bytes are held while stb decodes it; stb's
// own working memory is up to about twice the decoded float heights (16-bit RGBA), which maxBytes bounds too.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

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
  int width = 0;  // 0 with height 0: square, inferred from the byte count
  int height = 0;
  int bits = 16;  // 8, 16 (unsigned integers) or 32 (IEEE float)
  bool bigEndian = false;
  // The extension .r8 / .r16 / .r32 (float) sets `bits` (Unity, World Machine and Gaea name their exports
  // so); false: always use `bits`. .raw / .bin (and any other name) always use `bits`.
  bool bitsFromExtension = true;
};

struct LoadOptions {
  HeightmapFormat format = HeightmapFormat::Auto;
  RawOptions raw;
  bool flipVertical = false;       // row 0 of the file becomes the southern edge
  std::optional<float> spacing_m;  // overrides the file's spacing
  float heightRange_m = 1000.0f;   // full integer code range of greyscale PNG / integer RAW, in metres
  float heightScale = 1.0f;        // multiplies every height after decoding
  // Voids (NoData) take this height (before heightScale) instead of being filled by interpolation: e.g. −1 m
  // where a coastal DEM's NoData is the sea, so the sea at 0 m covers it. Unset: filled (fillVoids).
  std::optional<float> voidHeight_m;
  // Also return where the voids were (LoadedHeightmap::voidMask), for a renderer that leaves them as holes;
  // the field's heights there are filled (or voidHeight_m) all the same, for geometry and LOD bounds.
  bool keepVoidMask = false;
  std::size_t maxBytes = std::size_t(1) << 30;  // limit on the decoded float heights (1 GiB)
};

// Where the raster lies on the Earth, as GIS software says it, so outputs can carry it (bake --format tif).
struct Georeference {
  // GDAL's affine transform of the file's (column, row) of pixel corners, row 0 as the loaded field's row 0
  // (flipVertical accounted for): x = gt[0] + col·gt[1] + row·gt[2], y = gt[3] + col·gt[4] + row·gt[5].
  std::array<double, 6> geoTransform{0, 1, 0, 0, 0, 1};
  std::string crs;                // WKT, or an authority code ("EPSG:4326"); empty: none
  std::string crsName;            // for humans: "WGS 84", "NAD83 / UTM zone 15N"; empty: none
  std::string horizontalUnit;     // the CRS's: "degree", "metre", "US survey foot"; empty: unknown
  double horizontalUnit_m = 1.0;  // metres per projected unit (1 for degrees: see spacing above)
  std::string verticalUnit;  // the band's as the file names it ("m", "ft", "US survey foot"); empty: metres
};

struct LoadedHeightmap {
  Heightfield field;
  std::string format;         // "png16", "png8", "raw16le", "hgt", "gdal:GTiff", "terrain-rgb", ...
  std::size_t voidCount = 0;  // samples that were void (NaN/Inf, -32768 in HGT, GDAL NoData) and were filled
  // With LoadOptions::keepVoidMask and voids: 1 where the sample was void, else 0, row-major like the field
  // (after flipVertical); else empty.
  std::vector<std::uint8_t> voidMask;
  // Geographic position (degrees, north and east positive) of the file's south-west sample centre, when the
  // file says: HGT from its name (N45E006.hgt → 45, 6), GDAL from the geotransform and CRS. Not changed by
  // flipVertical.
  std::optional<double> latitude_deg;
  std::optional<double> longitude_deg;
  std::string details;  // one line for humans: bit depth, CRS, where the spacing came from, approximations
  // One line each, naming the file, for what may be wrong and how to fix it (a GDAL raster without a CRS
  // whose geotransform looks like degrees: the spacing it assumed and --spacing). The apps print them on
  // stderr.
  std::vector<std::string> warnings;
  // GDAL rasters with a geotransform, and .hgt tiles named by their corner; absent for PNG and RAW.
  std::optional<Georeference> georeference;
};

Result<LoadedHeightmap> loadHeightmap(const std::string& path, const LoadOptions& options = {});

// "auto", "png", "terrain-rgb", "terrarium", "raw", "hgt", "gdal" (case-insensitive). *ok (may be null) says
// whether the name was known; unknown names give Auto.
HeightmapFormat parseHeightmapFormat(const std::string& name, bool* ok);

// Fills voids (NaN or ±Inf entries) in place by interpolation from the nearest valid samples along rows and
// columns; returns how many there were. Each void takes the linear interpolation between the nearest valid
// samples on either side in its row and in its column, the two averaged with weights 1/gap (the shorter gap
// counts more); a void whose row and column runs reach the border on one side takes the nearest valid value
// instead; voids whose whole row and column are void take the same estimate from the samples filled so far.
// Deterministic (no dependence on the order of work). Scratch memory: about 20 bytes per void.
// Precondition: heights.size() == width · height, width, height >= 1.
// All-void input is an error (nothing to interpolate from).
Result<std::size_t> fillVoids(std::span<float> heights, int width, int height);

// Writes a 16-bit greyscale PNG with krajina metadata (tEXt chunks "krajina:spacing_m", "krajina:min_m",
// "krajina:max_m", as shortest round-trip decimal floats), so loadHeightmap returns the same spacing and the
// heights to within (max - min) / 65535 / 2. Written to a temporary file beside `path` and renamed over it,
// so a failure leaves no half-written file. Non-finite heights or an empty field are errors.
Status saveHeightmapPng16(const std::string& path, const Heightfield& field);

struct HeightStats {
  float min_m = 0, max_m = 0;
  double mean_m = 0;
};
HeightStats computeStats(const Heightfield& field);  // all zero for an empty field

}  // namespace krajina
