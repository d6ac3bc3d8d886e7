#include "render_common.h"

#include <map>
#include <string>

#include <fmt/format.h>

#include "krajina/core/clipmap.h"
#include "krajina/core/rings.h"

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
  cmd.add_option("--cdlod-grid", opt.config.cdlodGridQuads,
                 "CDLOD node grid in quads per side; 0: auto, by the map's size (8 up to 4097², then the "
                 "longer side / 256)")
      ->default_val(opt.config.cdlodGridQuads)
      ->check(CLI::IsMember({0, 8, 16, 32, 64, 128}));
  cmd.add_option("--ring-variant", opt.config.ringDuplicateVariant,
                 "Nested rings duplicate-vertex search: 0 none, 1, 2, 3, 12 (1+2), 13 (1+3)")
      ->default_val(opt.config.ringDuplicateVariant)
      ->check(CLI::IsMember({0, 1, 2, 3, 12, 13}));
  cmd.add_option("--ring-layout", opt.ring_layout,
                 "Nested rings layout: error (for --error from the whole map's bounds, the default), region "
                 "(for --error, each view's from per-region bounds: fewer triangles, the mesh rebuilt when "
                 "the view needs another layout), budget (the smallest error that fits the triangle budget), "
                 "thesis (6 x 32 steps, 39 552 triangles)")
      ->default_val(opt.ring_layout)
      ->check(CLI::IsMember({"error", "region", "budget", "thesis"}));
  cmd.add_option("--clipmap-size", opt.config.clipmapRingSize,
                 "Geometry clipmap ring size n = 2^k - 1 (15..1023); 0: the smallest that holds --error")
      ->default_val(opt.config.clipmapRingSize)
      ->check(CLI::IsMember({0, 15, 31, 63, 127, 255, 511, 1023}));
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
  cmd.add_option("--rustic-cluster", opt.config.rusticClusterDepth,
                 "RUSTiC cluster depth in bintree levels (2^depth triangles a cluster): 2, 4, 6, 8 or 10; "
                 "RUSTiC also takes the --roam-* options but --roam-morph")
      ->default_val(opt.config.rusticClusterDepth)
      ->check(CLI::IsMember({2, 4, 6, 8, 10}));
}

PreparedTerrain prepareTerrain(AppContext& app, const TerrainOptions& terrain, const MethodOptions& method,
                               int viewport_width_px, int viewport_height_px, const CameraOptions& camera) {
  PreparedTerrain p;
  auto t0 = std::chrono::steady_clock::now();
  p.field = loadTerrain(app, terrain, nullptr, nullptr, &p.key, nullptr, &p.site, &p.holes);
  if (p.site) p.centre = siteCentre(*p.site, *p.field);
  p.load_ms = msSince(t0);
  const std::string name = method.method.empty() ? app.settings.terrain.method : method.method;
  p.error_px = method.error_px > 0 ? method.error_px : app.settings.terrain.error_px;
  p.method = orUsageError(makeLodMethod(name));
  t0 = std::chrono::steady_clock::now();
  p.config = method.config;
  p.ring_layout = method.ring_layout;
  {
    // The rings' layout is fixed at build: for τ and this viewport's projection, for the budget, or the
    // thesis's (set whatever the method: the viewer builds the rings from this config when switched to).
    const View view =
        View::fromCamera(resolveCamera(app, camera, *p.field), viewport_width_px, viewport_height_px);
    p.config.ringProjectionScale_px = projectionScalePx(view);
    const bool for_error = p.ring_layout == "error" || p.ring_layout == "region";
    p.config.ringErrorPx = for_error ? p.error_px : 0.0f;
    p.config.ringRegionBounds = p.ring_layout == "region";
    if (p.ring_layout == "thesis") p.config.ringTriangles = 0;
    p.config.clipmapErrorPx = p.error_px;
  }
  if (auto st = p.method->build(*p.field, p.config); !st) throw UsageError(st.error().message);
  p.build_ms = msSince(t0);
  return p;
}

nlohmann::json lodGuaranteeJson(const PreparedTerrain& terrain, const View& view) {
  if (const auto* clipmap = dynamic_cast<const ClipmapLod*>(terrain.method.get()))
    return {{"clipmap_ring_size", clipmap->layout().ringSize},
            {"clipmap_levels", clipmap->layout().levels},
            {"clipmap_size_from", clipmap->ringSizeGiven() ? "--clipmap-size" : "error"},
            {"error_bound_px", clipmap->errorBoundPx(view)}};
  const auto* rings = dynamic_cast<const RingsLod*>(terrain.method.get());
  if (!rings) return nlohmann::json::object();
  return {{"ring_layout", terrain.ring_layout},
          {"ring_triangles", rings->ringMesh().drawnTriangles},
          {"error_bound_px", rings->errorBoundPx(view)}};
}

std::string lodGuaranteeLine(const PreparedTerrain& terrain, const View& view) {
  if (const auto* clipmap = dynamic_cast<const ClipmapLod*>(terrain.method.get())) {
    const ClipmapLayout& l = clipmap->layout();
    const float bound = clipmap->errorBoundPx(view);
    if (clipmap->ringSizeGiven())
      return fmt::format(
          "clipmap: ring size {} ({} levels) from --clipmap-size, not made for τ: error bound {:.3f} px",
          l.ringSize, l.levels, bound);
    return fmt::format("clipmap: ring size {} ({} levels) for τ = {} px, error bound {:.3f} px{}", l.ringSize,
                       l.levels, terrain.error_px, bound,
                       bound > terrain.error_px ? " (the largest ring size does not reach τ)" : "");
  }
  const auto* rings = dynamic_cast<const RingsLod*>(terrain.method.get());
  if (!rings) return "";
  if (rings->regionBounds()) {  // the layout follows the view: make this view's
    DrawList list;
    terrain.method->select(view, terrain.error_px, list);
  }
  const float bound = rings->errorBoundPx(view);
  if (terrain.ring_layout == "error" || terrain.ring_layout == "region")
    return fmt::format("rings: {}layout for τ = {} px ({} triangles), error bound {:.3f} px",
                       rings->regionBounds() ? "per-view " : "", terrain.error_px,
                       rings->ringMesh().drawnTriangles, bound);
  return fmt::format("rings: {} layout ({} triangles), not made for τ: error bound {:.3f} px",
                     terrain.ring_layout, rings->ringMesh().drawnTriangles, bound);
}

}  // namespace krajina::app
