// Shared by render, mesh and bench: a terrain, a LOD method built for it, and the per-phase timings.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "app.h"
#include "krajina/core/lod.h"

namespace krajina::app {

inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct MethodOptions {
  std::string method;  // empty: settings (terrain.method)
  float error_px = 0;  // 0: settings (terrain.error_px)
  LodConfig config;    // per-method build parameters (--block-size, --cdlod-grid, --ring-variant, --roam-*)
};
void addMethodOptions(CLI::App& cmd, MethodOptions& opt);

struct PreparedTerrain {
  std::shared_ptr<const Heightfield> field;
  ResourceKey key;                    // the field's in app.cache
  std::shared_ptr<LodMethod> method;  // shared: the viewer keeps the methods it built in app.cache
  float error_px = 1.0f;
  LodConfig config;
  double load_ms = 0, build_ms = 0;
};
PreparedTerrain prepareTerrain(AppContext& app, const TerrainOptions& terrain, const MethodOptions& method);

}  // namespace krajina::app
