// The terrain's materials (SPEC §1.4 colouring; thesis §2.1.4, §3.2.2): which surface covers each sample.
//
//   rules       height, slope, curvature, sky visibility and noise → a weight per layer, in metres and
//   degrees
//               (a snow line and a tree line, not fractions of the map's own range: a 236–1076 m ridge at 36°
//               N has no snow)
//   splat map   the weights at one texel per sample, 8 layers in two RGBA8 texels that sum to exactly 255
//   colour map  the weights' mean colour (each layer's mean albedo) at one texel per sample, sRGB8: the
//   thesis's
//               low-resolution colour texture, the far field of splatting, and what `vertex` samples per
//               vertex
//
// Memory: splat map 8 bytes per sample, colour map 4 bytes per sample (4.2 MB at 1025²).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "krajina/core/heightfield.h"

namespace krajina {

// The layers, in texture-array order.
enum class MaterialLayer { Rock, Scree, Grass, DryGrass, Soil, Sand, Snow, Ice };
inline constexpr int kMaterialLayers = 8;
inline constexpr std::array<std::string_view, kMaterialLayers> kMaterialLayerNames{
    "rock", "scree", "grass", "dry_grass", "soil", "sand", "snow", "ice"};

// How a terrain is coloured (the CLI's --materials and the viewer's combo, in this order).
enum class MaterialMode {
  Vertex,   // the colour map read per vertex, interpolated over each triangle (the thesis's vertex colours)
  Texture,  // the colour map per pixel: one texel per sample (the thesis's colour texture)
  Detail,   // the colour map times a tiled detail texture (the thesis's implementation, §3.2.2)
  Splat,    // texture splatting of the layer set, the colour map in the distance (the default)
};
inline constexpr std::array<std::string_view, 4> kMaterialModeNames{"vertex", "texture", "detail", "splat"};
std::optional<MaterialMode> parseMaterialMode(std::string_view name);

struct MaterialRules {
  float snowLine_m = 2800.0f;     // snow lies above it on slopes under snowMaxSlope_deg
  float treeLine_m = 1900.0f;     // grass gives way to dry alpine grass and scree around it
  float dryBand_m = 500.0f;       // over this height below the tree line, grass dries towards it
  float iceAboveSnow_m = 700.0f;  // glacier ice from this far above the snow line, on gentle slopes
  float seaLevel_m = 0.0f;        // sand on the flat shore up to beachHeight_m above it
  float beachHeight_m = 4.0f;
  float rockSlope_deg = 38.0f;      // bare rock from about this slope (a ±8° blend)
  float screeSlope_deg = 26.0f;     // scree on slopes from about this, near and above the tree line
  float snowMaxSlope_deg = 42.0f;   // snow does not hold on steeper slopes
  float noiseAmplitude_m = 120.0f;  // the snow, tree and scree lines wander this much
  float noiseScale_m = 400.0f;      // over this horizontal scale
  std::uint32_t seed = 1;
  bool operator==(const MaterialRules&) const = default;
};

// The rules' lines for a site at this latitude: the snow line falls from ~5.5 km in the tropics to ~0.9 km at
// 70° (5200·cos²φ + 300 m, a fit to the climatic snow line: 2.8 km at 46°, the Alps; 1.6 km at 60°), the tree
// line 900 m below it.
MaterialRules rulesForLatitude(double latitude_deg);

// The lines for a terrain without a site (the built-in generator's fictional landscape, whose heights are
// its range): snow from 72 % of the relief, the tree line at 45 %, grass drying over the 20 % below it.
MaterialRules rulesForRelief(float min_height_m, float max_height_m);

// What the rules read at one sample.
struct SurfaceSample {
  float height_m = 0.0f;
  float slope_deg = 0.0f;        // of the surface from horizontal
  float curvature_per_m = 0.0f;  // the Laplacian of the heights, 1/m: > 0 concave (gullies), < 0 convex
  float skyVisibility = 1.0f;    // 0..1 (sky_visibility.h), 1 when not baked
  float noise = 0.0f;            // -1..1, smooth over MaterialRules::noiseScale_m
  float noise2 = 0.0f;           // a second, independent one
};

// The rules for one sample: weights ≥ 0 that sum to 1.
std::array<float, kMaterialLayers> materialWeights(const SurfaceSample& s, const MaterialRules& rules);

// Smooth deterministic noise in -1..1 at world metres (value noise, 4 octaves), by seed.
float materialNoise(float x_m, float z_m, float scale_m, std::uint32_t seed);

// The surface of sample (i, j): central-difference slope and curvature of the field, the sky visibility
// (empty span: 1) and the rules' two noises, at world metres origin_m + (i, j) · spacing (origin_m: the
// world x, z of the field's sample (0, 0); a streamed window's, so its materials are the world's).
SurfaceSample surfaceAt(const Heightfield& field, int i, int j, std::span<const float> sky_visibility,
                        const MaterialRules& rules, glm::dvec2 origin_m = {});

// Two RGBA8 texels per sample (layers 0–3, 4–7; R in the low byte), one texel per sample, row-major like the
// field: each sample's eight bytes sum to exactly 255 (largest-remainder rounding of the weights).
//
// The texels' vectors leave new elements uninitialised (resize does not zero them): computeSplatMap and
// computeColourMap write every texel from their threads, so the maps' pages are first touched there, once,
// on every thread, instead of being zeroed by the caller first (a 4097² splat map's 134 MB, its colour map's
// 67 MB: fresh pages cost this VM ~0.6 ms of CPU per MB, three times a memcpy of them).
template <typename T>
struct UninitialisedAllocator : std::allocator<T> {
  using std::allocator<T>::allocator;
  template <typename U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    std::construct_at(p, std::forward<Args>(args)...);
  }
};
// One texel per sample, new elements uninitialised (the splat maps' and the colour map's).
using MapTexels = std::vector<std::uint32_t, UninitialisedAllocator<std::uint32_t>>;
struct SplatMap {
  using Texels = MapTexels;
  int width = 0, height = 0;
  Texels layers0123, layers4567;
  float weight(int i, int j, int layer) const;  // 0..1
};
// threads 0: std::thread::hardware_concurrency(). The noises as surfaceAt's, at origin_m: two windows of
// one world (tile_window.h) give the same texels where they overlap.
SplatMap computeSplatMap(const Heightfield& field, std::span<const float> sky_visibility,
                         const MaterialRules& rules, int threads = 0, glm::dvec2 origin_m = {});

// One RGBA8 texel per sample, sRGB (A = 255): Σ weight · layer_albedo (linear) of the splat map's weights,
// encoded with the exact sRGB transfer.
MapTexels computeColourMap(const SplatMap& splat, const std::array<glm::vec3, kMaterialLayers>& albedo_linear,
                           int threads = 0);

// computeSplatMap and computeColourMap into `out`, reusing its texels' memory where it is large enough: a
// build after one of the same size touches no fresh pages (at 4097² those cost this VM about as much as the
// arithmetic; BM_FirstTouchOfSplatAndColourBytes). Every texel is written.
void computeSplatMapInto(SplatMap& out, const Heightfield& field, std::span<const float> sky_visibility,
                         const MaterialRules& rules, int threads = 0, glm::dvec2 origin_m = {});
void computeColourMapInto(MapTexels& out, const SplatMap& splat,
                          const std::array<glm::vec3, kMaterialLayers>& albedo_linear, int threads = 0);

// The colour map's mip levels 1, 2, … down to 1 × 1 (level k: max(1, ⌊size / 2^k⌋) per side), each texel a
// bilinear fetch of the level above at its centre scaled onto it (the mean of the 2 × 2 texels under it
// where that side is even), in linear light (sRGB decoded and encoded again): what a blit-based
// glGenerateMipmap (Mesa's) makes for an SRGB8_ALPHA8 texture, made off the render thread for a streamed
// window (its upload is then rows only: Renderer::stageTerrain).
std::vector<std::vector<std::uint32_t>> colourMapLevels(std::span<const std::uint32_t> colour, int width,
                                                        int height);

// Exact sRGB transfer of one linear channel (0..1) → 0..255, and back.
std::uint8_t linearToSrgb8(float linear);
float srgb8ToLinear(std::uint8_t srgb);

}  // namespace krajina
