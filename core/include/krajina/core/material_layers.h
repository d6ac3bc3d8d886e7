// The splatting layer set (materials.h's layers): per layer a tileable albedo + height texture and a normal
// texture, all of one size; and the thesis's detail texture.
//
//   synthesizeLayerSet   the built-in set: eight procedural surfaces (rock, scree, grass, dry grass, soil,
//   sand,
//                        snow, ice) from periodic value and cellular noise, deterministic by seed — no
//                        download, no data package. 512² per layer by default.
//   loadLayerSet         a user's set: per layer an albedo file (and optionally normal and height files), or
//   a
//                        directory found by the common PBR naming (*_Color / *_BaseColor / *_Albedo,
//                        *_NormalGL / *_Normal, *_Displacement / *_Height, as ambientCG and Poly Haven ship
//                        them); layers not given stay procedural. Images of another size are resampled
//                        (bilinear, wrapping) to the set's size.
//
// Memory: 6 bytes per texel and layer (RGBA8 + RG8), ×4/3 for the GPU's mipmaps: 16.8 MB for 8 × 512².
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "krajina/core/materials.h"
#include "krajina/core/result.h"

namespace krajina {

struct MaterialLayerImages {
  std::vector<std::uint32_t>
      albedoHeight;                   // RGBA8, R in the low byte: sRGB albedo, A = height (linear 0..255)
  std::vector<std::uint16_t> normal;  // RG8, R in the low byte: tangent-space x, y (128 = 0; z ≥ 0 implied)
};

struct MaterialLayerSet {
  int size = 0;  // texels per side, every layer
  std::array<MaterialLayerImages, kMaterialLayers> layers;
  std::array<glm::vec3, kMaterialLayers> meanAlbedo{};  // linear RGB, from the texels
  std::array<float, kMaterialLayers> tile_m{};          // metres one repeat of the texture covers
  std::array<std::string, kMaterialLayers> source;      // "procedural" or the albedo file
};

// size: 16..4096, a power of two. threads 0: every core.
Result<MaterialLayerSet> synthesizeLayerSet(int size, std::uint32_t seed, int threads = 0);

// The linear mean albedo of an RGBA8 sRGB image.
glm::vec3 meanLinearAlbedo(const std::vector<std::uint32_t>& rgba8_srgb);

// What the user names for one layer (settings [materials.layers]).
struct LayerFiles {
  std::string path;  // a directory (found by naming) or the albedo file (normal and height found beside it)
};
// Replaces the named layers of `set` (index by MaterialLayer). Errors name the file and what was wrong.
Status loadLayerFiles(MaterialLayerSet& set, const std::array<LayerFiles, kMaterialLayers>& files);

// The thesis's detail texture: tileable greyscale, one byte per texel, mean ≈ 128 (the shader multiplies the
// colour by 2·detail), size² texels.
std::vector<std::uint8_t> synthesizeDetailTexture(int size, std::uint32_t seed);

}  // namespace krajina
