// `krajina render`: one frame, headless (EGL surfaceless), to a PNG plus a JSON stats sidecar.
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "infinite_terrain.h"
#include "krajina/core/file_io.h"
#include "krajina/core/lod_checks.h"
#include "krajina/gl/context.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"
#include "render_common.h"
#include "scene_options.h"

namespace krajina::app {
namespace {

struct RenderOptions {
  TerrainOptions terrain;
  CameraOptions camera;
  MethodOptions method;
  std::string output = "krajina.png";
  std::string size = "1280x720";
  bool wireframe = false;
  bool no_cull = false;
  SceneOptions scene;
  InfiniteOptions infinite;
};

void runRender(AppContext& app, const RenderOptions& o) {
  app.loadSettings();
  const auto [w, h] = parseSize(o.size, "--size");
  // The sidecar sits beside the image: out.png -> out.json (out.json -> out.json.json, never the image
  // itself).
  std::string json_path = std::filesystem::path(o.output).replace_extension(".json").string();
  if (json_path == o.output) json_path += ".json";
  checkOutput(o.output);
  checkOutput(json_path);
  ResolvedScene scene = resolveScene(app, o.scene);
  const auto t_total = std::chrono::steady_clock::now();
  auto t0 = std::chrono::steady_clock::now();
  auto ctx = gl::HeadlessContext::create();
  if (!ctx) throw InternalError(ctx.error().message);
  const double context_ms = msSince(t0);

  // --infinite: the window of the endless terrain around the camera; the camera stays in world coordinates
  // (world_camera) and the renderer sees it in the window's (fs.camera).
  std::unique_ptr<InfiniteTerrain> infinite;
  PreparedTerrain terrain;
  gl::FrameSettings fs;
  Camera world_camera;
  if (o.infinite.streams()) {
    InfiniteOptions io = o.infinite;
    io.ambient_occlusion = scene.ambient_occlusion;  // the tiles' bakes
    infinite = InfiniteTerrain::create(app, o.terrain, o.method, io, InfiniteTerrain::startXZ(o.camera));
    terrain = infinite->prepared();
    world_camera = infinite->startCamera(app, o.camera);
    fs.camera = infinite->toLocal(world_camera);
  } else {
    terrain = prepareTerrain(app, o.terrain, o.method, w, h, o.camera);
    fs.camera = world_camera = resolveCamera(app, o.camera, *terrain.field);
    warnIfBelowTerrain(fs.camera, *terrain.field);
  }
  sunAtTerrainSite(app, o.scene, terrain, scene);
  fs.width_px = w;
  fs.height_px = h;
  fs.wireframe = o.wireframe;
  applyScene(scene, *terrain.field, fs);
  fs.splatCache = scene.splatCacheFor(false);  // one frame: the cache's whole fill costs more than it saves
  if (infinite) infinite->adjustFrame(scene, fs);

  t0 = std::chrono::steady_clock::now();
  auto renderer = gl::Renderer::create(
      *terrain.field, *terrain.method,
      infinite ? infinite->rendererOptions(app, scene) : rendererOptions(app, scene, &terrain));
  if (!renderer) throw InternalError(renderer.error().message);
  if (infinite) infinite->attachFarField(**renderer);
  const double upload_ms = msSince(t0);

  t0 = std::chrono::steady_clock::now();
  DrawList list;
  const View view = View::fromCamera(fs.camera, w, h, !o.no_cull);
  terrain.method->select(view, terrain.error_px, list);
  if (infinite) infinite->prepareFrame(world_camera, w, h);
  const double select_ms = msSince(t0);

  gl::RenderTarget target(w, h);
  target.bind();
  t0 = std::chrono::steady_clock::now();
  const gl::GpuTimings gpu = (*renderer)->render(fs, list, true);
  const double draw_ms = msSince(t0);
  // .pfm / .hdr: the linear frame (display units, before exposure and the tone curve); anything else: the
  // displayed image as a PNG.
  const std::string extension = lowerExtension(o.output);
  const bool linear = extension == ".pfm" || extension == ".hdr";
  t0 = std::chrono::steady_clock::now();
  const std::vector<float> radiance = linear ? (*renderer)->readLinearRgb() : std::vector<float>();
  const auto rgb = linear ? std::vector<std::uint8_t>() : target.readRgb();
  const double readback_ms = msSince(t0);
  t0 = std::chrono::steady_clock::now();
  if (extension == ".pfm")
    writePfm(o.output, w, h, 3, radiance);
  else if (extension == ".hdr")
    writeRadianceHdr(o.output, w, h, radiance);
  else
    writePngRgb(o.output, w, h, rgb);
  const double write_ms = msSince(t0);
  if ((*ctx)->debug().errorCount() != 0)
    throw InternalError(fmt::format("{} OpenGL errors while rendering", (*ctx)->debug().errorCount()));

  // The drawn mesh's screen-space error against the true surface (every 2nd sample), as `mesh` prints it.
  t0 = std::chrono::steady_clock::now();
  TriangleMesh drawn;
  terrain.method->drawnTriangles(view, list, drawn);
  const ScreenErrorReport error = measureScreenSpaceError(*terrain.field, drawn, view, 2);
  const double error_ms = msSince(t0);

  const LodStats stats = terrain.method->stats();
  nlohmann::json j;
  j["image"] = o.output;
  j["image_encoding"] = linear ? "linear radiance (display units), before exposure" : "sRGB, tone-mapped";
  j["size"] = {w, h};
  j["renderer"] = (*ctx)->info().renderer;
  j["sky"] = {{"model", std::string(skyModelName(fs.sky.model))},
              {"tier", std::string(skyTierName((*renderer)->sky().tier()))},
              {"exposure", (*renderer)->sky().exposure()}};
  j["sun"] = sunJson(scene.sun_source, scene.sun);
  j["lighting"] = {
      {"shadows", std::string(Settings::Lighting::kShadowsNames[std::size_t(fs.terrainShadows)])},
      {"ambient_occlusion", fs.ambientOcclusion},
      {"materials", std::string(kMaterialModeNames[std::size_t(fs.materials)])},
      {"splat_map", scene.material_options.userSplat
                        ? nlohmann::json(scene.material_options.userSplat->source)
                        : nlohmann::json(nullptr)},
      {"lighting", std::string(gl::kLightingModelNames[std::size_t(fs.lighting)])},

      {"fog_density_per_m", fs.fogDensity_per_m}};
  j["splat_cache"] = splatCacheJson(**renderer, fs);
  j["sea_level_m"] = fs.seaLevel_m ? nlohmann::json(*fs.seaLevel_m) : nlohmann::json(nullptr);
  j["passes"] = std::vector<std::string>((*renderer)->lastPasses().begin(), (*renderer)->lastPasses().end());
  j["method"] = std::string(terrain.method->name());
  j["error_px"] = terrain.error_px;
  j["measured_error_px"] = {
      {"max", error.maxErrorPx}, {"mean", error.meanErrorPx}, {"samples", error.samples}};
  if (nlohmann::json lod = lodGuaranteeJson(terrain, view); !lod.empty()) j["lod"] = lod;
  j["camera"] = {
      {"position_m", {world_camera.position_m.x, world_camera.position_m.y, world_camera.position_m.z}},
      {"yaw_deg", fs.camera.yaw_deg},
      {"pitch_deg", fs.camera.pitch_deg},
      {"fov_deg", fs.camera.fovY_deg}};
  j["terrain"] = {{"width", terrain.field->width()},
                  {"height", terrain.field->height()},
                  {"spacing_m", terrain.field->spacing()}};
  if (infinite) {
    const TileCacheStats cs = infinite->cache().stats();
    j[o.infinite.tiles ? "tiles" : "infinite"] = {
        {"source", infinite->describe()},
        {"window_origin_m", {infinite->origin_m().x, infinite->origin_m().y}},
        {"tiles_resident", cs.residentTiles},
        {"cache_bytes", cs.residentBytes},
        {"cache_peak_bytes", cs.peakBytes},
        {"cache_cap_bytes", infinite->cache().capacityBytes()}};
    if (const FarFieldStream* far = infinite->farField()) {
      const TileCacheStats fc = far->cache().stats();
      j[o.infinite.tiles ? "tiles" : "infinite"]["far_field"] = {
          {"level", far->level()},
          {"window_origin_m", {far->origin_m().x, far->origin_m().y}},
          {"triangles", far->triangles()},
          {"tiles_resident", fc.residentTiles},
          {"cache_bytes", fc.residentBytes},
          {"cache_peak_bytes", fc.peakBytes},
          {"cache_cap_bytes", far->cache().capacityBytes()}};
    }
  }
  j["triangles"] = list.triangles;
  j["vertices"] = list.vertices;
  j["mesh_bytes"] = stats.meshBytes;
  j["gpu_bytes"] = (*renderer)->gpuBytes();
  j["ms"] = {{"context", context_ms},
             {"load", terrain.load_ms},
             {"lod_build", terrain.build_ms},
             {"upload", upload_ms},
             {"lod_select", select_ms},
             {"draw_cpu", draw_ms},
             {"shadow_update", gpu.shadowUpdate_ms},
             {"gpu_terrain", gpu.terrain_ms},
             {"gpu_sky", gpu.sky_ms},
             {"gpu_resolve", gpu.resolve_ms},
             {"readback", readback_ms},
             {"image_write", write_ms},
             {"measure_error", error_ms},
             {"total", msSince(t_total)}};
  writeTextFile(json_path, j.dump(2) + "\n");
  if (!app.quiet)
    fmt::print("wrote {} ({}x{}, {} triangles) and {}\n", o.output, w, h, list.triangles, json_path);
}

}  // namespace

void registerRender(CLI::App& root, AppContext& app) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* cmd = root.add_subcommand("render", "Render one frame headless (no display needed) to a PNG");
  addTerrainOptions(*cmd, opt->terrain);
  cmd->add_option(
         "-o,--output", opt->output,
         "Output image: .png (displayed), .pfm or .hdr (the linear HDR frame); a .json stats sidecar "
         "is written beside it")
      ->default_val("krajina.png");
  cmd->add_option("--size", opt->size, "Image size WxH")->default_val("1280x720");
  addCameraOptions(*cmd, opt->camera);
  addMethodOptions(*cmd, opt->method);
  addSceneOptions(*cmd, opt->scene);
  addInfiniteOptions(*cmd, opt->infinite);
  cmd->add_flag("--wireframe", opt->wireframe, "Draw the terrain as lines");
  cmd->add_flag("--no-cull", opt->no_cull, "Draw what is outside the view frustum too");
  cmd->callback([&app, opt] { runRender(app, *opt); });
}

}  // namespace krajina::app
