// writeGeoTiff through GDAL's GTiff driver (raster_write.h). Based on: the GDAL C API (GDALCreate,
// GDALDatasetRasterIO with pixel/line/band spacing for interleaved buffers, GDALSetGeoTransform,
// OSRSetFromUserInput for WKT or "EPSG:n"). GDAL's messages go into the Error, never to stderr.
#include "krajina/core/raster_write.h"

#ifdef KRAJINA_HAVE_GDAL

#include <fmt/format.h>
#include <gdal.h>
#include <ogr_srs_api.h>
#include "heightmap_io/gdal_errors.h"

#include <filesystem>
#include <mutex>
#include <vector>

namespace krajina {
namespace {

GDALDataType gdalType(SampleType t) {
  switch (t) {
    case SampleType::UInt8:
      return GDT_Byte;
    case SampleType::UInt16:
      return GDT_UInt16;
    case SampleType::Float32:
      return GDT_Float32;
  }
  return GDT_Byte;
}

std::size_t sampleBytes(SampleType t) {
  return t == SampleType::UInt8 ? 1 : t == SampleType::UInt16 ? 2 : 4;
}

}  // namespace

bool geoTiffAvailable() {
  return true;
}

Status writeGeoTiff(const std::string& path, const RasterView& image, const Georeference* georef) {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
  if (image.width < 1 || image.height < 1 || image.channels < 1)
    return Error{
        fmt::format("{}: empty image {} x {} x {}", path, image.width, image.height, image.channels)};
  const std::size_t sample = sampleBytes(image.type);
  const std::size_t bytes =
      std::size_t(image.width) * std::size_t(image.height) * std::size_t(image.channels) * sample;
  if (image.data.size() != bytes)
    return Error{
        fmt::format("{}: {} bytes of samples for {} bytes of image", path, image.data.size(), bytes)};
  heightmap_io::ScopedGdalErrors errors;
  GDALDriverH driver = GDALGetDriverByName("GTiff");
  if (driver == nullptr) return Error{path + ": GDAL has no GTiff driver"};
  // Written beside the target and renamed over it: a failure leaves no half-written file.
  const std::string temporary = path + ".partial.tif";
  const char* options[] = {image.channels > 1 ? "INTERLEAVE=PIXEL" : nullptr, nullptr};
  GDALDatasetH ds = GDALCreate(driver, temporary.c_str(), image.width, image.height, image.channels,
                               gdalType(image.type), const_cast<char**>(options));
  if (ds == nullptr) return Error{fmt::format("{}: GDAL cannot create it: {}", path, errors.message())};
  bool ok = true;
  if (georef) {
    std::array<double, 6> gt = georef->geoTransform;
    ok = GDALSetGeoTransform(ds, gt.data()) == CE_None;
    if (ok && !georef->crs.empty()) {
      OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
      ok = OSRSetFromUserInput(srs, georef->crs.c_str()) == OGRERR_NONE &&
           GDALSetSpatialRef(ds, srs) == CE_None;
      OSRDestroySpatialReference(srs);
    }
  }
  const auto pixel = GSpacing(sample * std::size_t(image.channels));
  ok = ok && GDALDatasetRasterIO(ds, GF_Write, 0, 0, image.width, image.height,
                                 const_cast<std::byte*>(image.data.data()), image.width, image.height,
                                 gdalType(image.type), image.channels, nullptr, int(pixel),
                                 int(pixel * GSpacing(image.width)), int(sample)) == CE_None;
  GDALClose(ds);  // flushes
  std::error_code ec;
  if (!ok || CPLGetLastErrorType() >= CE_Failure) {
    std::filesystem::remove(temporary, ec);
    return Error{fmt::format("{}: GDAL could not write it: {}", path, errors.message())};
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    return Error{fmt::format("{}: cannot rename the written file into place ({})", path, ec.message())};
  }
  return Ok{};
}

}  // namespace krajina

#else  // !KRAJINA_HAVE_GDAL

namespace krajina {

bool geoTiffAvailable() {
  return false;
}

Status writeGeoTiff(const std::string& path, const RasterView&, const Georeference*) {
  return Error{path +
               ": GeoTIFF output needs GDAL (this krajina was built with KRAJINA_WITH_GDAL=OFF); use "
               "--format png"};
}

}  // namespace krajina

#endif
