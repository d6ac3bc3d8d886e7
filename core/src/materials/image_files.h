// Private: decoding a user's image for the materials (layer textures, splat and control maps): PNG or JPEG
// by stb_image, within size limits, with one clear error naming the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include "krajina/core/result.h"

namespace krajina::materials {

struct Image {
  int width = 0, height = 0;
  int fileChannels = 0;  // what the file holds (1 grey, 2 grey + alpha, 3 RGB, 4 RGBA)
  int channels = 0;      // in `texels`: as asked
  std::vector<std::uint8_t> texels;
};

// Decodes `path` to `channels` 8-bit channels per texel (stb's conversion: grey replicated, alpha 255 when
// the file has none). `what` names the image in errors ("texture", "splat map").
Result<Image> decodeImage(const std::filesystem::path& path, int channels, std::string_view what);

}  // namespace krajina::materials
