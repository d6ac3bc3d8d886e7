// `krajina mesh`: the mesh exactly as the method draws it for a camera, as OBJ (world-space positions, one
// shared vertex per position). Needs no GL.
#include <fmt/format.h>

#include "krajina/core/lod_checks.h"
#include "render_common.h"

namespace krajina::app {
namespace {

struct MeshOptions {
  TerrainOptions terrain;
  CameraOptions camera;
  MethodOptions method;
  std::string output;
  std::string size = "1280x720";
  bool no_cull = false;
};

}  // namespace

void registerMesh(CLI::App& root, AppContext& app) {
  auto opt = std::make_shared<MeshOptions>();
  CLI::App* cmd =
      root.add_subcommand("mesh", "Write the mesh a LOD method draws for a camera as Wavefront OBJ");
  addTerrainOptions(*cmd, opt->terrain);
  cmd->add_option("-o,--output", opt->output, "Output .obj")->required();
  cmd->add_option("--size", opt->size, "Viewport WxH the selection is made for")->default_val("1280x720");
  addCameraOptions(*cmd, opt->camera);
  addMethodOptions(*cmd, opt->method);
  cmd->add_flag("--no-cull", opt->no_cull, "Keep what is outside the view frustum");
  cmd->callback([&app, opt] {
    app.loadSettings();
    const auto [w, h] = parseSize(opt->size, "--size");
    checkOutput(opt->output);
    PreparedTerrain terrain = prepareTerrain(app, opt->terrain, opt->method, w, h, opt->camera);
    const Camera cam = resolveCamera(app, opt->camera, *terrain.field);
    const View view = View::fromCamera(cam, w, h, !opt->no_cull);
    DrawList list;
    terrain.method->select(view, terrain.error_px, list);
    TriangleMesh mesh;
    terrain.method->drawnTriangles(view, list, mesh);
    const ScreenErrorReport error = measureScreenSpaceError(*terrain.field, mesh, view, 2);
    if (auto st = writeObj(opt->output, std::move(mesh)); !st) throw UsageError(st.error().message);
    if (!app.quiet) {
      fmt::print("wrote {} ({} triangles; τ = {} px, measured error max {:.3f} px, mean {:.3f} px)\n",
                 opt->output, list.triangles, terrain.error_px, error.maxErrorPx, error.meanErrorPx);
      if (const std::string line = lodGuaranteeLine(terrain, view); !line.empty()) fmt::print("{}\n", line);
    }
  });
}

}  // namespace krajina::app
