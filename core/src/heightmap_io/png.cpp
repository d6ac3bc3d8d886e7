// PNG heightmaps: greyscale 8/16-bit, Mapbox terrain-RGB, Terrarium; krajina's own tEXt metadata.
//
// Based on: the PNG specification (W3C, 2nd edition, 2003) §5 (signature, chunk layout, CRC) and §11.2.2
// (IHDR); Mapbox "Terrain-RGB" (h = -10000 + (R·65536 + G·256 + B)·0.1 m); Mapzen/AWS "Terrarium"
// (h = R·256 + G + B/256 - 32768 m).
//
// Why the chunks are walked here before stb sees the file: stb_image 2.27 has known decoder CVEs, so only
// files whose PNG structure is sound (signature, IHDR first, every chunk inside the file, IEND present) and
// whose size is within LoadOptions::maxBytes reach stbi_load_*; and stb does not read tEXt.
//
// Sections: [chunks] walking and checking; [metadata] krajina tEXt keys; [decode] stb and the height codes.
#include <fmt/format.h>
#include <stb/stb_image.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string_view>
#include <system_error>

#include "heightmap_io/heightmap_io_internal.h"
#include "heightmap_io/png_format.h"

namespace krajina::heightmap_io {
namespace {

// [chunks] -------------------------------------------------------------------------------------------------

std::uint32_t readBe32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}

std::string chunkName(const std::uint8_t* type) {
  std::string name;
  for (int k = 0; k < 4; ++k) {
    const auto c = char(type[k]);
    name += (std::isalpha(static_cast<unsigned char>(c)) != 0) ? c : '?';
  }
  return name;
}

bool chunkCrcMatches(const std::uint8_t* chunk, std::uint32_t length) {
  // The CRC covers the type and the data, not the length.
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), chunk + 4, uInt(length) + 4u);
  return std::uint32_t(crc) == readBe32(chunk + 8 + length);
}

struct Ihdr {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  int bitDepth = 0;
  int colourType = 0;
  int interlace = 0;
};

bool isGreyscale(int colour_type) {
  return colour_type == 0 || colour_type == 4;
}

// Checks the signature and IHDR from the first 33 bytes, and the raster size, before the rest is read.
Result<Ihdr> parseIhdr(const FileInfo& file, std::span<const std::uint8_t> head, const LoadOptions& options) {
  if (head.size() < png::kSignature.size() ||
      std::memcmp(head.data(), png::kSignature.data(), png::kSignature.size()) != 0) {
    return fileError(file.path, "not a PNG file (the 8-byte PNG signature is missing)");
  }
  if (head.size() < png::kHeaderBytes) {
    return fileError(file.path,
                     fmt::format("truncated: {} bytes, too short for the PNG header (IHDR)", head.size()));
  }
  const std::uint8_t* chunk = head.data() + png::kSignature.size();
  if (readBe32(chunk) != 13 || std::memcmp(chunk + 4, "IHDR", 4) != 0) {
    return fileError(file.path, "byte 8: corrupt PNG: the first chunk is not a 13-byte IHDR");
  }
  if (!chunkCrcMatches(chunk, 13)) return fileError(file.path, "byte 8: corrupt PNG: IHDR CRC mismatch");
  Ihdr ihdr;
  ihdr.width = readBe32(chunk + 8);
  ihdr.height = readBe32(chunk + 12);
  ihdr.bitDepth = chunk[16];
  ihdr.colourType = chunk[17];
  ihdr.interlace = chunk[20];
  if (ihdr.width > std::uint32_t(INT_MAX) || ihdr.height > std::uint32_t(INT_MAX)) {
    return fileError(file.path, fmt::format("IHDR: corrupt PNG: dimensions {} x {} exceed 2^31 - 1",
                                            ihdr.width, ihdr.height));
  }
  if (Status size = checkRasterSize(file, "IHDR", ihdr.width, ihdr.height, options.maxBytes); !size) {
    return size.error();
  }
  const int bits = ihdr.bitDepth;
  bool valid_depth = false;
  switch (ihdr.colourType) {
    case 0:
      valid_depth = bits == 1 || bits == 2 || bits == 4 || bits == 8 || bits == 16;
      break;
    case 3:
      valid_depth = bits == 1 || bits == 2 || bits == 4 || bits == 8;
      break;
    case 2:
    case 4:
    case 6:
      valid_depth = bits == 8 || bits == 16;
      break;
    default:
      return fileError(file.path,
                       fmt::format("IHDR: corrupt PNG: colour type {} does not exist", ihdr.colourType));
  }
  if (!valid_depth) {
    return fileError(file.path,
                     fmt::format("IHDR: corrupt PNG: bit depth {} is not allowed for colour type {}", bits,
                                 ihdr.colourType));
  }
  if (chunk[18] != 0 || chunk[19] != 0 || ihdr.interlace > 1) {
    return fileError(file.path, "IHDR: corrupt PNG: unknown compression, filter or interlace method");
  }
  return ihdr;
}

// [metadata] -----------------------------------------------------------------------------------------------

struct KrajinaMetadata {
  std::optional<float> spacing_m;
  std::optional<float> min_m;
  std::optional<float> max_m;
};

Status parseMetadataValue(const FileInfo& file, std::size_t offset, std::string_view key,
                          std::string_view text, std::optional<float>& out) {
  float value = 0.0f;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    return fileError(file.path, fmt::format("byte {}: tEXt '{}': '{}' is not a finite number", offset, key,
                                            text.substr(0, 40)));
  }
  out = value;
  return Ok{};
}

// Walks every chunk after IHDR: each must lie inside the file, IEND must come, IDAT must exist; tEXt chunks
// with krajina keys are read (CRC-checked, since their values change the heights).
Result<KrajinaMetadata> walkChunks(const FileInfo& file, std::span<const std::uint8_t> bytes) {
  KrajinaMetadata meta;
  std::size_t offset = png::kSignature.size();
  bool seen_idat = false;
  while (true) {
    if (bytes.size() - offset < 12) {
      return fileError(file.path, fmt::format("byte {}: truncated PNG: the file ends before the IEND chunk",
                                              bytes.size()));
    }
    const std::uint8_t* chunk = bytes.data() + offset;
    const std::uint32_t length = readBe32(chunk);
    const std::string name = chunkName(chunk + 4);
    if (length > std::uint32_t(INT_MAX) || bytes.size() - offset - 12 < length) {
      return fileError(file.path,
                       fmt::format("byte {}: truncated or corrupt PNG: chunk '{}' claims {} bytes, "
                                   "only {} remain in the file",
                                   offset, name, length, bytes.size() - offset - 12));
    }
    if (name == "IEND") break;
    if (name == "IDAT") seen_idat = true;
    if (name == "tEXt") {
      if (!chunkCrcMatches(chunk, length)) {
        return fileError(file.path, fmt::format("byte {}: corrupt PNG: tEXt chunk CRC mismatch", offset));
      }
      const std::string_view data(reinterpret_cast<const char*>(chunk + 8), length);
      const std::size_t nul = data.find('\0');
      if (nul != std::string_view::npos) {
        const std::string_view key = data.substr(0, nul);
        const std::string_view text = data.substr(nul + 1);
        Status parsed = Ok{};
        if (key == png::kKeySpacing) parsed = parseMetadataValue(file, offset, key, text, meta.spacing_m);
        if (key == png::kKeyMin) parsed = parseMetadataValue(file, offset, key, text, meta.min_m);
        if (key == png::kKeyMax) parsed = parseMetadataValue(file, offset, key, text, meta.max_m);
        if (!parsed) return parsed.error();
      }
    }
    offset += 12 + std::size_t(length);
  }
  if (!seen_idat) return fileError(file.path, "corrupt PNG: no IDAT (image data) chunk");
  if (meta.spacing_m && !(*meta.spacing_m > 0.0f)) {
    return fileError(
        file.path, fmt::format("tEXt '{}': spacing {} m is not positive", png::kKeySpacing, *meta.spacing_m));
  }
  if (meta.min_m.has_value() != meta.max_m.has_value()) {
    return fileError(file.path,
                     fmt::format("tEXt: '{}' and '{}' must come together", png::kKeyMin, png::kKeyMax));
  }
  if (meta.min_m && *meta.min_m > *meta.max_m) {
    return fileError(file.path, fmt::format("tEXt: {} = {} is above {} = {}", png::kKeyMin, *meta.min_m,
                                            png::kKeyMax, *meta.max_m));
  }
  return meta;
}

// [decode] -------------------------------------------------------------------------------------------------

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

Error stbError(const FileInfo& file) {
  const char* reason = stbi_failure_reason();
  return fileError(file.path, std::string("corrupt or truncated PNG image data (stb_image: ") +
                                  (reason != nullptr ? reason : "unknown error") + ")");
}

const char* formatName(HeightmapFormat format) {
  return format == HeightmapFormat::TerrainRgb ? "terrain-rgb" : "terrarium";
}

}  // namespace

Result<Raster> loadPng(const FileInfo& file, const LoadOptions& options, HeightmapFormat format) {
  // Signature and IHDR first: a 100000 x 100000 claim is refused before the rest of the file is read.
  std::array<std::uint8_t, png::kHeaderBytes> head{};
  auto head_size = readPrefix(file, head);
  if (!head_size) return head_size.error();
  auto ihdr_result = parseIhdr(file, std::span(head.data(), *head_size), options);
  if (!ihdr_result) return ihdr_result.error();
  const Ihdr ihdr = *ihdr_result;

  const bool want_rgb = format == HeightmapFormat::TerrainRgb || format == HeightmapFormat::Terrarium;
  if (!want_rgb && !isGreyscale(ihdr.colourType)) {
    return fileError(file.path,
                     fmt::format("IHDR: colour PNG (colour type {}), but a greyscale heightmap was "
                                 "expected; pass format terrain-rgb (Mapbox) or terrarium to decode "
                                 "elevation encoded in RGB",
                                 ihdr.colourType));
  }
  if (want_rgb && isGreyscale(ihdr.colourType)) {
    return fileError(file.path, fmt::format("IHDR: greyscale PNG, but format {} needs an RGB(A) image; use "
                                            "format png for greyscale heightmaps",
                                            formatName(format)));
  }
  if (want_rgb && ihdr.bitDepth == 16) {
    return fileError(file.path, fmt::format("IHDR: 16 bits per channel; {} PNG has 8", formatName(format)));
  }

  // The compressed file can hardly be larger than the float heights it decodes to; this bounds the read
  // (stb also takes the length as an int).
  const std::uintmax_t max_file = std::min<std::uintmax_t>(
      std::uintmax_t(INT_MAX), 2 * std::uintmax_t(options.maxBytes) + (std::uintmax_t(1) << 20));
  if (file.size_bytes > max_file) {
    return fileError(file.path, fmt::format("file is {} bytes, over the {}-byte limit for a PNG of this "
                                            "LoadOptions::maxBytes",
                                            file.size_bytes, max_file));
  }
  std::vector<std::uint8_t> bytes(std::size_t(file.size_bytes));
  if (Status read = readExactly(file, bytes); !read) return read.error();
  auto meta = walkChunks(file, bytes);
  if (!meta) return meta.error();

  int info_w = 0, info_h = 0, info_channels = 0;
  if (stbi_info_from_memory(bytes.data(), int(bytes.size()), &info_w, &info_h, &info_channels) == 0) {
    return stbError(file);
  }
  if (std::uint32_t(info_w) != ihdr.width || std::uint32_t(info_h) != ihdr.height) {
    return fileError(file.path, "corrupt PNG: stb_image reads other dimensions than IHDR");
  }

  Raster raster;
  raster.width = int(ihdr.width);
  raster.height = int(ihdr.height);
  const std::size_t count = std::size_t(raster.width) * std::size_t(raster.height);
  int w = 0, h = 0, channels_in_file = 0;

  if (!want_rgb) {
    // Greyscale (+alpha, which is dropped): one channel; 1/2/4-bit depths come back scaled to 8 bits.
    const bool sixteen = ihdr.bitDepth == 16;
    std::unique_ptr<void, StbFree> pixels(
        sixteen ? static_cast<void*>(
                      stbi_load_16_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels_in_file, 1))
                : static_cast<void*>(
                      stbi_load_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels_in_file, 1)));
    if (!pixels) return stbError(file);
    std::vector<std::uint8_t>().swap(bytes);  // the compressed copy is not needed any more
    const double max_code = sixteen ? 65535.0 : 255.0;
    // krajina metadata gives the exact range back; otherwise the code range spans heightRange_m from 0.
    const double lo = meta->min_m ? double(*meta->min_m) : 0.0;
    const double range =
        meta->min_m ? double(*meta->max_m) - double(*meta->min_m) : double(options.heightRange_m);
    raster.heights_m.resize(count);
    for (std::size_t k = 0; k < count; ++k) {
      const double code = sixteen ? double(static_cast<const std::uint16_t*>(pixels.get())[k])
                                  : double(static_cast<const std::uint8_t*>(pixels.get())[k]);
      raster.heights_m[k] = float(lo + code / max_code * range);
    }
    raster.format = sixteen ? "png16" : "png8";
    raster.details = fmt::format("greyscale PNG, {} bits", ihdr.bitDepth);
    if (meta->min_m) {
      raster.details += fmt::format(", krajina metadata: heights {} .. {} m", *meta->min_m, *meta->max_m);
    }
  } else {
    std::unique_ptr<stbi_uc, StbFree> pixels(
        stbi_load_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels_in_file, 3));
    if (!pixels) return stbError(file);
    std::vector<std::uint8_t>().swap(bytes);
    raster.heights_m.resize(count);
    const stbi_uc* rgb = pixels.get();
    for (std::size_t k = 0; k < count; ++k) {
      const double r = rgb[3 * k], g = rgb[3 * k + 1], b = rgb[3 * k + 2];
      raster.heights_m[k] = format == HeightmapFormat::TerrainRgb
                                ? float(-10000.0 + (r * 65536.0 + g * 256.0 + b) * 0.1)
                                : float(r * 256.0 + g + b / 256.0 - 32768.0);
    }
    raster.format = formatName(format);
    raster.details = fmt::format("{} PNG, colour type {}", formatName(format), ihdr.colourType);
  }
  if (w != raster.width || h != raster.height) {
    return fileError(file.path, "corrupt PNG: stb_image decoded other dimensions than IHDR");
  }
  if (meta->spacing_m) {
    raster.spacing_m = meta->spacing_m;
    raster.details += fmt::format(", spacing {} m from krajina metadata", *meta->spacing_m);
  }
  return raster;
}

}  // namespace krajina::heightmap_io
