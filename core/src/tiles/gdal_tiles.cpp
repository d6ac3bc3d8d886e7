// A GDAL raster as a tile source (gdal_tiles.h).
//
// Based on: the GDAL C API (gdal.h, gdal_utils.h's GDALBuildVRT, cpl_vsi.h; GDAL 3.6): RasterIO of a window,
// GDALGetFileList for a VRT's sources, the VRT driver opening its own XML text as a dataset, and GDAL's rule
// that one dataset handle must not be used by two threads at once.
#include "krajina/core/gdal_tiles.h"

#ifdef KRAJINA_HAVE_GDAL

#include <cpl_minixml.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <fmt/format.h>
#include <gdal.h>
#include <gdal_utils.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <mutex>

#include "heightmap_io/gdal_shared.h"

namespace krajina {
namespace {

namespace fs = std::filesystem;
using heightmap_io::BandUnits;
using heightmap_io::DatasetPtr;
using heightmap_io::ScopedGdalErrors;

constexpr std::int64_t kMaxGlobalIndex = std::int64_t(1) << 24;  // as the procedural world: exact floats
constexpr float kMaxAbsHeight_m = 1.0e7f;                        // as loadHeightmap
constexpr float kDefaultSpacing_m = 10.0f;                       // as loadHeightmap

Error pathError(const std::string& path, const std::string& what) {
  return Error{path + ": " + what};
}

std::string lowerExtension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// The directory's .hgt files, or with none its .tif/.tiff files, sorted (a deterministic mosaic).
Result<std::vector<std::string>> directoryTiles(const std::string& dir) {
  std::vector<std::string> hgt, tif;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec)) continue;
    const std::string ext = lowerExtension(e.path());
    const std::string abs = fs::absolute(e.path(), ec).string();
    if (ext == ".hgt") hgt.push_back(abs);
    if (ext == ".tif" || ext == ".tiff") tif.push_back(abs);
  }
  if (ec) return pathError(dir, "cannot list the directory: " + ec.message());
  std::vector<std::string>& files = hgt.empty() ? tif : hgt;
  if (files.empty())
    return pathError(dir, "no data at all: the directory holds no .hgt (or .tif/.tiff) tiles to mosaic");
  std::sort(files.begin(), files.end());
  return files;
}

// Every tile of a directory opens, with the first tile's pixel size and CRS.
Status checkDirectoryTiles(const std::string& dir, const std::vector<std::string>& files,
                           const ScopedGdalErrors& errors) {
  double gt0[6] = {0, 1, 0, 0, 0, 1};
  OGRSpatialReferenceH srs0 = nullptr;
  DatasetPtr first;
  for (std::size_t k = 0; k < files.size(); ++k) {
    DatasetPtr ds(GDALOpenEx(files[k].c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
    if (!ds) return pathError(files[k], "GDAL cannot open this tile of " + dir + ": " + errors.message());
    double gt[6] = {0, 1, 0, 0, 0, 1};
    if (GDALGetGeoTransform(ds.get(), gt) != CE_None)
      return pathError(files[k],
                       "a tile of " + dir + " without a geotransform cannot be placed in the mosaic");
    OGRSpatialReferenceH srs = GDALGetSpatialRef(ds.get());
    if (k == 0) {
      std::copy(gt, gt + 6, gt0);
      srs0 = srs;
      first = std::move(ds);
      continue;
    }
    const auto differs = [](double a, double b) {
      return std::abs(a - b) > 1e-9 * std::max(1.0, std::abs(b));
    };
    if (differs(gt[1], gt0[1]) || differs(gt[5], gt0[5]) || gt[2] != gt0[2] || gt[4] != gt0[4]) {
      return pathError(dir,
                       fmt::format("mismatched spacing: '{}' has pixels of {:.9g} x {:.9g}, '{}' of {:.9g} "
                                   "x {:.9g} (a mosaic needs one pixel size; resample them first)",
                                   fs::path(files[0]).filename().string(), gt0[1], gt0[5],
                                   fs::path(files[k]).filename().string(), gt[1], gt[5]));
    }
    const bool same_crs = (srs0 == nullptr && srs == nullptr) ||
                          (srs0 != nullptr && srs != nullptr && OSRIsSame(srs0, srs) != 0);
    if (!same_crs) {
      return pathError(
          dir, fmt::format("mismatched CRS: '{}' and '{}' (a mosaic needs one CRS)",
                           fs::path(files[0]).filename().string(), fs::path(files[k]).filename().string()));
    }
  }
  return Ok{};
}

// The directory's tiles as the XML of an in-memory VRT.
Result<std::string> buildDirectoryVrt(const std::string& dir, const std::vector<std::string>& files,
                                      const ScopedGdalErrors& errors) {
  std::vector<const char*> names;
  for (const std::string& f : files) names.push_back(f.c_str());
  GDALBuildVRTOptions* options = GDALBuildVRTOptionsNew(nullptr, nullptr);
  int usage_error = 0;
  DatasetPtr vrt(GDALBuildVRT("", int(names.size()), nullptr, names.data(), options, &usage_error));
  GDALBuildVRTOptionsFree(options);
  if (!vrt) return pathError(dir, "GDAL could not mosaic the directory's tiles: " + errors.message());
  char** xml = GDALGetMetadata(vrt.get(), "xml:VRT");
  if (xml == nullptr || xml[0] == nullptr)
    return pathError(dir, "GDAL could not describe the directory's mosaic: " + errors.message());
  return std::string(xml[0]);
}

// A VRT's source files (its <SourceFilename> elements, relative ones against the VRT's folder): each must
// exist, else the VRT opens and only fails, or reads zeros, when a tile reaches the missing source.
void collectSources(const CPLXMLNode* node, const std::string& vrt_dir, std::vector<std::string>& out) {
  for (; node != nullptr; node = node->psNext) {
    if (node->eType != CXT_Element) continue;
    if (EQUAL(node->pszValue, "SourceFilename")) {
      const char* name = CPLGetXMLValue(node, nullptr, "");
      const bool relative = CPLTestBool(CPLGetXMLValue(node, "relativeToVRT", "0"));
      if (name != nullptr && name[0] != '\0')
        out.push_back(relative ? (fs::path(vrt_dir) / name).string() : std::string(name));
      continue;
    }
    collectSources(node->psChild, vrt_dir, out);
  }
}

Status checkVrtSources(const std::string& path, GDALDatasetH ds, std::size_t& sources) {
  char** xml = GDALGetMetadata(ds, "xml:VRT");
  if (xml == nullptr || xml[0] == nullptr) return Ok{};
  CPLXMLNode* root = CPLParseXMLString(xml[0]);
  if (root == nullptr) return Ok{};
  std::vector<std::string> names;
  collectSources(root, fs::path(path).parent_path().string(), names);
  CPLDestroyXMLNode(root);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  sources = std::max<std::size_t>(1, names.size());
  for (const std::string& name : names) {
    VSIStatBufL st;
    if (name.rfind("/vsi", 0) != 0 && name.find(':') == std::string::npos && VSIStatL(name.c_str(), &st) != 0)
      return pathError(path, fmt::format("the VRT names a source that does not exist: '{}'", name));
  }
  return Ok{};
}

class GdalTiles final : public GdalTileSource {
 public:
  GdalTiles(std::string path, std::string open_spec, const GdalTileOptions& o, TileLayout layout,
            BandUnits units, DatasetPtr first)
      : path_(std::move(path)),
        spec_(std::move(open_spec)),
        o_(o),
        layout_(layout),
        units_(std::move(units)) {
    pool_.push_back(std::move(first));
  }

  const TileLayout& layout() const override { return layout_; }
  std::string name() const override {
    return fmt::format("GDAL raster '{}' ({} x {}, {} m per sample)", path_, info_.width, info_.height,
                       layout_.spacing_m);
  }
  std::optional<TileRange> coverage(int level) const override {
    if (level < 0 || level >= layout_.levels) return std::nullopt;
    const std::int64_t step = layout_.samples - 1;
    const std::int64_t w = widthAt(level), h = heightAt(level);
    return TileRange{0,
                     0,
                     std::max<std::int64_t>(1, (w - 1 + step - 1) / step),
                     std::max<std::int64_t>(1, (h - 1 + step - 1) / step),
                     w,
                     h};
  }
  // Level L's samples per row and column: the raster's pixels 0, 2^L, 2·2^L, … that it holds.
  int widthAt(int level) const { return (info_.width - 1) / (1 << level) + 1; }
  int heightAt(int level) const { return (info_.height - 1) / (1 << level) + 1; }

  Result<Tile> load(const TileKey& key) const override;

  void setInfo(GdalMosaicInfo info) { info_ = std::move(info); }

 private:
  // A dataset handle for this load alone (GDAL's handles are not thread-safe).
  Result<DatasetPtr> acquire(const ScopedGdalErrors& errors) const {
    {
      const std::lock_guard lock(mutex_);
      if (!pool_.empty()) {
        DatasetPtr ds = std::move(pool_.back());
        pool_.pop_back();
        return ds;
      }
    }
    DatasetPtr ds(GDALOpenEx(spec_.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
    if (!ds) return pathError(path_, "GDAL cannot open it again for a loader thread: " + errors.message());
    return ds;
  }
  void release(DatasetPtr ds) const {
    const std::lock_guard lock(mutex_);
    pool_.push_back(std::move(ds));
  }

  // Level `level`'s samples [c0, c0 + w) × [r0, r0 + h) in metres (before heightScale), NaN = void. Level 0:
  // the raster's pixels. A coarser level L (r = 2^L): with an overview of factor r (its size the raster's
  // over r, rounded either way), that overview read bilinearly at the level's sample places (an overview
  // pixel averages a block of about r × r pixels, so its centre lies about (r − 1)/2 pixels east and south
  // of the block's first); without one, every r-th pixel of the raster (read whole: r² times the pixels,
  // the decimation's cost), which is level 0's sample there exactly.
  Status read(GDALDatasetH ds, int level, int c0, int r0, int w, int h, std::vector<float>& out,
              const ScopedGdalErrors& errors, const TileKey& key) const {
    GDALRasterBandH band = GDALGetRasterBand(ds, 1);
    if (level == 0) return readBand(band, c0, r0, w, h, out, errors, key);
    const int r = 1 << level;
    if (GDALRasterBandH ov = overviewOfFactor(band, r)) {
      // Overview pixel k (centres at integers) averages the raster's pixels around (k + ½)·W/ow − ½: level
      // sample g, the raster's pixel g·r, sits at overview position (g·r + ½)·ow/W − ½.
      const int ow = GDALGetRasterBandXSize(ov), oh = GDALGetRasterBandYSize(ov);
      const double sx = double(ow) / double(info_.width), sy = double(oh) / double(info_.height);
      const auto posX = [&](int g) {
        return (double(g) * r + 0.5) * sx - 0.5;
      };
      const auto posY = [&](int g) {
        return (double(g) * r + 0.5) * sy - 0.5;
      };
      const int a0 = std::clamp(int(std::floor(posX(c0))), 0, ow - 1);
      const int a1 = std::clamp(int(std::floor(posX(c0 + w - 1))) + 1, 0, ow - 1);
      const int b0 = std::clamp(int(std::floor(posY(r0))), 0, oh - 1);
      const int b1 = std::clamp(int(std::floor(posY(r0 + h - 1))) + 1, 0, oh - 1);
      std::vector<float> px;
      if (Status s = readBand(ov, a0, b0, a1 - a0 + 1, b1 - b0 + 1, px, errors, key); !s) return s;
      const int pw = a1 - a0 + 1;
      const auto at = [&](int i, int j) {
        return px[std::size_t(std::clamp(j, b0, b1) - b0) * std::size_t(pw) +
                  std::size_t(std::clamp(i, a0, a1) - a0)];
      };
      out.assign(std::size_t(w) * std::size_t(h), 0.0f);
      for (int j = 0; j < h; ++j) {
        const double y = posY(r0 + j);
        const int yl = int(std::floor(y));
        const float fy = float(y - double(yl));
        for (int i = 0; i < w; ++i) {
          const double x = posX(c0 + i);
          const int xl = int(std::floor(x));
          const float fx = float(x - double(xl));
          const float top = at(xl, yl) * (1.0f - fx) + at(xl + 1, yl) * fx;
          const float bottom = at(xl, yl + 1) * (1.0f - fx) + at(xl + 1, yl + 1) * fx;
          out[std::size_t(j) * std::size_t(w) + std::size_t(i)] = top * (1.0f - fy) + bottom * fy;
        }
      }
      return Ok{};
    }
    const int C0 = c0 * r, R0 = r0 * r;
    const int C1 = std::min(info_.width - 1, (c0 + w - 1) * r),
              R1 = std::min(info_.height - 1, (r0 + h - 1) * r);
    // One pixel row per coarse row: r times fewer pixels read than the whole block, and a buffer of one row
    // (the whole block at level 4 of a 1025² tile would be 16 401² floats, 1 GiB).
    std::vector<float> px;
    const int pw = C1 - C0 + 1;
    out.assign(std::size_t(w) * std::size_t(h), 0.0f);
    for (int j = 0; j < h; ++j) {
      if (Status s = readBand(band, C0, R0 + std::min(j * r, R1 - R0), pw, 1, px, errors, key); !s) return s;
      for (int i = 0; i < w; ++i)
        out[std::size_t(j) * std::size_t(w) + std::size_t(i)] = px[std::size_t(std::min(i * r, C1 - C0))];
    }
    return Ok{};
  }
  // An overview of the band whose size is the band's over `factor` (rounded down or up), if any.
  static GDALRasterBandH overviewOfFactor(GDALRasterBandH band, int factor) {
    const int w = GDALGetRasterBandXSize(band), h = GDALGetRasterBandYSize(band);
    for (int k = 0; k < GDALGetOverviewCount(band); ++k) {
      GDALRasterBandH ov = GDALGetOverview(band, k);
      if (ov == nullptr) continue;
      const int ow = GDALGetRasterBandXSize(ov), oh = GDALGetRasterBandYSize(ov);
      if ((ow == w / factor || ow == (w + factor - 1) / factor) &&
          (oh == h / factor || oh == (h + factor - 1) / factor))
        return ov;
    }
    return nullptr;
  }
  // The band's pixels [c0, c0 + w) × [r0, r0 + h) in metres, NaN = void.
  Status readBand(GDALRasterBandH band, int c0, int r0, int w, int h, std::vector<float>& out,
                  const ScopedGdalErrors& errors, const TileKey& key) const {
    out.assign(std::size_t(w) * std::size_t(h), 0.0f);
    if (GDALRasterIO(band, GF_Read, c0, r0, w, h, out.data(), w, h, GDT_Float32, 0, 0) != CE_None) {
      return pathError(path_, fmt::format("{}: reading pixels ({}, {}) .. ({}, {}) failed: {}", describe(key),
                                          c0, r0, c0 + w - 1, r0 + h - 1, errors.message()));
    }
    heightmap_io::applyNoData(units_, out);
    if (Status m = heightmap_io::applyMask(path_, band, c0, r0, w, h, out, errors); !m) return m;
    heightmap_io::applyScaleAndUnit(units_, out);
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (std::isfinite(out[k]) && std::abs(out[k]) > kMaxAbsHeight_m) {
        return pathError(path_,
                         fmt::format("pixel ({}, {}): height {} m is beyond ±10 000 km (wrong format, "
                                     "layout or scale?)",
                                     c0 + int(k % std::size_t(w)), r0 + int(k / std::size_t(w)), out[k]));
      }
    }
    return Ok{};
  }

  std::string path_, spec_;
  GdalTileOptions o_;
  TileLayout layout_;
  BandUnits units_;
  mutable std::mutex mutex_;
  mutable std::vector<DatasetPtr> pool_;
};

Result<Tile> GdalTiles::load(const TileKey& key) const {
  if (key.level < 0 || key.level >= layout_.levels)
    return Error{
        fmt::format("{}: {}: the source has levels 0..{}", name(), describe(key), layout_.levels - 1)};
  const std::int64_t step = layout_.samples - 1, stride = layout_.stride();
  const std::int64_t gi0 = key.x * step - layout_.border, gj0 = key.z * step - layout_.border;
  if (std::abs(key.x) > kMaxGlobalIndex / step || std::abs(key.z) > kMaxGlobalIndex / step)
    return Error{fmt::format("{}: {}: too far beyond the raster", name(), describe(key))};
  // In the level's samples (level 0: the raster's pixels).
  const int W = widthAt(key.level), H = heightAt(key.level);
  const auto clampCol = [W](std::int64_t i) {
    return int(std::clamp<std::int64_t>(i, 0, W - 1));
  };
  const auto clampRow = [H](std::int64_t j) {
    return int(std::clamp<std::int64_t>(j, 0, H - 1));
  };
  const int c0 = clampCol(gi0), c1 = clampCol(gi0 + stride - 1);
  const int r0 = clampRow(gj0), r1 = clampRow(gj0 + stride - 1);
  const int w = c1 - c0 + 1, h = r1 - r0 + 1;

  ScopedGdalErrors errors;
  auto handle = acquire(errors);
  if (!handle) return handle.error();
  std::vector<float> px;
  Status ok = read(handle->get(), key.level, c0, r0, w, h, px, errors, key);
  const bool voids = ok && std::any_of(px.begin(), px.end(), [](float v) { return !std::isfinite(v); });
  std::vector<std::uint8_t> void_px;  // the voids before the fill (keepVoids)
  if (voids && o_.keepVoids) {
    void_px.resize(px.size());
    for (std::size_t k = 0; k < px.size(); ++k) void_px[k] = std::isfinite(px[k]) ? 0 : 1;
  }
  if (ok && voids && o_.voidHeight_m) {
    for (float& v : px)
      if (!std::isfinite(v)) v = *o_.voidHeight_m;
  } else if (ok && voids) {
    // Fill from a margin around the tile, then keep the tile's part.
    const int e0 = std::max(0, c0 - o_.voidMargin), e1 = std::min(W - 1, c1 + o_.voidMargin);
    const int f0 = std::max(0, r0 - o_.voidMargin), f1 = std::min(H - 1, r1 + o_.voidMargin);
    std::vector<float> wide;
    ok = read(handle->get(), key.level, e0, f0, e1 - e0 + 1, f1 - f0 + 1, wide, errors, key);
    if (ok) {
      if (!fillVoids(wide, e1 - e0 + 1, f1 - f0 + 1)) std::fill(wide.begin(), wide.end(), 0.0f);  // all void
      for (int j = 0; j < h; ++j)
        std::copy_n(wide.begin() + std::ptrdiff_t(std::size_t(j + r0 - f0) * std::size_t(e1 - e0 + 1) +
                                                  std::size_t(c0 - e0)),
                    w, px.begin() + std::ptrdiff_t(std::size_t(j) * std::size_t(w)));
    }
  }
  release(std::move(*handle));
  if (!ok) return ok.error();
  if (o_.heightScale != 1.0f) {
    for (float& v : px) {
      v *= o_.heightScale;
      if (!std::isfinite(v))
        return pathError(path_,
                         fmt::format("height scale {} makes heights overflow a float", o_.heightScale));
    }
  }

  Tile t;
  t.key = key;
  t.samples = layout_.samples;
  t.border = layout_.border;
  t.heights.resize(std::size_t(stride) * std::size_t(stride));
  for (std::int64_t j = 0; j < stride; ++j) {
    const float* src = px.data() + std::size_t(clampRow(gj0 + j) - r0) * std::size_t(w);
    float* dst = t.heights.data() + std::size_t(j) * std::size_t(stride);
    for (std::int64_t i = 0; i < stride; ++i) dst[i] = src[clampCol(gi0 + i) - c0];
  }
  if (o_.keepVoids) {  // as the heights: samples beyond the raster repeat its edge's
    t.voids.assign(t.heights.size(), std::uint8_t(0));
    for (std::int64_t j = 0; j < stride && !void_px.empty(); ++j) {
      const std::uint8_t* src = void_px.data() + std::size_t(clampRow(gj0 + j) - r0) * std::size_t(w);
      std::uint8_t* dst = t.voids.data() + std::size_t(j) * std::size_t(stride);
      for (std::int64_t i = 0; i < stride; ++i) dst[i] = src[clampCol(gi0 + i) - c0];
    }
  }
  t.updateRange();
  return t;
}

}  // namespace

Result<std::unique_ptr<GdalTileSource>> openGdalTileSource(const std::string& path,
                                                           const GdalTileOptions& o) {
  TileLayout layout;
  layout.samples = o.samples;
  layout.border = o.border;
  layout.voidMasks = o.keepVoids;
  layout.levels = o.levels;
  if (Status v = validate(layout); !v) return pathError(path, v.error().message);
  if (o.voidMargin < 0 || o.voidMargin > 4096)
    return pathError(path, fmt::format("void margin {}: must be in [0, 4096] samples", o.voidMargin));
  if (!std::isfinite(o.heightScale))
    return pathError(path, fmt::format("height scale {} is not finite", o.heightScale));
  if (o.spacing_m && !(std::isfinite(*o.spacing_m) && *o.spacing_m > 0.0f))
    return pathError(path, fmt::format("spacing {} m is not a positive number", *o.spacing_m));

  heightmap_io::registerGdalDriversOnce();
  ScopedGdalErrors errors;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return pathError(path, "no such file or directory");

  std::string spec = path;
  std::size_t sources = 1;
  if (fs::is_directory(st)) {
    auto files = directoryTiles(path);
    if (!files) return files.error();
    if (Status same = checkDirectoryTiles(path, *files, errors); !same) return same.error();
    auto xml = buildDirectoryVrt(path, *files, errors);
    if (!xml) return xml.error();
    spec = std::move(*xml);
    sources = files->size();
  }
  DatasetPtr ds(GDALOpenEx(spec.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!ds) return pathError(path, "GDAL cannot open it: " + errors.message("no GDAL driver recognises it"));
  const std::string driver = GDALGetDriverShortName(GDALGetDatasetDriver(ds.get()));
  if (driver == "VRT" && !fs::is_directory(st)) {
    if (Status s = checkVrtSources(path, ds.get(), sources); !s) return s.error();
  }
  if (GDALGetRasterCount(ds.get()) < 1)
    return pathError(path, "GDAL (" + driver + "): the dataset has no raster band");
  const int w = GDALGetRasterXSize(ds.get()), h = GDALGetRasterYSize(ds.get());
  if (w < 2 || h < 2)
    return pathError(path, fmt::format("GDAL ({}): {} x {} pixels: too small for a terrain", driver, w, h));
  if (w > kMaxGlobalIndex || h > kMaxGlobalIndex)
    return pathError(path, fmt::format("GDAL ({}): {} x {} pixels: wider than 2^24 samples", driver, w, h));

  GDALRasterBandH band = GDALGetRasterBand(ds.get(), 1);
  BandUnits units = heightmap_io::bandUnits(band);
  heightmap_io::Raster raster;  // only the georeference: no pixel is read here
  raster.width = w;
  raster.height = h;
  raster.details = fmt::format("GDAL {} {} x {} in tiles ({} source file{}), band 1 of {} ({})", driver, w, h,
                               sources, sources == 1 ? "" : "s", GDALGetRasterCount(ds.get()),
                               GDALGetDataTypeName(GDALGetRasterDataType(band))) +
                   heightmap_io::describeUnits(units);
  heightmap_io::georeference(ds.get(), raster);
  if (raster.georeference) raster.georeference->verticalUnit = units.unit;

  // No data at all: GDAL's approximate statistics find no valid pixel.
  double minmax[2] = {0.0, 0.0};
  if (GDALComputeRasterMinMax(band, TRUE, minmax) != CE_None || !std::isfinite(minmax[0]) ||
      !std::isfinite(minmax[1])) {
    return pathError(path,
                     "no data at all: GDAL finds no valid height in the raster (every sample it read is "
                     "NoData or masked): " +
                         errors.message("no message from GDAL"));
  }
  std::vector<float> range = {float(minmax[0]), float(minmax[1])};
  heightmap_io::applyScaleAndUnit(units, range);
  for (float& v : range) v *= o.heightScale;
  if (range[0] > range[1]) std::swap(range[0], range[1]);

  float spacing = kDefaultSpacing_m;
  std::string spacing_source = "default";
  if (o.spacing_m) {
    spacing = *o.spacing_m, spacing_source = "from the options";
  } else if (raster.spacing_m) {
    spacing = *raster.spacing_m, spacing_source = "from the file";
  }
  layout.spacing_m = spacing;
  if (Status v = validate(layout); !v)
    return pathError(path, fmt::format("the raster's spacing {} m is unusable ({}); pass --spacing", spacing,
                                       v.error().message));

  GdalMosaicInfo info;
  info.width = w;
  info.height = h;
  info.spacing_m = spacing;
  info.minHeight_m = range[0];
  info.maxHeight_m = range[1];
  info.format = "gdal:" + driver;
  info.details = fmt::format(
      "{}; spacing {} m ({}); voids {}", raster.details, spacing, spacing_source,
      o.voidHeight_m ? fmt::format("take {} m", *o.voidHeight_m) : std::string("filled per tile"));
  if (raster.spacing_warning && !o.spacing_m) info.warnings.push_back(path + ": " + *raster.spacing_warning);
  info.sources = sources;
  info.georeference = raster.georeference;
  info.latitude_deg = raster.latitude_deg;
  info.longitude_deg = raster.longitude_deg;
  auto source =
      std::make_unique<GdalTiles>(path, std::move(spec), o, layout, std::move(units), std::move(ds));
  source->setInfo(std::move(info));
  return std::unique_ptr<GdalTileSource>(std::move(source));
}

}  // namespace krajina

#else  // !KRAJINA_HAVE_GDAL

namespace krajina {

Result<std::unique_ptr<GdalTileSource>> openGdalTileSource(const std::string& path, const GdalTileOptions&) {
  return Error{path +
               ": streaming tiles needs GDAL, and this krajina was built without it (KRAJINA_WITH_GDAL=OFF)"};
}

}  // namespace krajina

#endif
