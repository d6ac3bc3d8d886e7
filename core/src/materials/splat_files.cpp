// A user's splat map (splat_files.h): decoded by materials/image_files.h, resampled and normalised here.
#include "krajina/core/splat_files.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>

#include "materials/image_files.h"
#include "materials/splat_texels.h"

namespace krajina {
namespace {

using materials::Image;

// RGBA (alpha 0 for an RGB file: stb fills a missing alpha with 255, which would weigh a fourth layer).
Result<Image> decodeWeights(const std::string& path) {
  auto img = materials::decodeImage(path, 4, "splat map");
  if (!img) return img.error();
  if (img->fileChannels < 3)
    return Error{fmt::format("{}: splat map has {} channel{}; expected RGB or RGBA weights (one layer each)",
                             path, img->fileChannels, img->fileChannels == 1 ? "" : "s")};
  if (img->fileChannels == 3)
    for (std::size_t k = 3; k < img->texels.size(); k += 4) img->texels[k] = 0;
  return img;
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

Result<UserSplatMap> loadSplatWeights(const std::string& layers0123, const std::string& layers4567) {
  auto first = decodeWeights(layers0123);
  if (!first) return first.error();
  std::optional<Image> second;
  if (!layers4567.empty()) {
    auto img = decodeWeights(layers4567);
    if (!img) return img.error();
    if (img->width != first->width || img->height != first->height)
      return Error{fmt::format("{}: splat map is {}×{}, but {} (layers 0–3) is {}×{}; both must be one size",
                               layers4567, img->width, img->height, layers0123, first->width, first->height)};
    second = std::move(*img);
  }
  UserSplatMap out;
  out.width = first->width;
  out.height = first->height;
  out.source = layers4567.empty() ? layers0123 : layers0123 + " + " + layers4567;
  out.weights.resize(std::size_t(out.width) * std::size_t(out.height));
  for (std::size_t k = 0; k < out.weights.size(); ++k)
    for (std::size_t c = 0; c < 4; ++c) {
      out.weights[k][c] = first->texels[4 * k + c];
      out.weights[k][c + 4] = second ? second->texels[4 * k + c] : 0;
    }
  return out;
}

Result<UserSplatMap> loadControlMap(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".jpg" || ext == ".jpeg")
    return Error{fmt::format("{}: a control map must be lossless (PNG): JPEG changes its layer ids", path)};
  auto img = materials::decodeImage(path, 3, "control map");
  if (!img) return img.error();
  if (img->fileChannels < 3)
    return Error{
        fmt::format("{}: control map has {} channel{}; expected RGB (R base layer, G overlay layer, "
                    "B the overlay's share)",
                    path, img->fileChannels, img->fileChannels == 1 ? "" : "s")};
  UserSplatMap out;
  out.width = img->width;
  out.height = img->height;
  out.source = path;
  out.weights.resize(std::size_t(out.width) * std::size_t(out.height));
  for (std::size_t k = 0; k < out.weights.size(); ++k) {
    const std::uint8_t base = img->texels[3 * k], overlay = img->texels[3 * k + 1],
                       blend = img->texels[3 * k + 2];
    if (base >= kMaterialLayers || overlay >= kMaterialLayers)
      return Error{fmt::format("{}: texel ({}, {}) names layer {}; the layers are 0–{} ({})", path,
                               k % std::size_t(out.width), k / std::size_t(out.width),
                               std::max(base, overlay), kMaterialLayers - 1,
                               fmt::join(kMaterialLayerNames, ", "))};
    auto& w = out.weights[k];
    w[base] = std::uint8_t(255 - blend);
    w[overlay] = std::uint8_t(w[overlay] + blend);  // the base's remainder when both name one layer
  }
  return out;
}

SplatMap applyUserSplatMap(const UserSplatMap& user, const SplatMap& rules_map) {
  SplatMap out = rules_map;
  const int w = rules_map.width, h = rules_map.height;
  if (user.width < 1 || user.height < 1 || user.weights.empty()) return out;
  // Sample i of w lies at texel i · (user.width − 1) / (w − 1): the corners aligned.
  const auto scale = [](int from, int to) {
    return to > 1 ? float(from - 1) / float(to - 1) : 0.0f;
  };
  const float sx = scale(user.width, w), sz = scale(user.height, h);
  for (int j = 0; j < h; ++j) {
    const float v = float(j) * sz;
    const int z0 = std::min(int(v), user.height - 1), z1 = std::min(z0 + 1, user.height - 1);
    const float tz = v - float(z0);
    for (int i = 0; i < w; ++i) {
      const float u = float(i) * sx;
      const int x0 = std::min(int(u), user.width - 1), x1 = std::min(x0 + 1, user.width - 1);
      const float tx = u - float(x0);
      const auto& a = user.weights[std::size_t(z0) * std::size_t(user.width) + std::size_t(x0)];
      const auto& b = user.weights[std::size_t(z0) * std::size_t(user.width) + std::size_t(x1)];
      const auto& c = user.weights[std::size_t(z1) * std::size_t(user.width) + std::size_t(x0)];
      const auto& d = user.weights[std::size_t(z1) * std::size_t(user.width) + std::size_t(x1)];
      std::array<float, kMaterialLayers> wt{};
      float sum = 0.0f;
      for (std::size_t l = 0; l < std::size_t(kMaterialLayers); ++l) {
        const float top = float(a[l]) + tx * (float(b[l]) - float(a[l]));
        const float bottom = float(c[l]) + tx * (float(d[l]) - float(c[l]));
        sum += wt[l] = top + tz * (bottom - top);
      }
      if (sum <= 0.0f) continue;  // unpainted: the rules' texel
      for (float& x : wt) x /= sum;
      const auto [lo, hi] = materials::quantizeWeights(wt);
      const std::size_t k = std::size_t(j) * std::size_t(w) + std::size_t(i);
      out.layers0123[k] = lo;
      out.layers4567[k] = hi;
    }
  }
  return out;
}

}  // namespace krajina
