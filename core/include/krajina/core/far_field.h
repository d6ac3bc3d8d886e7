// The far field of a streamed terrain (core/tile_window.h): a second, coarser window of the same tiles (level
// L: 2^L times the spacing and extent of a tile) around the camera, drawn where the fine window ends. What it
// needs beyond the window machinery is here, on the CPU, so the tests see it without GL:
//
//   the hole     the fine window's footprint in the coarse window's coordinates. The coarse window's draws
//                wholly inside the footprint shrunk by a margin are dropped (cullInsideHole: no triangles
//                spent under the fine terrain); those across the footprint's edge stay, so the coarse surface
//                runs on under the fine one.
//   the drop     where the two overlap (inside the footprint) the coarse surface is lowered, by
//   farFieldDrop_m
//                at full depth into the footprint and ramping from 0 at its edge over one coarse sample
//                (terrain_vertex.glsl under KRAJINA_FAR_FIELD_HOLE). The coarse surface is then below the
//                fine one wherever the fine one is drawn, so the depth test shows the fine terrain there
//                without z-fighting, and a ray that passes over the fine window's edge meets the coarse
//                surface (its ramp or beyond it): no crack, whichever of the two is higher at the edge. The
//                alternatives: a skirt hangs a wall from the fine window's edge (it covers the crack where
//                the coarse surface is lower, not where it is higher, and every method's drawer would need
//                one); morphing the coarse level to the fine heights at the border needs the fine heights in
//                the coarse window's prepare step, which runs apart from the fine window's.
//   the drop's size  the two surfaces differ by the level's interpolation error (the fine surface between
//                coarse samples; coarseLevelError_m measures it) plus each window's LOD error (CDLOD: at most
//                τ pixels, so τ·d·2·tan(fov/2)/height metres at distance d): drop = base_m + perMetre·d, base
//                the level's spacing (the interpolation error of slopes up to 1:1, the tests' bound),
//                perMetre two LOD budgets.
//   the fog      with a far field the fog hides the coarse window's edge instead of the fine one's:
//                farFieldFogDensity.
#pragma once

#include <cstdint>

#include <glm/vec2.hpp>

#include "krajina/core/cdlod.h"
#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"

namespace krajina {

// A rectangle in a field's local x, z (metres).
struct FarFieldHole {
  glm::vec2 lo{0.0f}, hi{0.0f};
  bool contains(glm::vec2 lo_in, glm::vec2 hi_in) const {
    return lo_in.x >= lo.x && lo_in.y >= lo.y && hi_in.x <= hi.x && hi_in.y <= hi.y;
  }
};

// Drops the GridInstances of `method`'s selection and the quadrants of partial ones that lie wholly inside
// `hole` shrunk by margin_m on every side (with their coarse sub-blocks); list.triangles and list.vertices
// are counted again by the method (CdlodLod::recount). Returns the quadrants dropped.
std::size_t cullInsideHole(DrawList& list, const FarFieldHole& hole, float margin_m, const CdlodLod& method);

// The drop below the fine surface at distance d from the eye: base_m + perMetre·d (see above).
struct FarFieldDrop {
  float base_m = 0.0f, perMetre = 0.0f, ramp_m = 1.0f;
  float at(float distance_m) const { return base_m + perMetre * distance_m; }
};
// For a coarse level of `coarse_spacing_m` drawn with CDLOD at τ = error_px in a view fov_y_deg high over
// height_px pixels.
FarFieldDrop farFieldDrop(float coarse_spacing_m, double error_px, double fov_y_deg, int height_px);

// The largest |fine − coarse| over the fine field's samples that the coarse field covers, the coarse field
// read bilinearly: the level's interpolation error (the fine field's sample (i, j) at fine_origin_m +
// (i, j)·fine spacing, the coarse one's likewise; both in one frame of world metres).
float coarseLevelError_m(const Heightfield& fine, glm::dvec2 fine_origin_m, const Heightfield& coarse,
                         glm::dvec2 coarse_origin_m);

// Height fog that leaves 20 % of the light at `edge_m` (the nearest the camera comes to the drawn terrain's
// edge): ln 5 / edge_m per metre.
double farFieldFogDensity(double edge_m);

}  // namespace krajina
