// A user's splat map in place of the rules' weights (settings [materials] splat_map, splat_map_2,
// control_map; materials.h's SplatMap is what the renderer draws):
//
//   weights   RGBA images of the layers' weights: splat_map for layers 0–3 (R rock, G scree, B grass,
//             A dry grass), splat_map_2 (optional, the same size) for 4–7 (soil, sand, snow, ice); an RGB
//             file weighs its first three layers only. The weights need not sum to anything: each texel is
//             normalised. A texel with no weight in either image is unpainted: the rules' weights fill it, so
//             a map may paint only part of the terrain.
//   control   Terrain3D-style ids and blend in an RGB PNG: R = the base layer (0–7, materials.h
//             kMaterialLayerNames order), G = the overlay layer, B = the overlay's share (0–255). Every texel
//             is painted. (Terrain3D's own format packs these bits into a 32-bit float image; this is the
//             same information in a lossless image any editor writes.)
//
// A map of another size than the terrain is resampled bilinearly, corners aligned (the first texel on the
// first sample, the last texel on the last). PNG or JPEG (a control map PNG only: its ids must be exact).
// Memory: 8 bytes per texel of the map while loaded.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "krajina/core/materials.h"
#include "krajina/core/result.h"

namespace krajina {

struct UserSplatMap {
  int width = 0, height = 0;
  std::vector<std::array<std::uint8_t, kMaterialLayers>> weights;  // per texel, row-major, raw (0: none)
  std::string source;                                              // the file(s), for outputs
};

// Errors name the file and what was wrong (a missing or undecodable file, grey images, a second image of
// another size).
Result<UserSplatMap> loadSplatWeights(const std::string& layers0123, const std::string& layers4567 = {});
// Errors also name the first texel whose id is not a layer.
Result<UserSplatMap> loadControlMap(const std::string& path);

// The splat map of `rules_map`'s size from the user's: resampled, each sample's weights normalised to 255
// (largest remainder); a sample whose resampled weights are all 0 keeps rules_map's texel.
SplatMap applyUserSplatMap(const UserSplatMap& user, const SplatMap& rules_map);

}  // namespace krajina
