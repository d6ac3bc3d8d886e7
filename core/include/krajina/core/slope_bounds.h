// Conservative bounds on how steep the terrain's shading normal gets over a rectangle of the map.
//
// The terrain shader's normal at a point (gl/shaders/terrain.frag, terrainNormal) is
//   normalize(−dx, 2s, −dz),  dx = H(p + (1, 0)) − H(p − (1, 0)),  dz likewise,
// with H the bilinearly filtered heights (clamped at the border) and s the spacing. Bilinear filtering is
// linear, so (dx, dz) at a point is a convex blend of the central differences of the four samples around it,
// and its length is at most theirs: the normal's y anywhere between samples is at least the least y of those
// samples' own normals. SlopeBounds keeps, per cell of kCell × kCell samples and up a pyramid of 2 × 2 cells,
// the largest squared central difference, so a rectangle's bound costs at most 16 cell reads.
//
// The renderer draws the draws whose bound keeps every normal above the biplanar threshold with a program
// that has no side plane (gl/terrain_materials.h): the same picture with two of the splat's texture planes
// fewer. Memory: 4 bytes per cell and 4/3 for the pyramid: 89 KB at 1025², 1.4 MB at 4097².
#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec2.hpp>

#include "krajina/core/heightfield.h"

namespace krajina {

// The shader's normal's y at sample (i, j): its central differences, clamped at the border.
float shadingNormalY(const Heightfield& field, int i, int j);

class SlopeBounds {
 public:
  static constexpr int kCell = 8;  // samples per cell side at the finest level

  explicit SlopeBounds(const Heightfield& field);

  // The least y of the unit shading normal at any point whose x, z lies in [lo_m, hi_m] (world metres; the
  // rectangle is widened by a sample on each side and clamped into the terrain). 1 on a flat terrain.
  float minNormalY(glm::vec2 lo_m, glm::vec2 hi_m) const;

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t bytes() const;

 private:
  struct Level {
    int cellsX = 0, cellsZ = 0;
    std::vector<float> maxGradient2;  // per cell: the largest dx² + dz² of its samples
  };
  int width_ = 0, height_ = 0;
  float spacing_m_ = 1.0f;
  std::vector<Level> levels_;
};

}  // namespace krajina
