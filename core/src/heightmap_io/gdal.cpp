// GeoTIFF and every other raster GDAL reads (USGS DEM, Esri ASCII grid, ENVI/.bil, VRT, netCDF, DTED, ...):
// band 1 as float32 metres, NoData and mask → voids, spacing from the geotransform and CRS.
//
// Based on: the GDAL C API (gdal.h, ogr_srs_api.h; GDAL 3.6) and its data model ("Raster Data Model": the
// affine geotransform Xgeo = GT0 + col·GT1 + row·GT2, Ygeo = GT3 + col·GT4 + row·GT5, pixel corners at whole
// numbers; RFC 73: rasters report their CRS with traditional GIS axis order, x = easting / longitude).
// GDAL's messages go through a per-call error handler (CPLPushErrorHandlerEx is per thread) into the Error,
// never to stderr.
#include "heightmap_io/gdal_errors.h"
#include "heightmap_io/gdal_shared.h"
#include "heightmap_io/heightmap_io_internal.h"

#ifdef KRAJINA_HAVE_GDAL

#include <cpl_conv.h>
#include <cpl_error.h>
#include <fmt/format.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

namespace krajina::heightmap_io {

void registerGdalDriversOnce() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

namespace {

struct GeoPoint {
  double x, y;
};

GeoPoint applyGeoTransform(const double gt[6], double col, double row) {
  return {gt[0] + col * gt[1] + row * gt[2], gt[3] + col * gt[4] + row * gt[5]};
}

// The south-west sample's centre in pixel/line coordinates, for any sign of the pixel sizes.
GeoPoint southWestPixel(const double gt[6], int width, int height) {
  const double col = gt[1] >= 0.0 ? 0.5 : double(width) - 0.5;
  const double row = gt[5] <= 0.0 ? double(height) - 0.5 : 0.5;
  return {col, row};
}

// Projected CRS → geographic lat/lon of a point; nothing if PROJ cannot transform it.
std::optional<GeoPoint> toLonLat(OGRSpatialReferenceH srs, GeoPoint p) {
  OGRSpatialReferenceH geographic = OSRCloneGeogCS(srs);
  if (geographic == nullptr) return std::nullopt;
  OSRSetAxisMappingStrategy(geographic, OAMS_TRADITIONAL_GIS_ORDER);
  std::optional<GeoPoint> result;
  if (OGRCoordinateTransformationH ct = OCTNewCoordinateTransformation(srs, geographic)) {
    double x = p.x, y = p.y;
    if (OCTTransform(ct, 1, &x, &y, nullptr) != 0 && std::isfinite(x) && std::isfinite(y))
      result = GeoPoint{x, y};
    OCTDestroyCoordinateTransformation(ct);
  }
  OSRRelease(geographic);
  return result;
}

}  // namespace

void georeference(GDALDatasetH dataset, Raster& raster) {
  double gt[6] = {0, 1, 0, 0, 0, 1};
  if (GDALGetGeoTransform(dataset, gt) != CE_None) {
    raster.details += ", no geotransform";
    return;
  }
  // Rotated grids: the length of one column / row step.
  const double step_x = std::hypot(gt[1], gt[4]);
  const double step_y = std::hypot(gt[2], gt[5]);
  if (!(step_x > 0.0 && step_y > 0.0 && std::isfinite(step_x) && std::isfinite(step_y))) {
    raster.details += ", degenerate geotransform (zero pixel size)";
    return;
  }
  if (gt[2] != 0.0 || gt[4] != 0.0) raster.details += ", rotated geotransform (rotation ignored)";

  Georeference georef;
  std::copy(gt, gt + 6, georef.geoTransform.begin());
  const GeoPoint sw_pixel = southWestPixel(gt, raster.width, raster.height);
  const GeoPoint sw = applyGeoTransform(gt, sw_pixel.x, sw_pixel.y);
  OGRSpatialReferenceH srs = GDALGetSpatialRef(dataset);  // owned by the dataset
  if (srs != nullptr) {
    char* wkt = nullptr;
    if (OSRExportToWkt(srs, &wkt) == OGRERR_NONE && wkt != nullptr) georef.crs = wkt;
    CPLFree(wkt);
    georef.crsName = OSRGetName(srs) ? OSRGetName(srs) : "";
    char* unit = nullptr;
    if (OSRIsGeographic(srs) != 0) {
      OSRGetAngularUnits(srs, &unit);
    } else {
      georef.horizontalUnit_m = OSRGetLinearUnits(srs, &unit);
    }
    georef.horizontalUnit = unit ? unit : "";
  }
  raster.georeference = georef;
  double x_m = 0.0, y_m = 0.0;
  if (srs != nullptr && OSRIsGeographic(srs) != 0) {
    const double to_deg = OSRGetAngularUnits(srs, nullptr) * 180.0 / kPi;
    const GeoPoint centre = applyGeoTransform(gt, 0.5 * raster.width, 0.5 * raster.height);
    const double centre_lat_deg = centre.y * to_deg;
    // The dataset's own ellipsoid (WGS 84 if it names none).
    OGRErr err = OGRERR_NONE;
    double a_m = OSRGetSemiMajor(srs, &err);
    if (err != OGRERR_NONE || !(a_m > 0.0)) a_m = kWgs84SemiMajor_m;
    double inverse_flattening = OSRGetInvFlattening(srs, &err);
    if (err != OGRERR_NONE || inverse_flattening < 0.0) inverse_flattening = kWgs84InverseFlattening;
    y_m = step_y * to_deg * metresPerDegreeNorth(centre_lat_deg, a_m, inverse_flattening);
    x_m = step_x * to_deg * metresPerDegreeEast(centre_lat_deg, a_m, inverse_flattening);
    raster.latitude_deg = sw.y * to_deg;
    raster.longitude_deg = sw.x * to_deg;
    raster.details += fmt::format(
        ", geographic CRS '{}', pixel {:.3g}\" x {:.3g}\" = {:.2f} m E-W x {:.2f} m N-S "
        "at latitude {:.3f}",
        OSRGetName(srs) ? OSRGetName(srs) : "?", step_x * to_deg * 3600.0, step_y * to_deg * 3600.0, x_m, y_m,
        centre_lat_deg);
  } else if (srs != nullptr && OSRIsProjected(srs) != 0) {
    const double unit_m = OSRGetLinearUnits(srs, nullptr);
    x_m = step_x * unit_m;
    y_m = step_y * unit_m;
    if (const auto lonlat = toLonLat(srs, sw)) {
      raster.latitude_deg = lonlat->y;
      raster.longitude_deg = lonlat->x;
    }
    raster.details += fmt::format(", projected CRS '{}', pixel {:.2f} m x {:.2f} m",
                                  OSRGetName(srs) ? OSRGetName(srs) : "?", x_m, y_m);
  } else {
    // No CRS (e.g. an .asc without .prj): nothing says what the units are; metres is the common case.
    x_m = step_x;
    y_m = step_y;
    raster.details += fmt::format(", no CRS: geotransform units taken as metres ({} x {})", x_m, y_m);
    // Pixels under a hundredth of a unit inside the range of longitudes and latitudes: almost surely degrees
    // (an SRTM 3" GeoTIFF saved without its CRS), which as metres makes 18 km of relief over 85 m of map.
    const GeoPoint far = applyGeoTransform(gt, double(raster.width), double(raster.height));
    const bool looks_geographic = std::abs(step_x) < 0.01 && std::abs(step_y) < 0.01 &&
                                  std::abs(gt[0]) <= 360.0 && std::abs(far.x) <= 360.0 &&
                                  std::abs(gt[3]) <= 90.0 && std::abs(far.y) <= 90.0;
    if (looks_geographic)
      raster.spacing_warning = fmt::format(
          "no CRS, and the geotransform's pixel ({:.6g} x {:.6g}) looks like degrees; assumed {:.6g} m per "
          "sample; if it is degrees, pass --spacing {:.1f} (metres per sample: {:.6g}° of latitude)",
          step_x, step_y, y_m, step_y * 111320.0, step_y);
  }
  // A Heightfield has one spacing: the Y (N-S) size, which for a geographic grid does not depend on latitude.
  raster.spacing_m = float(y_m);
  if (std::abs(x_m - y_m) > 0.01 * y_m) {
    raster.details += fmt::format(", E-W pixel size {:.2f} m differs from N-S {:.2f} m: using N-S", x_m, y_m);
  }
}

Status applyMask(const std::string& path, GDALRasterBandH band, int x0, int y0, int w, int h,
                 std::span<float> heights, const ScopedGdalErrors& errors) {
  const int flags = GDALGetMaskFlags(band);
  if ((flags & (GMF_ALL_VALID | GMF_NODATA)) != 0) return Ok{};
  GDALRasterBandH mask = GDALGetMaskBand(band);
  if (mask == nullptr) return Ok{};
  std::vector<std::uint8_t> valid(heights.size());
  if (GDALRasterIO(mask, GF_Read, x0, y0, w, h, valid.data(), w, h, GDT_Byte, 0, 0) != CE_None) {
    return fileError(path, "reading the mask band failed: " + errors.message());
  }
  for (std::size_t k = 0; k < valid.size(); ++k) {
    if (valid[k] == 0) heights[k] = std::numeric_limits<float>::quiet_NaN();
  }
  return Ok{};
}

BandUnits bandUnits(GDALRasterBandH band) {
  BandUnits u;
  int has_nodata = 0;
  u.nodata = GDALGetRasterNoDataValue(band, &has_nodata);
  u.has_nodata = has_nodata != 0;
  int has_scale = 0, has_offset = 0;
  u.scale = GDALGetRasterScale(band, &has_scale);
  u.offset = GDALGetRasterOffset(band, &has_offset);
  u.scaled = (has_scale != 0 && u.scale != 1.0) || (has_offset != 0 && u.offset != 0.0);
  // Vertical units: GDAL reports them as a free string; feet are common in US data ("ft", "foot", "US survey
  // foot"). Anything else is taken as metres.
  u.unit = GDALGetRasterUnitType(band) != nullptr ? GDALGetRasterUnitType(band) : "";
  if (u.unit == "ft" || u.unit == "foot" || u.unit == "feet") u.unit_m = 0.3048;
  if (u.unit == "us-ft" || u.unit == "US survey foot" || u.unit == "ftUS") u.unit_m = 1200.0 / 3937.0;
  return u;
}

void applyNoData(const BandUnits& u, std::span<float> heights) {
  // NoData is compared after the same conversion to float32 the samples went through.
  if (!u.has_nodata || std::isnan(u.nodata)) return;
  const auto nodata_f = float(u.nodata);
  for (float& v : heights) {
    if (v == nodata_f) v = std::numeric_limits<float>::quiet_NaN();
  }
}

void applyScaleAndUnit(const BandUnits& u, std::span<float> heights) {
  // Some DEMs store scaled integers (e.g. decimetres with scale 0.1).
  if (u.scaled) {
    for (float& v : heights) v = float(double(v) * u.scale + u.offset);
  }
  if (u.unit_m != 1.0) {
    for (float& v : heights) v = float(double(v) * u.unit_m);
  }
}

std::string describeUnits(const BandUnits& u) {
  std::string out;
  if (u.has_nodata) out += fmt::format(", NoData {}", u.nodata);
  if (u.scaled) out += fmt::format(", scale {} offset {}", u.scale, u.offset);
  if (u.unit_m != 1.0) out += fmt::format(", heights in '{}' converted to metres", u.unit);
  return out;
}

bool gdalAvailable() {
  return true;
}

Result<Raster> loadGdal(const FileInfo& file, const LoadOptions& options, bool fallback) {
  registerGdalDriversOnce();
  ScopedGdalErrors errors;
  DatasetPtr dataset(
      GDALOpenEx(file.path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!dataset) {
    return fileError(file.path, fallback
                                    ? "unknown or unsupported format (no native decoder claims it, and GDAL "
                                      "cannot open it: " +
                                          errors.message() + ")"
                                    : "unknown or unsupported format: GDAL cannot open it: " +
                                          errors.message("no GDAL driver recognises it"));
  }
  GDALDatasetH ds = dataset.get();
  const char* driver = GDALGetDriverShortName(GDALGetDatasetDriver(ds));
  const int bands = GDALGetRasterCount(ds);
  if (bands < 1)
    return fileError(file.path, fmt::format("GDAL ({}): the dataset has no raster band", driver));
  Raster raster;
  const int w = GDALGetRasterXSize(ds), h = GDALGetRasterYSize(ds);
  if (w < 0 || h < 0) return fileError(file.path, "GDAL: negative raster size");
  if (Status fits = checkRasterSize(file, "raster", std::uint64_t(w), std::uint64_t(h), options.maxBytes);
      !fits) {
    return fits.error();
  }
  raster.width = w;
  raster.height = h;
  raster.format = std::string("gdal:") + driver;

  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  raster.heights_m.resize(std::size_t(w) * std::size_t(h));
  if (GDALRasterIO(band, GF_Read, 0, 0, w, h, raster.heights_m.data(), w, h, GDT_Float32, 0, 0) != CE_None) {
    return fileError(file.path,
                     fmt::format("GDAL ({}): reading band 1 failed: {}", driver, errors.message()));
  }

  const BandUnits units = bandUnits(band);
  applyNoData(units, raster.heights_m);
  if (Status masked = applyMask(file.path, band, 0, 0, w, h, raster.heights_m, errors); !masked)
    return masked.error();
  applyScaleAndUnit(units, raster.heights_m);

  raster.details = fmt::format("GDAL {} {} x {}, band 1 of {} ({})", driver, w, h, bands,
                               GDALGetDataTypeName(GDALGetRasterDataType(band))) +
                   describeUnits(units);
  georeference(ds, raster);
  if (raster.georeference) raster.georeference->verticalUnit = units.unit;
  return raster;
}

}  // namespace krajina::heightmap_io

#else  // !KRAJINA_HAVE_GDAL

namespace krajina::heightmap_io {

bool gdalAvailable() {
  return false;
}

Result<Raster> loadGdal(const FileInfo& file, const LoadOptions& /*options*/, bool /*fallback*/) {
  return fileError(file.path,
                   "unknown or unsupported format: this krajina was built without GDAL "
                   "(KRAJINA_WITH_GDAL=OFF), which GeoTIFF and other GIS rasters need; convert to a "
                   "16-bit PNG or RAW, or rebuild with GDAL");
}

}  // namespace krajina::heightmap_io

#endif
