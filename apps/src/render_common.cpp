#include "render_common.h"

#include <fmt/format.h>

namespace krajina::app {

void addMethodOptions(CLI::App& cmd, MethodOptions& opt) {
  std::string names;
  for (const auto& n : lodMethodNames()) names += (names.empty() ? "" : "|") + n;
  cmd.add_option("--method", opt.method,
                 "Terrain LOD method: " + names + " (default: settings, else reference)");
  cmd.add_option("--error", opt.error_px, "Allowed screen-space error in pixels")
      ->check(finiteRange(1e-3, 1e3));
}

PreparedTerrain prepareTerrain(AppContext& app, const TerrainOptions& terrain, const MethodOptions& method) {
  PreparedTerrain p;
  auto t0 = std::chrono::steady_clock::now();
  p.field = loadTerrain(app, terrain);
  p.load_ms = msSince(t0);
  const std::string name = method.method.empty() ? app.settings.terrain.method : method.method;
  p.error_px = method.error_px > 0 ? method.error_px : app.settings.terrain.error_px;
  p.method = orUsageError(makeLodMethod(name));
  t0 = std::chrono::steady_clock::now();
  if (auto st = p.method->build(*p.field, LodConfig{}); !st) throw UsageError(st.error().message);
  p.build_ms = msSince(t0);
  return p;
}

}  // namespace krajina::app
