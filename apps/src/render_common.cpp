#include "render_common.h"

#include <map>
#include <string>

#include <fmt/format.h>

namespace krajina::app {

void addMethodOptions(CLI::App& cmd, MethodOptions& opt) {
  std::string names;
  for (const auto& n : lodMethodNames()) names += (names.empty() ? "" : "|") + n;
  cmd.add_option("--method", opt.method,
                 "Terrain LOD method: " + names + " (default: settings, else reference)");
  cmd.add_option("--error", opt.error_px, "Allowed screen-space error in pixels")
      ->check(finiteRange(1e-3, 1e3));
  cmd.add_option("--block-size", opt.config.blockSize,
                 "Geo-MipMapping block side in vertices: 17, 33, 65 or 129")
      ->default_val(opt.config.blockSize)
      ->check(CLI::IsMember({17, 33, 65, 129}));
  cmd.add_option("--cdlod-grid", opt.config.cdlodGridQuads, "CDLOD node grid in quads per side")
      ->default_val(opt.config.cdlodGridQuads)
      ->check(CLI::IsMember({16, 32, 64, 128}));
  cmd.add_option("--ring-variant", opt.config.ringDuplicateVariant,
                 "Nested rings duplicate-vertex search: 0 none, 1, 2, 3, 12 (1+2), 13 (1+3)")
      ->default_val(opt.config.ringDuplicateVariant)
      ->check(CLI::IsMember({0, 1, 2, 3, 12, 13}));
  const std::map<std::string, LodConfig::RoamMode> roam_modes{{"queues", LodConfig::RoamMode::Queues},
                                                              {"rebuild", LodConfig::RoamMode::Rebuild}};
  cmd.add_option(
         "--roam-mode", opt.config.roamMode,
         "ROAM's adaptation: queues (split/merge queues, frame to frame) or rebuild (split-only every frame)")
      ->default_str("queues")
      ->transform(CLI::CheckedTransformer(roam_modes));
  cmd.add_option("--roam-segments", opt.config.roamSegments,
                 "ROAM segments per side, a power of two (the thesis: 8, 16, 32): the coarsest mesh")
      ->default_val(opt.config.roamSegments)
      ->check(CLI::Range(1, 16384));
  cmd.add_option("--roam-target", opt.config.roamTriangleTarget,
                 "ROAM triangle target (the thesis's AdaptModel: τ adapts to it); 0: hold τ")
      ->default_val(opt.config.roamTriangleTarget)
      ->check(CLI::Range(0, 100000000));
  cmd.add_option("--roam-morph", opt.config.roamMorphFraction,
                 "ROAM geomorph band, a fraction of τ (0: no geomorph)")
      ->default_val(opt.config.roamMorphFraction)
      ->check(CLI::Range(0.0, 0.9));
}

PreparedTerrain prepareTerrain(AppContext& app, const TerrainOptions& terrain, const MethodOptions& method) {
  PreparedTerrain p;
  auto t0 = std::chrono::steady_clock::now();
  p.field = loadTerrain(app, terrain, nullptr, nullptr, &p.key);
  p.load_ms = msSince(t0);
  const std::string name = method.method.empty() ? app.settings.terrain.method : method.method;
  p.error_px = method.error_px > 0 ? method.error_px : app.settings.terrain.error_px;
  p.method = orUsageError(makeLodMethod(name));
  t0 = std::chrono::steady_clock::now();
  p.config = method.config;
  if (auto st = p.method->build(*p.field, p.config); !st) throw UsageError(st.error().message);
  p.build_ms = msSince(t0);
  return p;
}

}  // namespace krajina::app
