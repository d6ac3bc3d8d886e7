// saveHeightmapPng16: a 16-bit greyscale PNG with krajina's tEXt metadata, written without stb (whose writer
// only does 8 bits per channel).
//
// Based on: the PNG specification (W3C, 2nd edition, 2003) §5 (chunks, CRC-32), §9 (filters; the per-row
// choice by smallest sum of absolute filtered bytes is the heuristic of §12.8 and libpng), §10 (zlib in
// IDAT). Rows are streamed through deflate, so the extra memory is a few rows and a 256 KiB output buffer.
#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>
#include <vector>

#include "heightmap_io/heightmap_io_internal.h"
#include "heightmap_io/png_format.h"
#include "krajina/core/file_io.h"
#include "krajina/core/heightmap_io.h"

namespace krajina {
namespace {

using heightmap_io::fileError;

void appendBe32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(std::uint8_t(v >> 24));
  out.push_back(std::uint8_t(v >> 16));
  out.push_back(std::uint8_t(v >> 8));
  out.push_back(std::uint8_t(v));
}

class ChunkWriter {
 public:
  explicit ChunkWriter(std::ofstream& out) : out_(out) {}

  void write(const char type[4], std::span<const std::uint8_t> data) {
    buffer_.clear();
    appendBe32(buffer_, std::uint32_t(data.size()));
    buffer_.insert(buffer_.end(), type, type + 4);
    buffer_.insert(buffer_.end(), data.begin(), data.end());
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), buffer_.data() + 4, uInt(data.size() + 4));
    appendBe32(buffer_, std::uint32_t(crc));
    out_.write(reinterpret_cast<const char*>(buffer_.data()), std::streamsize(buffer_.size()));
  }

  void writeText(std::string_view key, std::string_view text) {
    std::vector<std::uint8_t> data(key.begin(), key.end());
    data.push_back(0);
    data.insert(data.end(), text.begin(), text.end());
    write("tEXt", data);
  }

 private:
  std::ofstream& out_;
  std::vector<std::uint8_t> buffer_;
};

std::string shortestFloat(float v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, result.ptr);
}

std::uint8_t paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return std::uint8_t(a);
  return pb <= pc ? std::uint8_t(b) : std::uint8_t(c);
}

// Filters `row` (prev: the row above, zeros for the first) into `out` = filter byte + bytes, choosing among
// None, Sub, Up and Paeth the one with the smallest sum of |filtered byte as signed|.
void filterRow(std::span<const std::uint8_t> row, std::span<const std::uint8_t> prev,
               std::vector<std::uint8_t>& out, std::vector<std::uint8_t>& candidate) {
  constexpr std::size_t kBpp = 2;  // bytes per pixel: one 16-bit sample
  const std::size_t n = row.size();
  long best_cost = -1;
  for (std::uint8_t filter = 0; filter <= 4; ++filter) {
    if (filter == 3) continue;  // Average: rarely best on terrain; three candidates are enough
    candidate.resize(n + 1);
    candidate[0] = filter;
    long cost = 0;
    for (std::size_t x = 0; x < n; ++x) {
      const int a = x >= kBpp ? row[x - kBpp] : 0;
      const int b = prev[x];
      const int c = x >= kBpp ? prev[x - kBpp] : 0;
      int predicted = 0;
      if (filter == 1) predicted = a;
      if (filter == 2) predicted = b;
      if (filter == 4) predicted = paeth(a, b, c);
      const auto value = std::uint8_t(row[x] - predicted);
      candidate[x + 1] = value;
      cost += std::abs(int(std::int8_t(value)));
    }
    if (best_cost < 0 || cost < best_cost) {
      best_cost = cost;
      out.swap(candidate);
    }
  }
}

Status writePng(std::ofstream& out, const std::string& path, const Heightfield& field, float lo, float hi) {
  out.write(reinterpret_cast<const char*>(heightmap_io::png::kSignature.data()),
            std::streamsize(heightmap_io::png::kSignature.size()));
  ChunkWriter chunks(out);

  std::vector<std::uint8_t> ihdr;
  appendBe32(ihdr, std::uint32_t(field.width()));
  appendBe32(ihdr, std::uint32_t(field.height()));
  ihdr.insert(ihdr.end(), {16, 0, 0, 0, 0});  // 16 bits, greyscale, deflate, adaptive filters, no interlace
  chunks.write("IHDR", ihdr);
  chunks.writeText("Software", "krajina");
  chunks.writeText(heightmap_io::png::kKeySpacing, shortestFloat(field.spacing()));
  chunks.writeText(heightmap_io::png::kKeyMin, shortestFloat(lo));
  chunks.writeText(heightmap_io::png::kKeyMax, shortestFloat(hi));

  z_stream zs{};
  if (deflateInit_(&zs, Z_DEFAULT_COMPRESSION, ZLIB_VERSION, int(sizeof(z_stream))) != Z_OK) {
    return fileError(path, "zlib deflateInit failed");
  }
  std::vector<std::uint8_t> zbuf(std::size_t(1) << 18);
  auto drain = [&](int flush) {
    int ret = Z_OK;
    do {
      zs.next_out = zbuf.data();
      zs.avail_out = uInt(zbuf.size());
      ret = deflate(&zs, flush);
      const std::size_t produced = zbuf.size() - zs.avail_out;
      if (produced > 0) chunks.write("IDAT", std::span(zbuf.data(), produced));
    } while (zs.avail_out == 0 && ret != Z_STREAM_END);
    return ret;
  };

  const std::size_t row_bytes = std::size_t(field.width()) * 2;
  std::vector<std::uint8_t> row(row_bytes), prev(row_bytes, 0), filtered, candidate;
  const double scale = hi > lo ? 65535.0 / (double(hi) - double(lo)) : 0.0;
  int ret = Z_OK;
  for (int j = 0; j < field.height() && ret != Z_STREAM_ERROR; ++j) {
    for (int i = 0; i < field.width(); ++i) {
      const double code = std::clamp(std::round((double(field.at(i, j)) - double(lo)) * scale), 0.0, 65535.0);
      const auto c = std::uint16_t(code);
      row[2 * std::size_t(i)] = std::uint8_t(c >> 8);
      row[2 * std::size_t(i) + 1] = std::uint8_t(c & 0xff);
    }
    filterRow(row, prev, filtered, candidate);
    zs.next_in = filtered.data();
    zs.avail_in = uInt(filtered.size());
    ret = drain(Z_NO_FLUSH);
    row.swap(prev);
  }
  if (ret != Z_STREAM_ERROR) ret = drain(Z_FINISH);
  deflateEnd(&zs);
  if (ret != Z_STREAM_END) return fileError(path, "zlib deflate failed");
  chunks.write("IEND", {});
  out.flush();
  if (!out) return fileError(path, "write error (disk full?)");
  return Ok{};
}

}  // namespace

Status saveHeightmapPng16(const std::string& path, const Heightfield& field) {
  if (field.empty()) return fileError(path, "cannot save an empty heightfield");
  if (!std::isfinite(field.spacing()) || !(field.spacing() > 0.0f)) {
    return fileError(path, fmt::format("spacing {} m is not a positive number", field.spacing()));
  }
  // The range is computed here, not taken from minHeight()/maxHeight(), which are stale after an edit
  // without updateRange().
  float lo = 0.0f, hi = 0.0f;
  for (int j = 0; j < field.height(); ++j) {
    for (int i = 0; i < field.width(); ++i) {
      const float h = field.at(i, j);
      if (!std::isfinite(h)) {
        return fileError(path, fmt::format("sample ({}, {}): height {} is not finite", i, j, h));
      }
      if ((i == 0 && j == 0) || h < lo) lo = h;
      if ((i == 0 && j == 0) || h > hi) hi = h;
    }
  }

  if (auto st = checkOutputPath(path); !st) return st;
  namespace fs = std::filesystem;
  // Write beside the target and rename over it, so a failed write never leaves a half file under its name.
  // checkOutputPath has refused directories, FIFOs and devices (the rename would replace them).
  const std::string temp = path + ".krajina-tmp";
  Status written = Ok{};
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) return fileError(path, "cannot open '" + temp + "' for writing");
    written = writePng(out, path, field, lo, hi);
    if (written) {
      out.close();
      if (!out) written = fileError(path, "write failed (disk full?)");
    }
  }
  std::error_code ec;
  if (written) {
    fs::rename(temp, path, ec);
    if (ec) written = fileError(path, "cannot rename the temporary file over it: " + ec.message());
  }
  if (!written) fs::remove(temp, ec);
  return written;
}

}  // namespace krajina
