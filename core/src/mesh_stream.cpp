#include "krajina/core/mesh_stream.h"

#include <algorithm>
#include <cstring>

namespace krajina {

StreamMirrors::StreamMirrors(int regions) : regions_(std::size_t(std::max(regions, 1))) {}

void StreamMirrors::mark(std::vector<std::uint8_t>& marks, std::vector<std::uint32_t>& list,
                         std::uint32_t page) {
  if (page >= marks.size()) marks.resize(std::size_t(page) + 1, 0);
  if (marks[page]) return;
  marks[page] = 1;
  list.push_back(page);
}

void StreamMirrors::invalidate(int region) {
  Region& r = regions_[std::size_t(region)];
  r.valid = false;
  for (const std::uint32_t p : r.vertexPages) r.vertexMark[p] = 0;
  for (const std::uint32_t p : r.indexPages) r.indexMark[p] = 0;
  r.vertexPages.clear(), r.indexPages.clear();
}

void StreamMirrors::invalidateAll() {
  for (int k = 0; k < int(regions_.size()); ++k) invalidate(k);
}

StreamMirrors::Written StreamMirrors::update(const MeshStream& s, int region, Target target) {
  if (s.generation != generation_ || (s.frame != frame_ && s.frame != frame_ + 1)) {
    invalidateAll();  // a new stream, or frames whose changes were not seen
  } else if (s.frame == frame_ + 1) {
    for (Region& r : regions_) {
      if (!r.valid) continue;
      for (const std::uint32_t p : s.vertexPages) mark(r.vertexMark, r.vertexPages, p);
      for (const std::uint32_t p : s.indexPages) mark(r.indexMark, r.indexPages, p);
    }
  }
  generation_ = s.generation, frame_ = s.frame;
  Region& r = regions_[std::size_t(region)];
  Written w;
  // Pages marked more than the stream holds (a fast camera: ~1000 changes a frame scatter over the
  // vertex pages) cost more to copy one by one than it whole.
  constexpr std::size_t kV = MeshStream::kVertexPage, kI = 3 * std::size_t(MeshStream::kTrianglePage);
  const std::size_t marked = r.vertexPages.size() * kV * sizeof(StreamVertex) +
                             r.indexPages.size() * kI * sizeof(std::uint32_t),
                    whole = s.vertices.size_bytes() + s.indices.size_bytes();
  if (!r.valid || marked >= whole) {
    std::memcpy(target.vertices, s.vertices.data(), s.vertices.size_bytes());
    std::memcpy(target.indices, s.indices.data(), s.indices.size_bytes());
    w = {true, whole};
    invalidate(region);
    r.valid = true;
    return w;
  }
  // Pages only ever grow within a generation (freed slots and pages are reused), so every page marked
  // lies in the stream; the last vertex page may be partly used.
  for (const std::uint32_t p : r.vertexPages) {
    const std::size_t first = std::size_t(p) * kV;
    const std::size_t count = std::min(kV, s.vertices.size() - std::min(first, s.vertices.size()));
    std::memcpy(target.vertices + first, s.vertices.data() + first, count * sizeof(StreamVertex));
    w.bytes += count * sizeof(StreamVertex);
    r.vertexMark[p] = 0;
  }
  for (const std::uint32_t p : r.indexPages) {
    const std::size_t first = std::size_t(p) * kI;
    const std::size_t count = std::min(kI, s.indices.size() - std::min(first, s.indices.size()));
    std::memcpy(target.indices + first, s.indices.data() + first, count * sizeof(std::uint32_t));
    w.bytes += count * sizeof(std::uint32_t);
    r.indexMark[p] = 0;
  }
  r.vertexPages.clear(), r.indexPages.clear();
  return w;
}

}  // namespace krajina
