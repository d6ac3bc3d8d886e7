// Private to core/src/heightmap_io: PNG constants shared by the reader (png.cpp) and the writer
// (png_write.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace krajina::heightmap_io::png {

inline constexpr std::array<std::uint8_t, 8> kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
// Signature + IHDR chunk (length, type, 13 bytes of data, CRC).
inline constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 13 + 4;

// tEXt keys written by saveHeightmapPng16 (values: shortest round-trip decimal floats).
inline constexpr const char* kKeySpacing = "krajina:spacing_m";
inline constexpr const char* kKeyMin = "krajina:min_m";
inline constexpr const char* kKeyMax = "krajina:max_m";

}  // namespace krajina::heightmap_io::png
