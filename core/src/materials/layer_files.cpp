// A user's splatting layers (material_layers.h loadLayerFiles): files found by the common PBR naming, decoded
// by stb_image (PNG, JPEG) within size limits (materials/image_files.h), resampled to the set's size.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <system_error>

#include "krajina/core/material_layers.h"
#include "materials/image_files.h"

namespace krajina {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool isImage(const fs::path& p) {
  const std::string ext = lower(p.extension().string());
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

// The map kinds and the name tokens that mark them, most specific first.
enum class Kind { Albedo, NormalGl, NormalDx, Height };
constexpr std::array<std::pair<Kind, std::string_view>, 9> kTokens{{{Kind::Albedo, "_basecolor"},
                                                                    {Kind::Albedo, "_color"},
                                                                    {Kind::Albedo, "_albedo"},
                                                                    {Kind::Albedo, "_diffuse"},
                                                                    {Kind::NormalGl, "_normalgl"},
                                                                    {Kind::NormalDx, "_normaldx"},
                                                                    {Kind::NormalGl, "_normal"},
                                                                    {Kind::Height, "_displacement"},
                                                                    {Kind::Height, "_height"}}};

// The kind a file name marks and where its token starts (the set's prefix ends there).
std::optional<std::pair<Kind, std::size_t>> kindOf(const std::string& stem_lower) {
  for (const auto& [kind, token] : kTokens)
    if (auto at = stem_lower.rfind(token); at != std::string::npos) return std::pair{kind, at};
  return std::nullopt;
}

struct Found {
  fs::path albedo, normal, height;
  bool normalIsDirectX = false;
};

// Files in `dir` whose lower-case stem starts with `prefix` (empty: any), by kind.
Found findByNaming(const fs::path& dir, const std::string& prefix) {
  Found f;
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file(ec) && isImage(entry.path())) files.push_back(entry.path());
  std::sort(files.begin(), files.end());  // deterministic whichever order the directory lists
  for (const fs::path& p : files) {
    const std::string stem = lower(p.stem().string());
    if (!prefix.empty() && stem.rfind(prefix, 0) != 0) continue;
    const auto kind = kindOf(stem);
    if (!kind) continue;
    switch (kind->first) {
      case Kind::Albedo:
        if (f.albedo.empty()) f.albedo = p;
        break;
      case Kind::NormalGl:
        if (f.normal.empty() || f.normalIsDirectX) f.normal = p, f.normalIsDirectX = false;
        break;
      case Kind::NormalDx:
        if (f.normal.empty()) f.normal = p, f.normalIsDirectX = true;
        break;
      case Kind::Height:
        if (f.height.empty()) f.height = p;
        break;
    }
  }
  return f;
}

using materials::Image;

Result<Image> decode(const fs::path& path) {
  return materials::decodeImage(path, 3, "texture");
}

// Bilinear, wrapping (the textures tile), to size × size; channel c of 3.
float sampleWrapped(const Image& img, float u, float v, int c) {
  const float x = u * float(img.width) - 0.5f, y = v * float(img.height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const int x0 = int(fx), y0 = int(fy);
  const float tx = x - fx, ty = y - fy;
  const auto at = [&](int i, int j) {
    i = ((i % img.width) + img.width) % img.width;
    j = ((j % img.height) + img.height) % img.height;
    return float(img.texels[(std::size_t(j) * std::size_t(img.width) + std::size_t(i)) * 3 + std::size_t(c)]);
  };
  const float top = at(x0, y0) + tx * (at(x0 + 1, y0) - at(x0, y0));
  const float bottom = at(x0, y0 + 1) + tx * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
  return top + ty * (bottom - top);
}

std::uint8_t byteOf(float x) {
  return std::uint8_t(std::clamp(std::lround(x), 0L, 255L));
}

Status loadLayer(MaterialLayerImages& out, std::string& source, const std::string& given, int size,
                 std::string_view layer) {
  std::error_code ec;
  const fs::path path(given);
  Found found;
  if (fs::is_directory(path, ec)) {
    found = findByNaming(path, "");
    if (found.albedo.empty())
      return Error{fmt::format("{}: no *_Color, *_BaseColor, *_Albedo or *_Diffuse PNG/JPEG for layer {}",
                               given, layer)};
  } else if (fs::is_regular_file(path, ec)) {
    const std::string stem = lower(path.stem().string());
    const auto kind = kindOf(stem);
    found = findByNaming(path.parent_path().empty() ? fs::path(".") : path.parent_path(),
                         kind ? stem.substr(0, kind->second) : stem);
    found.albedo = path;
  } else {
    return Error{fmt::format("{}: no such texture file or directory (layer {})", given, layer)};
  }
  auto albedo = decode(found.albedo);
  if (!albedo) return albedo.error();
  std::optional<Image> normal, height;
  if (!found.normal.empty()) {
    auto n = decode(found.normal);
    if (!n) return n.error();
    normal = std::move(*n);
  }
  if (!found.height.empty()) {
    auto h = decode(found.height);
    if (!h) return h.error();
    height = std::move(*h);
  }
  const std::size_t texels = std::size_t(size) * std::size_t(size);
  out.albedoHeight.assign(texels, 0);
  out.normal.assign(texels, 0);
  std::vector<float> heights(texels);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const float u = (float(i) + 0.5f) / float(size), v = (float(j) + 0.5f) / float(size);
      const std::size_t k = std::size_t(j) * std::size_t(size) + std::size_t(i);
      const float r = sampleWrapped(*albedo, u, v, 0), g = sampleWrapped(*albedo, u, v, 1),
                  b = sampleWrapped(*albedo, u, v, 2);
      // Without a height map the albedo's brightness stands in (height blending then favours light texels).
      heights[k] = height ? sampleWrapped(*height, u, v, 0) : 0.2126f * r + 0.7152f * g + 0.0722f * b;
      out.albedoHeight[k] = std::uint32_t(byteOf(r)) | std::uint32_t(byteOf(g)) << 8 |
                            std::uint32_t(byteOf(b)) << 16 | std::uint32_t(byteOf(heights[k])) << 24;
      if (normal) {
        const float nx = sampleWrapped(*normal, u, v, 0), ny = sampleWrapped(*normal, u, v, 1);
        // OpenGL convention (+y up in the image's v, as ours); DirectX maps flip green.
        out.normal[k] = std::uint16_t(byteOf(nx) | byteOf(found.normalIsDirectX ? 255.0f - ny : ny) << 8);
      }
    }
  if (!normal) {
    // From the heights' wrapped differences, as the procedural layers do (strength for a typical 2–4 m tile).
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        const auto at = [&](int a, int b) {
          return heights[std::size_t((b + size) % size) * std::size_t(size) +
                         std::size_t((a + size) % size)] /
                 255.0f;
        };
        const float dx = 0.5f * (at(i + 1, j) - at(i - 1, j)) * float(size) / 16.0f;
        const float dz = 0.5f * (at(i, j + 1) - at(i, j - 1)) * float(size) / 16.0f;
        const float inv = 1.0f / std::sqrt(dx * dx + dz * dz + 1.0f);
        out.normal[std::size_t(j) * std::size_t(size) + std::size_t(i)] =
            std::uint16_t(byteOf(127.5f - 127.5f * dx * inv) | byteOf(127.5f - 127.5f * dz * inv) << 8);
      }
  }
  source = found.albedo.string();
  return Ok{};
}

}  // namespace

Status loadLayerFiles(MaterialLayerSet& set, const std::array<LayerFiles, kMaterialLayers>& files) {
  for (int l = 0; l < kMaterialLayers; ++l) {
    const std::string& path = files[std::size_t(l)].path;
    if (path.empty()) continue;
    MaterialLayerImages& img = set.layers[std::size_t(l)];
    if (Status s =
            loadLayer(img, set.source[std::size_t(l)], path, set.size, kMaterialLayerNames[std::size_t(l)]);
        !s)
      return s;
    set.meanAlbedo[std::size_t(l)] = meanLinearAlbedo(img.albedoHeight);
  }
  return Ok{};
}

}  // namespace krajina
