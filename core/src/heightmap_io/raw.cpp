// Headerless RAW heightmaps: 8/16-bit unsigned integers or 32-bit IEEE floats, little or big endian, row 0
// first (Unity .r16/.raw, World Machine RAW16, Gaea .r32).
//
// The size comes from RawOptions or, square, from the byte count; everything is checked against the file size
// before a byte is read. The file is read straight into the float array and widened in place from the back
// (an output float never overlaps an input sample not yet read), so peak memory is the float heights alone.
#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "heightmap_io/heightmap_io_internal.h"

namespace krajina::heightmap_io {
namespace {

std::uint64_t integerSqrt(std::uint64_t n) {
  auto r = std::uint64_t(std::sqrt(double(n)));
  while (r > 0 && r * r > n) --r;
  while ((r + 1) * (r + 1) <= n) ++r;
  return r;
}

int bitsFor(const std::string& ext, const RawOptions& raw) {
  if (raw.bitsFromExtension) {
    if (ext == ".r8") return 8;
    if (ext == ".r16") return 16;
    if (ext == ".r32") return 32;
  }
  return raw.bits;
}

struct RawSize {
  std::uint64_t width = 0;
  std::uint64_t height = 0;
};

Result<RawSize> rawSize(const FileInfo& file, const RawOptions& raw, int bytes_per_sample) {
  const std::uint64_t bytes = file.size_bytes;
  const auto bps = std::uint64_t(bytes_per_sample);
  const std::string sample_word = fmt::format("{}-byte", bytes_per_sample);
  if (raw.width < 0 || raw.height < 0) {
    return fileError(file.path, fmt::format("RAW size {} x {} is negative", raw.width, raw.height));
  }
  if (raw.width > 0 && raw.height > 0) {
    const auto w = std::uint64_t(raw.width), h = std::uint64_t(raw.height);
    const std::uint64_t expected = w * h * bps;  // both below 2^31, bps ≤ 4: no overflow
    if (expected != bytes) {
      return fileError(file.path,
                       fmt::format("wrong size for a {} x {} RAW of {} samples: expected {} bytes, the "
                                   "file has {}",
                                   w, h, sample_word, expected, bytes));
    }
    return RawSize{w, h};
  }
  if (bytes % bps != 0) {
    return fileError(file.path,
                     fmt::format("{} bytes is not a whole number of {} samples", bytes, sample_word));
  }
  const std::uint64_t samples = bytes / bps;
  if (raw.width > 0 || raw.height > 0) {
    const auto known = std::uint64_t(raw.width > 0 ? raw.width : raw.height);
    if (samples % known != 0) {
      return fileError(file.path, fmt::format("{} bytes = {} {} samples do not divide into rows of {}", bytes,
                                              samples, sample_word, known));
    }
    const std::uint64_t other = samples / known;
    return raw.width > 0 ? RawSize{known, other} : RawSize{other, known};
  }
  const std::uint64_t side = integerSqrt(samples);
  if (side * side != samples || side < 2) {
    return fileError(file.path,
                     fmt::format("{} bytes = {} {} samples, which is not a square of at least 2 x 2; "
                                 "give the RAW width and height",
                                 bytes, samples, sample_word));
  }
  return RawSize{side, side};
}

std::uint16_t byteSwap16(std::uint16_t v) {
  return std::uint16_t((v >> 8) | (v << 8));
}

std::uint32_t byteSwap32(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

}  // namespace

Result<Raster> loadRaw(const FileInfo& file, const LoadOptions& options) {
  const int bits = bitsFor(lowerExtension(file.path), options.raw);
  if (bits != 8 && bits != 16 && bits != 32) {
    return fileError(file.path, fmt::format("RAW bits {} is not 8, 16 or 32", bits));
  }
  const int bps = bits / 8;
  auto size = rawSize(file, options.raw, bps);
  if (!size) return size.error();
  if (Status fits = checkRasterSize(file, "RAW", size->width, size->height, options.maxBytes); !fits) {
    return fits.error();
  }

  Raster raster;
  raster.width = int(size->width);
  raster.height = int(size->height);
  const std::size_t count = std::size_t(size->width) * std::size_t(size->height);
  raster.heights_m.resize(count);
  auto* raw_bytes = reinterpret_cast<std::uint8_t*>(raster.heights_m.data());
  if (Status read = readExactly(file, std::span(raw_bytes, count * std::size_t(bps))); !read)
    return read.error();

  constexpr bool kHostLittle = std::endian::native == std::endian::little;
  const bool swap = options.raw.bigEndian == kHostLittle;
  const double to_metres = bits == 32 ? 1.0 : double(options.heightRange_m) / double((1u << bits) - 1u);
  std::size_t k = count;
  while (k-- > 0) {  // from the back: sample k's bytes lie at or before float k's
    const std::uint8_t* p = raw_bytes + k * std::size_t(bps);
    float h = 0.0f;
    if (bits == 8) {
      h = float(double(*p) * to_metres);
    } else if (bits == 16) {
      std::uint16_t v = 0;
      std::memcpy(&v, p, 2);
      if (swap) v = byteSwap16(v);
      h = float(double(v) * to_metres);
    } else {
      std::uint32_t v = 0;
      std::memcpy(&v, p, 4);
      if (swap) v = byteSwap32(v);
      h = std::bit_cast<float>(v);
      if (!std::isfinite(h)) h = std::numeric_limits<float>::quiet_NaN();  // NaN and ±Inf are voids
    }
    raster.heights_m[k] = h;
  }

  const char* endian = bits == 8 ? "" : (options.raw.bigEndian ? "be" : "le");
  raster.format = fmt::format("raw{}{}", bits, endian);
  raster.details =
      fmt::format("RAW {} x {}, {}, {}", raster.width, raster.height,
                  bits == 32 ? "32-bit float" : fmt::format("{}-bit unsigned", bits),
                  bits == 8 ? "no byte order" : (options.raw.bigEndian ? "big endian" : "little endian"));
  return raster;
}

}  // namespace krajina::heightmap_io
