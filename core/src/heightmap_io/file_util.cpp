// File helpers shared by the heightmap decoders: checks before reading, bounded reads, size limits.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>

#include "heightmap_io/heightmap_io_internal.h"

namespace krajina::heightmap_io {

Error fileError(const std::string& path, const std::string& what) {
  return Error{path + ": " + what};
}

Result<FileInfo> statFile(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) return Error{"(empty path): no file name given"};
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec && status.type() != fs::file_type::not_found) {
    return fileError(path, "cannot access: " + ec.message());
  }
  switch (status.type()) {
    case fs::file_type::not_found:
      return fileError(path, "no such file");
    case fs::file_type::directory:
      return fileError(path, "is a directory, not a heightmap file");
    case fs::file_type::regular:
      break;
    default:
      return fileError(path, "not a regular file");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return fileError(path, "cannot read the file size: " + ec.message());
  if (size == 0) return fileError(path, "file is empty (0 bytes)");
  return FileInfo{path, size};
}

namespace {

Result<std::ifstream> openForReading(const FileInfo& file) {
  errno = 0;
  std::ifstream in(file.path, std::ios::binary);
  if (!in) {
    const int err = errno;
    return fileError(file.path, std::string("cannot open for reading: ") +
                                    (err != 0 ? std::strerror(err) : "unknown error"));
  }
  return in;
}

}  // namespace

Result<std::size_t> readPrefix(const FileInfo& file, std::span<std::uint8_t> prefix) {
  auto in = openForReading(file);
  if (!in) return in.error();
  in->read(reinterpret_cast<char*>(prefix.data()), std::streamsize(prefix.size()));
  if (in->bad()) return fileError(file.path, "read error at byte 0");
  return std::size_t(in->gcount());
}

Status readExactly(const FileInfo& file, std::span<std::uint8_t> out) {
  auto in = openForReading(file);
  if (!in) return in.error();
  // Chunks keep each read call's size within streamsize on every platform and let a short read name the
  // byte where it stopped.
  constexpr std::size_t kChunk = std::size_t(1) << 26;
  std::size_t done = 0;
  while (done < out.size()) {
    const std::size_t want = std::min(kChunk, out.size() - done);
    in->read(reinterpret_cast<char*>(out.data() + done), std::streamsize(want));
    const auto got = std::size_t(in->gcount());
    done += got;
    if (got != want) {
      return fileError(file.path,
                       fmt::format("byte {}: file ended or could not be read (expected {} bytes; did "
                                   "it change while loading?)",
                                   done, out.size()));
    }
  }
  return Ok{};
}

Status checkRasterSize(const FileInfo& file, const char* where, std::uint64_t width, std::uint64_t height,
                       std::size_t max_bytes) {
  if (width == 0 || height == 0) {
    return fileError(file.path, fmt::format("{}: zero dimensions ({} x {})", where, width, height));
  }
  if (width < 2 || height < 2) {
    return fileError(file.path, fmt::format("{}: {} x {} samples; a heightmap needs at least 2 x 2", where,
                                            width, height));
  }
  constexpr std::uint64_t kMaxSide = std::uint64_t(std::numeric_limits<int>::max());
  // Division keeps the product from overflowing: width ≤ max / (height · 4) ⇔ width · height · 4 ≤ max.
  const std::uint64_t max_samples = std::uint64_t(max_bytes) / sizeof(float);
  const bool fits = width <= kMaxSide && height <= kMaxSide && width <= max_samples / height;
  if (!fits) {
    const double bytes = double(width) * double(height) * double(sizeof(float));
    return fileError(file.path,
                     fmt::format("{}: {} x {} samples need {:.0f} bytes of float heights, over the "
                                 "limit of {} bytes (LoadOptions::maxBytes)",
                                 where, width, height, bytes, max_bytes));
  }
  return Ok{};
}

}  // namespace krajina::heightmap_io
