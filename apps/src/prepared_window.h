// Private to the streamed terrain (infinite_terrain.cpp, far_field_stream.cpp): what a window's prepare step
// makes on the window's worker, so the frame only uploads.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "krajina/core/lod.h"
#include "krajina/core/materials.h"

namespace krajina::app {

struct PreparedWindow {
  std::shared_ptr<LodMethod> method;
  SplatMap splat;
  std::vector<std::uint32_t> colour;
  std::vector<std::vector<std::uint32_t>> colour_levels;  // its mip levels (the upload is rows only)
  std::vector<std::uint8_t> holes;  // --nodata hole: the window's void mask (0 / 255), for the renderer
  bool has_maps = false;
};

}  // namespace krajina::app
