#include "krajina/core/file_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

namespace krajina {
namespace fs = std::filesystem;

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

Status checkOutputPath(const std::string& path) {
  if (path.empty()) return Error{"(empty path): no output file name given"};
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows symlinks
  if (st.type() == fs::file_type::not_found) return Ok{};
  if (ec) return Error{fmt::format("{}: cannot access: {}", path, ec.message())};
  if (st.type() == fs::file_type::directory) return Error{fmt::format("{}: is a directory", path)};
  if (st.type() != fs::file_type::regular)
    return Error{
        fmt::format("{}: not a regular file (device, FIFO or socket); refusing to write to it", path)};
  return Ok{};
}

Status writeWholeFile(const std::string& path, std::span<const std::uint8_t> bytes) {
  if (auto st = checkOutputPath(path); !st) return st;
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) return Error{fmt::format("{}: cannot open for writing: {}", path, std::strerror(errno))};
  const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f.get()) == bytes.size();
  const int write_errno = errno;
  const bool closed = std::fclose(f.release()) == 0;
  if (!wrote || !closed) {
    const int err = write_errno ? write_errno : errno;
    std::error_code ec;
    fs::remove(path, ec);
    return Error{fmt::format("{}: write failed: {}", path, err ? std::strerror(err) : "short write")};
  }
  return Ok{};
}

Status writeWholeFile(const std::string& path, std::string_view text) {
  return writeWholeFile(path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

Result<std::string> readSmallTextFile(const std::string& path, std::size_t max_bytes, std::string_view what) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) return Error{fmt::format("{}: no such {}", path, what)};
  if (ec) return Error{fmt::format("{}: cannot access the {}: {}", path, what, ec.message())};
  if (st.type() == fs::file_type::directory)
    return Error{fmt::format("{}: is a directory, not a {}", path, what)};
  if (st.type() != fs::file_type::regular)
    return Error{fmt::format("{}: the {} is not a regular file", path, what)};
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return Error{fmt::format("{}: cannot read the size of the {}: {}", path, what, ec.message())};
  if (size > max_bytes)
    return Error{
        fmt::format("{}: the {} is {} bytes, more than the {} allowed", path, what, size, max_bytes)};
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return Error{fmt::format("{}: cannot open the {}: {}", path, what, std::strerror(errno))};
  std::string text(std::size_t(size), '\0');
  if (std::fread(text.data(), 1, text.size(), f.get()) != text.size())
    return Error{fmt::format("{}: cannot read the {}", path, what)};
  return text;
}

}  // namespace krajina
