// Private to core/src/heightmap_io: what each format's decoder returns to loadHeightmap (load.cpp), and the
// file helpers they share (file_util.cpp).
//
// A decoder checks the size (dimensions × 4 bytes of float heights against LoadOptions::maxBytes) before it
// allocates, turns the file's samples into metres (before heightScale), marks voids as NaN and leaves row 0
// as the file's first row. load.cpp then flips, fills voids, scales and picks the spacing.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "krajina/core/file_io.h"
#include "krajina/core/heightmap_io.h"
#include "krajina/core/result.h"

namespace krajina::heightmap_io {

// Metres per degree of latitude (along the meridian) and of longitude (along the parallel) at a latitude, on
// an ellipsoid of semi-major axis a and inverse flattening 1/f (WGS 84 by default; 1/f = 0: a sphere).
// Meridional radius M = a(1-e²)/(1-e² sin²φ)^(3/2), prime-vertical radius N = a/(1-e² sin²φ)^(1/2) (any
// geodesy text, e.g. Snyder 1987, "Map Projections — A Working Manual", eq. 4-18 and 4-20); one arc-second of
// latitude is 30.72 m at the equator, 30.87 m at 45° and 31.03 m at the poles.
inline constexpr double kWgs84SemiMajor_m = 6378137.0;
inline constexpr double kWgs84InverseFlattening = 298.257223563;
inline constexpr double kPi = 3.14159265358979323846;

inline double eccentricitySquared(double inverse_flattening) {
  if (inverse_flattening <= 0.0) return 0.0;
  const double f = 1.0 / inverse_flattening;
  return f * (2.0 - f);
}
inline double metresPerDegreeNorth(double latitude_deg, double a_m = kWgs84SemiMajor_m,
                                   double inverse_flattening = kWgs84InverseFlattening) {
  const double e2 = eccentricitySquared(inverse_flattening);
  const double s = std::sin(latitude_deg * kPi / 180.0);
  return kPi / 180.0 * a_m * (1.0 - e2) / std::pow(1.0 - e2 * s * s, 1.5);
}
inline double metresPerDegreeEast(double latitude_deg, double a_m = kWgs84SemiMajor_m,
                                  double inverse_flattening = kWgs84InverseFlattening) {
  const double e2 = eccentricitySquared(inverse_flattening);
  const double s = std::sin(latitude_deg * kPi / 180.0);
  return kPi / 180.0 * a_m * std::cos(latitude_deg * kPi / 180.0) / std::sqrt(1.0 - e2 * s * s);
}

struct Raster {
  int width = 0;
  int height = 0;
  std::vector<float> heights_m;    // width · height, row-major, NaN = void
  std::string format;              // LoadedHeightmap::format
  std::optional<float> spacing_m;  // the file's own spacing, if it has one
  std::optional<double> latitude_deg;
  std::optional<double> longitude_deg;
  std::string details;
  // Why the file's spacing may be wrong (LoadedHeightmap::warnings), when no spacing is given in the options.
  std::optional<std::string> spacing_warning;
  std::optional<Georeference> georeference;  // LoadedHeightmap::georeference, row 0 = the file's first row
};

struct FileInfo {
  std::string path;           // as the caller gave it; every message starts with it
  std::uintmax_t size_bytes;  // checked: a regular file
};

// "<path>: <what>".
Error fileError(const std::string& path, const std::string& what);

// Refuses missing files, directories and anything that is not a regular file, naming the file.
Result<FileInfo> statFile(const std::string& path);

// Reads up to prefix.size() bytes from the start; returns how many were read.
Result<std::size_t> readPrefix(const FileInfo& file, std::span<std::uint8_t> prefix);

// Reads exactly out.size() bytes from the start of the file into out (the caller sized it from FileInfo).
Status readExactly(const FileInfo& file, std::span<std::uint8_t> out);

// Checks width × height float heights against maxBytes without overflow; the message names the dimensions,
// the byte count and the limit. `where` is the position for the message ("IHDR", "raster", ...).
Status checkRasterSize(const FileInfo& file, const char* where, std::uint64_t width, std::uint64_t height,
                       std::size_t max_bytes);

// The decoders. `format` is the one asked for, or the one Auto detection picked.
Result<Raster> loadPng(const FileInfo& file, const LoadOptions& options, HeightmapFormat format);
Result<Raster> loadRaw(const FileInfo& file, const LoadOptions& options);
Result<Raster> loadHgt(const FileInfo& file, const LoadOptions& options);

// GDAL: `fallback` is true when Auto detection found nothing else that claims the file, so a failure to open
// reads "unknown or unsupported format". Without KRAJINA_HAVE_GDAL it returns an Error saying so.
Result<Raster> loadGdal(const FileInfo& file, const LoadOptions& options, bool fallback);
bool gdalAvailable();

// SRTM tile name ("N45E006", case-insensitive, at the start of the file's name) → south-west corner, degrees.
struct TileCorner {
  int latitude_deg;
  int longitude_deg;
};
std::optional<TileCorner> parseHgtTileName(const std::string& path);

}  // namespace krajina::heightmap_io
