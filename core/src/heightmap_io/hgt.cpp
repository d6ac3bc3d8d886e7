// SRTM .hgt tiles: 1201 x 1201 (3 arc-seconds) or 3601 x 3601 (1 arc-second) big-endian int16 metres, row 0
// north, void -32768. The name (N45E006.hgt) gives the south-west sample's centre, on whole degrees; edge
// rows and columns are shared with the neighbouring tiles.
//
// Based on: NASA/USGS "SRTM Topography" documentation (SRTM_Topo.pdf, 2009), §"Data formats" and §"Voids".
// Spacing: the arc step along the WGS 84 meridian at the tile's centre latitude (45° when the name gives
// none; 1" ≈ 30.87 m there); the E–W spacing, which shrinks by cos(latitude), is approximated by it
// (heightmap_io.h).
#include <fmt/format.h>

#include <cctype>
#include <cstring>
#include <filesystem>
#include <limits>

#include "heightmap_io/heightmap_io_internal.h"

namespace krajina::heightmap_io {

std::optional<TileCorner> parseHgtTileName(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  if (name.size() < 7) return std::nullopt;
  auto digits = [&](std::size_t from, std::size_t count) -> std::optional<int> {
    int v = 0;
    for (std::size_t k = from; k < from + count; ++k) {
      if (std::isdigit(static_cast<unsigned char>(name[k])) == 0) return std::nullopt;
      v = v * 10 + (name[k] - '0');
    }
    return v;
  };
  const auto ns = char(std::toupper(static_cast<unsigned char>(name[0])));
  const auto ew = char(std::toupper(static_cast<unsigned char>(name[3])));
  const auto lat = digits(1, 2);
  const auto lon = digits(4, 3);
  if ((ns != 'N' && ns != 'S') || (ew != 'E' && ew != 'W') || !lat || !lon) return std::nullopt;
  // The next character, if any, must end the tile name ("N45E006.hgt", "N45E006.SRTMGL1.hgt").
  if (name.size() > 7 && std::isalnum(static_cast<unsigned char>(name[7])) != 0) return std::nullopt;
  if (*lat > 90 || *lon > 180) return std::nullopt;
  return TileCorner{ns == 'S' ? -*lat : *lat, ew == 'W' ? -*lon : *lon};
}

Result<Raster> loadHgt(const FileInfo& file, const LoadOptions& options) {
  constexpr std::uintmax_t kBytes3 = 1201u * 1201u * 2u;
  constexpr std::uintmax_t kBytes1 = 3601u * 3601u * 2u;
  int side = 0, arc_seconds = 0;
  if (file.size_bytes == kBytes3) {
    side = 1201;
    arc_seconds = 3;
  } else if (file.size_bytes == kBytes1) {
    side = 3601;
    arc_seconds = 1;
  } else {
    return fileError(file.path, fmt::format("an SRTM .hgt tile is 1201 x 1201 (3\") or 3601 x 3601 (1\") "
                                            "big-endian int16 samples, {} or {} bytes; the file has {} bytes",
                                            kBytes3, kBytes1, file.size_bytes));
  }
  if (Status fits = checkRasterSize(file, "HGT", std::uint64_t(side), std::uint64_t(side), options.maxBytes);
      !fits) {
    return fits.error();
  }

  Raster raster;
  raster.width = raster.height = side;
  const std::size_t count = std::size_t(side) * std::size_t(side);
  raster.heights_m.resize(count);
  auto* raw_bytes = reinterpret_cast<std::uint8_t*>(raster.heights_m.data());
  if (Status read = readExactly(file, std::span(raw_bytes, count * 2)); !read) return read.error();
  std::size_t k = count;
  while (k-- > 0) {  // widened in place from the back, as in raw.cpp
    const std::uint8_t* p = raw_bytes + 2 * k;
    const auto v = std::int16_t(std::uint16_t((unsigned(p[0]) << 8) | unsigned(p[1])));
    raster.heights_m[k] = v == -32768 ? std::numeric_limits<float>::quiet_NaN() : float(v);
  }

  raster.format = "hgt";
  const auto corner = parseHgtTileName(file.path);
  const double centre_lat_deg = corner ? double(corner->latitude_deg) + 0.5 : 45.0;
  const double arc_deg = double(arc_seconds) / 3600.0;
  raster.spacing_m = float(arc_deg * metresPerDegreeNorth(centre_lat_deg));
  raster.details = fmt::format(
      "SRTM {}\" tile {} x {}, spacing {:.3f} m N-S at latitude {} (E-W {:.3f} m, "
      "approximated by it)",
      arc_seconds, side, side, *raster.spacing_m, centre_lat_deg,
      arc_deg * metresPerDegreeEast(centre_lat_deg));
  if (corner) {
    raster.latitude_deg = corner->latitude_deg;
    raster.longitude_deg = corner->longitude_deg;
    raster.details += fmt::format(", south-west corner {} {}", corner->latitude_deg, corner->longitude_deg);
    // Sample centres on whole multiples of the arc step from the named corner (the edge rows are shared
    // with the neighbouring tiles), so the pixel corners lie half a step outside the degree square.
    // (Built in one go: member-wise assignment of the short strings trips g++ 12's -Wrestrict false
    // positive.)
    raster.georeference = Georeference{{corner->longitude_deg - 0.5 * arc_deg, arc_deg, 0.0,
                                        corner->latitude_deg + 1.0 + 0.5 * arc_deg, 0.0, -arc_deg},
                                       std::string("EPSG:4326"),
                                       std::string("WGS 84"),
                                       std::string("degree"),
                                       1.0,
                                       std::string("m")};
  } else {
    raster.details += ", no tile name (like N45E006) in the file name: position unknown";
  }
  return raster;
}

}  // namespace krajina::heightmap_io
