// loadHeightmap: checks the file and the options, picks the decoder (by signature, then extension, then
// GDAL), and finishes every format the same way: flip, fill voids, scale, spacing. Also parseHeightmapFormat
// and computeStats.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cctype>
#include <cmath>
#include <cstring>
#include <string_view>

#include "heightmap_io/heightmap_io_internal.h"
#include "heightmap_io/png_format.h"
#include "krajina/core/heightmap_io.h"

namespace krajina {
namespace {

using heightmap_io::fileError;
using heightmap_io::FileInfo;
using heightmap_io::Raster;

constexpr float kDefaultSpacing_m = 10.0f;

Status checkOptions(const std::string& path, const LoadOptions& options) {
  if (!std::isfinite(options.heightScale)) {
    return fileError(path, fmt::format("height scale {} is not a finite number", options.heightScale));
  }
  if (!std::isfinite(options.heightRange_m)) {
    return fileError(path, fmt::format("height range {} m is not a finite number", options.heightRange_m));
  }
  if (options.spacing_m && !(std::isfinite(*options.spacing_m) && *options.spacing_m > 0.0f)) {
    return fileError(path, fmt::format("spacing {} m is not a positive number", *options.spacing_m));
  }
  return Ok{};
}

bool isRawExtension(std::string_view ext) {
  return ext == ".r8" || ext == ".r16" || ext == ".r32" || ext == ".raw" || ext == ".bin";
}

// Extensions of rasters GDAL reads and krajina has no native decoder for.
bool isGdalExtension(std::string_view ext) {
  static constexpr std::array<std::string_view, 22> kExtensions = {
      ".tif", ".tiff", ".gtif", ".dem", ".asc", ".bil", ".bip", ".bsq",  ".flt", ".vrt", ".img",
      ".nc",  ".grd",  ".ter",  ".dt0", ".dt1", ".dt2", ".adf", ".sdat", ".xyz", ".rst", ".jp2"};
  return std::find(kExtensions.begin(), kExtensions.end(), ext) != kExtensions.end();
}

Result<Raster> decode(const FileInfo& file, const LoadOptions& options) {
  std::array<std::uint8_t, 8> head{};
  auto head_size = heightmap_io::readPrefix(file, head);
  if (!head_size) return head_size.error();
  const bool png_signature = *head_size == head.size() &&
                             std::memcmp(head.data(), heightmap_io::png::kSignature.data(), head.size()) == 0;
  const std::string ext = lowerExtension(file.path);

  switch (options.format) {
    case HeightmapFormat::Png:
    case HeightmapFormat::TerrainRgb:
    case HeightmapFormat::Terrarium:
      return heightmap_io::loadPng(file, options, options.format);
    case HeightmapFormat::Raw:
      return heightmap_io::loadRaw(file, options);
    case HeightmapFormat::Hgt:
      return heightmap_io::loadHgt(file, options);
    case HeightmapFormat::Gdal:
      return heightmap_io::loadGdal(file, options, false);
    case HeightmapFormat::Auto:
      break;
  }
  if (png_signature || ext == ".png") return heightmap_io::loadPng(file, options, HeightmapFormat::Png);
  if (ext == ".hgt") return heightmap_io::loadHgt(file, options);
  if (isRawExtension(ext)) return heightmap_io::loadRaw(file, options);
  if (isGdalExtension(ext)) return heightmap_io::loadGdal(file, options, false);
  if (heightmap_io::gdalAvailable()) return heightmap_io::loadGdal(file, options, true);
  return fileError(file.path,
                   fmt::format("unknown or unsupported format (extension '{}'; krajina reads .png, "
                               ".hgt, .r8/.r16/.r32/.raw/.bin natively, and GeoTIFF and other rasters "
                               "only when built with GDAL)",
                               ext));
}

constexpr float kMaxAbsHeight_m = 1.0e7f;  // above terrain-RGB's largest code, 1677 km

void flipRows(std::vector<float>& heights, int width, int height) {
  const auto w = std::size_t(width);
  for (int top = 0, bottom = height - 1; top < bottom; ++top, --bottom) {
    std::swap_ranges(heights.begin() + std::ptrdiff_t(std::size_t(top) * w),
                     heights.begin() + std::ptrdiff_t(std::size_t(top) * w + w),
                     heights.begin() + std::ptrdiff_t(std::size_t(bottom) * w));
  }
}

}  // namespace

Result<LoadedHeightmap> loadHeightmap(const std::string& path, const LoadOptions& options) {
  auto file = heightmap_io::statFile(path);
  if (!file) return file.error();
  if (Status valid = checkOptions(path, options); !valid) return valid.error();
  auto decoded = decode(*file, options);
  if (!decoded) return decoded.error();
  Raster& raster = *decoded;
  assert(raster.width >= 2 && raster.height >= 2);
  assert(raster.heights_m.size() == std::size_t(raster.width) * std::size_t(raster.height));

  if (options.flipVertical) {
    flipRows(raster.heights_m, raster.width, raster.height);
    if (raster.georeference) {  // row r of the field is row (height − 1 − r) of the file
      std::array<double, 6>& gt = raster.georeference->geoTransform;
      gt[0] += double(raster.height) * gt[2];
      gt[3] += double(raster.height) * gt[5];
      gt[2] = -gt[2];
      gt[5] = -gt[5];
    }
  }
  // A finite height beyond ±10 000 km is garbage (a float file read with the wrong layout, a corrupt raster):
  // refused here, before interpolating voids between two such values could overflow to infinity (found by
  // the GDAL fuzz harness: 7.7e37 m next to a NoData sample).
  for (std::size_t k = 0; k < raster.heights_m.size(); ++k) {
    const float h = raster.heights_m[k];
    if (std::isfinite(h) && std::abs(h) > kMaxAbsHeight_m) {
      return fileError(
          path, fmt::format("sample ({}, {}): height {} m is beyond ±10 000 km (wrong format, layout or "
                            "scale?)",
                            k % std::size_t(raster.width), k / std::size_t(raster.width), h));
    }
  }
  std::vector<std::uint8_t> void_mask;
  if (options.keepVoidMask) {
    void_mask.resize(raster.heights_m.size());
    bool any = false;
    for (std::size_t k = 0; k < void_mask.size(); ++k)
      any |= (void_mask[k] = !std::isfinite(raster.heights_m[k]));
    if (!any) void_mask.clear();
  }
  Result<std::size_t> voids = std::size_t(0);
  if (options.voidHeight_m) {
    for (float& h : raster.heights_m) {
      if (!std::isfinite(h)) h = *options.voidHeight_m, ++*voids;
    }
  } else {
    voids = fillVoids(raster.heights_m, raster.width, raster.height);
  }
  if (!voids) return fileError(path, voids.error().message);
  if (options.heightScale != 1.0f) {
    for (float& h : raster.heights_m) {
      h *= options.heightScale;
      if (!std::isfinite(h)) {
        return fileError(path,
                         fmt::format("height scale {} makes heights overflow a float", options.heightScale));
      }
    }
  }

  float spacing_m = kDefaultSpacing_m;
  std::string spacing_source = "default";
  if (options.spacing_m) {
    spacing_m = *options.spacing_m;
    spacing_source = "from the options";
  } else if (raster.spacing_m) {
    spacing_m = *raster.spacing_m;
    spacing_source = "from the file";
  }
  if (!(std::isfinite(spacing_m) && spacing_m > 0.0f)) {
    return fileError(
        path, fmt::format("the file's spacing {} m is not a positive number; pass a spacing", spacing_m));
  }

  LoadedHeightmap out;
  out.format = std::move(raster.format);
  out.voidCount = *voids;
  out.voidMask = std::move(void_mask);
  out.latitude_deg = raster.latitude_deg;
  out.georeference = std::move(raster.georeference);
  out.longitude_deg = raster.longitude_deg;
  out.details = fmt::format("{}; spacing {} m ({}); voids filled: {}", raster.details, spacing_m,
                            spacing_source, *voids);
  if (raster.spacing_warning && !options.spacing_m)
    out.warnings.push_back(path + ": " + *raster.spacing_warning);
  out.field = Heightfield(raster.width, raster.height, spacing_m, std::move(raster.heights_m));
  return out;
}

HeightmapFormat parseHeightmapFormat(const std::string& name, bool* ok) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  struct Entry {
    std::string_view name;
    HeightmapFormat format;
  };
  static constexpr std::array<Entry, 7> kNames = {{{"auto", HeightmapFormat::Auto},
                                                   {"png", HeightmapFormat::Png},
                                                   {"terrain-rgb", HeightmapFormat::TerrainRgb},
                                                   {"terrarium", HeightmapFormat::Terrarium},
                                                   {"raw", HeightmapFormat::Raw},
                                                   {"hgt", HeightmapFormat::Hgt},
                                                   {"gdal", HeightmapFormat::Gdal}}};
  for (const Entry& entry : kNames) {
    if (entry.name == lower) {
      if (ok != nullptr) *ok = true;
      return entry.format;
    }
  }
  if (ok != nullptr) *ok = false;
  return HeightmapFormat::Auto;
}

HeightStats computeStats(const Heightfield& field) {
  HeightStats stats;
  const std::span<const float> heights = field.heights();
  if (heights.empty()) return stats;
  stats.min_m = stats.max_m = heights[0];
  double sum = 0.0;
  for (const float h : heights) {
    stats.min_m = std::min(stats.min_m, h);
    stats.max_m = std::max(stats.max_m, h);
    sum += double(h);
  }
  stats.mean_m = sum / double(heights.size());
  return stats;
}

}  // namespace krajina
