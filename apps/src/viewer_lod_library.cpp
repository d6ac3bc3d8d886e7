#include "viewer_lod_library.h"

#include <algorithm>
#include <string>

#include <fmt/format.h>

namespace krajina::app {

LodLibrary::LodLibrary(ResourceCache& cache, ResourceKey terrain, const Heightfield& field, LodConfig config)
    : cache_(cache), terrain_(std::move(terrain)), field_(field), config_(config) {}

ResourceKey LodLibrary::key(std::string_view name) const {
  const LodConfig& c = config_;
  return {
      terrain_.id,
      fmt::format("{} lod={} tile={} block={} grid={} morph={} rings={}/{}/{}/{}/{} clipmap={}/{}",
                  terrain_.variant, name, c.tileQuads, c.blockSize, c.cdlodGridQuads, c.cdlodMorphFraction,
                  c.ringDuplicateVariant, c.ringErrorPx, c.ringTriangles, c.ringProjectionScale_px,
                  c.ringRegionBounds ? "region" : "map", c.clipmapRingSize, c.clipmapErrorPx)};
}

void LodLibrary::adopt(std::shared_ptr<LodMethod> method) {
  auto held = cache_.acquire<Built>(key(method->name()), [&]() -> Result<Built> { return Built{method}; });
  if (held && std::find(held_.begin(), held_.end(), *held) == held_.end()) held_.push_back(*held);
}

Result<std::shared_ptr<LodMethod>> LodLibrary::get(std::string_view name) {
  bool built_now = false;
  auto held = cache_.acquire<Built>(key(name), [&]() -> Result<Built> {
    auto made = makeLodMethod(name);
    if (!made) return made.error();
    if (auto st = (*made)->build(field_, config_); !st) return st.error();
    built_now = true;
    return Built{std::move(*made)};
  });
  if (!held) return held.error();
  if (built_now) ++builds_;
  last_reused_ = !built_now;
  if (std::find(held_.begin(), held_.end(), *held) == held_.end()) held_.push_back(*held);
  return (*held)->method;
}

}  // namespace krajina::app
