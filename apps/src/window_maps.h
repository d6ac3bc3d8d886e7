// Private to the streamed terrain (infinite_terrain.cpp, far_field_stream.cpp): a window's materials maps as
// its prepare step makes them off the render thread — the splat map by the rules at the window's origin, the
// colour map from the layers' mean albedos and its mip levels (the staged upload is rows only).
#pragma once

#include <glm/vec2.hpp>

#include "krajina/core/heightfield.h"
#include "krajina/core/material_layers.h"
#include "krajina/core/materials.h"

namespace krajina::app {

// The most samples a side a streamed window (the fine one or the far field's) may have: 8193² is 256 MiB of
// heights and about 1.6 GiB of GPU textures with the second set (25 B a sample); larger asks are refused.
inline constexpr int kMaxWindowSamples = 8193;

// Fills out.splat, out.colour, out.colour_levels and sets out.has_maps.
template <class Prepared>
void makeWindowMaps(Prepared& out, const Heightfield& field, const MaterialRules& rules,
                    const MaterialLayerSet& layers, glm::dvec2 origin_m) {
  out.splat = computeSplatMap(field, {}, rules, 1, origin_m);
  out.colour = computeColourMap(out.splat, layers.meanAlbedo, 1);
  out.colour_levels = colourMapLevels(out.colour, field.width(), field.height());
  out.has_maps = true;
}

}  // namespace krajina::app
