// Shared by render, mesh and bench: a terrain, a LOD method built for it, and the per-phase timings.
#pragma once

#include <chrono>
#include <ctime>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "app.h"
#include "krajina/core/lod.h"

namespace krajina::app {

inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The CPU time every thread of the process has used so far, ms.
inline double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

struct MethodOptions {
  std::string method;  // empty: settings (terrain.method)
  float error_px = 0;  // 0: settings (terrain.error_px)
  LodConfig config;    // per-method build parameters (--block-size, --cdlod-grid, --ring-variant, --roam-*,
                       // --rustic-cluster)
  // The nested rings' layout (--ring-layout): "error" for τ from the whole map's bounds (rings.h:
  // ringLayoutForError), "region" for τ per view from per-region bounds (LodConfig::ringRegionBounds),
  // "budget" for LodConfig::ringTriangles, "thesis" the thesis's 6 × 32.
  std::string ring_layout = "error";
};
void addMethodOptions(CLI::App& cmd, MethodOptions& opt);

struct PreparedTerrain {
  std::string ring_layout = "error";
  std::shared_ptr<const Heightfield> field;
  ResourceKey key;                    // the field's in app.cache
  std::shared_ptr<LodMethod> method;  // shared: the viewer keeps the methods it built in app.cache
  float error_px = 1.0f;
  LodConfig config;
  double load_ms = 0, build_ms = 0;
  // The file's south-west sample, when it is georeferenced: the materials' snow and tree line from its
  // latitude, the real sun at the map's centre (sunAtTerrainSite).
  std::optional<GeoSite> site;
  std::optional<GeoSite> centre;  // the whole map's centre (siteCentre), where the real sun is seen from
  std::shared_ptr<const std::vector<std::uint8_t>> holes;  // --nodata hole: the raster's voids (loadTerrain)
};
// The rings' layout is made for a viewport of width × height pixels seen through `camera`'s field of view
// (the command's camera options; default: the default view's).
PreparedTerrain prepareTerrain(AppContext& app, const TerrainOptions& terrain, const MethodOptions& method,
                               int viewport_width_px, int viewport_height_px,
                               const CameraOptions& camera = {});

// What a method guarantees for `view`, for the JSON and the console: the rings' layout and the error bound it
// achieves ({"ring_layout": …, "ring_triangles": …, "error_bound_px": …}); for the others nothing.
nlohmann::json lodGuaranteeJson(const PreparedTerrain& terrain, const View& view);
// One line for the console ("" for methods other than the rings).
std::string lodGuaranteeLine(const PreparedTerrain& terrain, const View& view);

}  // namespace krajina::app
