#include "materials/image_files.h"

#include <fmt/format.h>
#include <stb/stb_image.h>

#include <memory>
#include <system_error>

namespace krajina::materials {
namespace {

constexpr std::uintmax_t kMaxFileBytes = 256u << 20;
constexpr int kMaxSide = 16384;

struct StbFree {
  void operator()(stbi_uc* p) const { stbi_image_free(p); }
};

}  // namespace

Result<Image> decodeImage(const std::filesystem::path& path, int channels, std::string_view what) {
  const std::string name = path.string();
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) return Error{fmt::format("{}: cannot read the {}: {}", name, what, ec.message())};
  if (bytes > kMaxFileBytes)
    return Error{
        fmt::format("{}: {} file is {} bytes, over the {}-byte limit", name, what, bytes, kMaxFileBytes)};
  int w = 0, h = 0, in_file = 0;
  if (!stbi_info(name.c_str(), &w, &h, &in_file))
    return Error{fmt::format("{}: not a PNG or JPEG {} ({})", name, what, stbi_failure_reason())};
  if (w < 1 || h < 1 || w > kMaxSide || h > kMaxSide)
    return Error{fmt::format("{}: {} is {}×{}, outside 1..{} per side", name, what, w, h, kMaxSide)};
  std::unique_ptr<stbi_uc, StbFree> px(stbi_load(name.c_str(), &w, &h, &in_file, channels));
  if (!px) return Error{fmt::format("{}: cannot decode the {} ({})", name, what, stbi_failure_reason())};
  Image img;
  img.width = w;
  img.height = h;
  img.fileChannels = in_file;
  img.channels = channels;
  img.texels.assign(px.get(), px.get() + std::size_t(w) * std::size_t(h) * std::size_t(channels));
  return img;
}

}  // namespace krajina::materials
