// The LOD methods the viewer has built for its terrain, each the resource cache's entry {terrain, method name
// and build parameters} (core/resource_cache.h), held for the session: switching back to a method reuses its
// build (the nested rings take seconds at a small τ). At most one build per method is alive. Plain data over
// krajina_core: krajina_viewer_tests runs it without GL.
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "krajina/core/heightfield.h"
#include "krajina/core/lod.h"
#include "krajina/core/resource_cache.h"
#include "krajina/core/result.h"

namespace krajina::app {

class LodLibrary {
 public:
  // `terrain`: the field's own key in `cache`; `cache` and `field` outlive the library.
  LodLibrary(ResourceCache& cache, ResourceKey terrain, const Heightfield& field, LodConfig config);

  // Holds a method built elsewhere (the viewer's starting one) under its name.
  void adopt(std::shared_ptr<LodMethod> method);
  // The method of that name for this terrain, built on first use; an unknown name or a failed build is an
  // Error (nothing is held then).
  Result<std::shared_ptr<LodMethod>> get(std::string_view name);
  // Whether the last get() found the method already built.
  bool lastReused() const { return last_reused_; }
  std::size_t builds() const { return builds_; }

 private:
  struct Built {
    std::shared_ptr<LodMethod> method;
  };
  ResourceKey key(std::string_view name) const;

  ResourceCache& cache_;
  ResourceKey terrain_;
  const Heightfield& field_;
  LodConfig config_;
  std::vector<std::shared_ptr<const Built>> held_;  // the cache keeps only weak references
  bool last_reused_ = false;
  std::size_t builds_ = 0;
};

}  // namespace krajina::app
