// The drawer's side of a MeshStream (lod.h): copies of the stream in N regions of one buffer (a persistently
// mapped, multi-buffered ring: the region a frame writes is one the GPU has finished reading), each brought
// up to date when it is written again with the union of the pages changed since it was last written. The
// union is of page numbers and the copy reads the pages' current contents, so no old delta is ever kept.
// A region that holds another generation of the stream (or something else: invalidate) gets all of it, and
// so do all of them when a frame's changes were not seen (a list passed over): frame numbers say so; and so
// does one whose marked pages hold as many bytes as the whole stream (a fast camera).
//
// The GL drawer (gl/src/drawer_dynamic.cpp) writes into its mapped regions through this; tests write into
// plain memory, the CPU model of that drawer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "krajina/core/lod.h"

namespace krajina {

class StreamMirrors {
 public:
  explicit StreamMirrors(int regions);
  // Where one region holds the stream: room for at least stream.vertices and stream.indices.
  struct Target {
    StreamVertex* vertices = nullptr;
    std::uint32_t* indices = nullptr;
  };
  struct Written {
    bool whole = false;
    std::size_t bytes = 0;
  };
  // Notes the frame's changes (once: the same frame again adds nothing) and brings region `region` up to
  // date in `target`. Precondition: stream.generation ≠ 0.
  Written update(const MeshStream& stream, int region, Target target);
  void invalidate(int region);  // its memory now holds something else
  void invalidateAll();         // (a new buffer)

 private:
  struct Region {
    bool valid = false;  // holds generation_ up to the pages marked
    std::vector<std::uint8_t> vertexMark, indexMark;
    std::vector<std::uint32_t> vertexPages, indexPages;
  };
  static void mark(std::vector<std::uint8_t>& marks, std::vector<std::uint32_t>& list, std::uint32_t page);
  std::vector<Region> regions_;
  std::uint64_t generation_ = 0, frame_ = 0;
};

}  // namespace krajina
