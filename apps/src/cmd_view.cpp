// `krajina view`: the interactive viewer (SDL2 window, OpenGL 4.5 core, Dear ImGui panel): the window and the
// frame loop. Without a display (no DISPLAY or WAYLAND_DISPLAY) it renders the default view headless to
// krajina.png instead and says so.
//
// The viewer's parts: the controls (viewer_keys.h, also `krajina view --keys` and README's table), what they
// do (viewer_controller.h, plain data, CPU-tested), SDL's events into the controller's input
// (viewer_sdl_input.h) and the panel (viewer_panel.h). Only these viewer files touch SDL2 and ImGui.
//
// Each frame runs core's scene loop (core/scene.h, the thesis's §3.2.1): the input is read, then
// SceneManager::frame advances the scene clock and runs the logic parts (the camera object: the controller;
// the sun object: the day cycle), draws (terrain, sky, panel), then delivers the frame's events (F12's
// screenshot).
//
// Sections: [Options] [Window] [Frame] [LOD switch] [Viewer] [Headless fallback] [Registration]
#include <SDL.h>
#include <backends/imgui_impl_opengl3.h>
#include <backends/imgui_impl_sdl.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <epoxy/gl.h>
#include <fmt/format.h>

#include "infinite_terrain.h"
#include "krajina/core/first_view.h"
#include "krajina/core/scene.h"
#include "krajina/core/sun.h"
#include "krajina/core/views.h"
#include "krajina/gl/context.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"
#include "render_common.h"
#include "scene_options.h"
#include "viewer_controller.h"
#include "viewer_keys.h"
#include "viewer_lod_library.h"
#include "viewer_panel.h"
#include "viewer_render_scale.h"
#include "viewer_sdl_input.h"

namespace krajina::app {
namespace {

// [Options] -------------------------------------------------------------------------------------------------

struct ViewOptions {
  TerrainOptions terrain;
  CameraOptions camera;
  MethodOptions method;
  SceneOptions scene;  // sky, lighting, fog, the sun (its model, date and place start the day cycle)
  std::string size;
  int frames = 0;  // 0: until closed
  std::string screenshot_dir = ".";
  std::string render_scale = "auto";  // or a fixed scale in [0.25, 1]
  bool print_keys = false;
  InfiniteOptions infinite;
};

// --infinite: the streamed window as the terrain, the camera's start in it (world: the start in the world),
// the scene's frame settings adjusted for it; otherwise the loaded terrain and its first view.
struct ViewerTerrain {
  std::unique_ptr<InfiniteTerrain> infinite;
  PreparedTerrain terrain;
  Camera start;  // in the terrain's (window's) coordinates
};
ViewerTerrain viewerTerrain(AppContext& app, const ViewOptions& o, const ResolvedScene& scene,
                            const MethodOptions& method, int w, int h) {
  ViewerTerrain v;
  if (o.infinite.streams()) {
    InfiniteOptions io = o.infinite;
    io.ambient_occlusion = scene.ambient_occlusion;  // the tiles' bakes
    v.infinite = InfiniteTerrain::create(app, o.terrain, o.method, io, InfiniteTerrain::startXZ(o.camera));
    v.terrain = v.infinite->prepared();
    v.start = v.infinite->toLocal(v.infinite->startCamera(app, o.camera));
  } else {
    v.terrain = prepareTerrain(app, o.terrain, method, w, h, o.camera);
    v.start = resolveCamera(app, o.camera, *v.terrain.field);
    warnIfBelowTerrain(v.start, *v.terrain.field);
  }
  return v;
}
std::unique_ptr<gl::Renderer> viewerRenderer(AppContext& app, const ResolvedScene& scene, ViewerTerrain& v) {
  auto made = gl::Renderer::create(
      *v.terrain.field, *v.terrain.method,
      v.infinite ? v.infinite->rendererOptions(app, scene) : rendererOptions(app, scene, &v.terrain));
  if (!made) throw InternalError(made.error().message);
  if (v.infinite) v.infinite->attach(**made);
  return std::move(*made);
}

bool haveDisplay() {
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (w && *w);
}

// [Window] --------------------------------------------------------------------------------------------------

// Owns SDL, the window, the GL context and ImGui; tears them down in order.
class Window {
 public:
  Window(int w, int h, bool vsync, bool fullscreen) {
    if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_TIMER) != 0)
      throw InternalError(fmt::format("SDL_Init failed: {}", SDL_GetError()));
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 4);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 5);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_FLAGS, SDL_GL_CONTEXT_DEBUG_FLAG);
    SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
    window_ = SDL_CreateWindow("krajina", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, w, h,
                               SDL_WINDOW_OPENGL | SDL_WINDOW_RESIZABLE | SDL_WINDOW_ALLOW_HIGHDPI |
                                   (fullscreen ? SDL_WINDOW_FULLSCREEN_DESKTOP : 0));
    if (!window_) throw InternalError(fmt::format("SDL_CreateWindow failed: {}", SDL_GetError()));
    context_ = SDL_GL_CreateContext(window_);
    if (!context_) throw InternalError(fmt::format("OpenGL 4.5 core context: {}", SDL_GetError()));
    SDL_GL_SetSwapInterval(vsync ? 1 : 0);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplSDL2_InitForOpenGL(window_, context_);
    ImGui_ImplOpenGL3_Init("#version 450");
  }
  ~Window() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplSDL2_Shutdown();
    ImGui::DestroyContext();
    SDL_GL_DeleteContext(context_);
    SDL_DestroyWindow(window_);
    SDL_Quit();
  }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  std::pair<int, int> drawableSize() const {
    int w = 0, h = 0;
    SDL_GL_GetDrawableSize(window_, &w, &h);
    return {std::max(w, 1), std::max(h, 1)};
  }
  // The panel is built between these two, over the frame already drawn into the default framebuffer.
  void beginUi() {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplSDL2_NewFrame();
    ImGui::NewFrame();
  }
  void endUi() {
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
  void swap() { SDL_GL_SwapWindow(window_); }

 private:
  SDL_Window* window_ = nullptr;
  SDL_GLContext context_ = nullptr;
};

// [Frame] ---------------------------------------------------------------------------------------------------

static_assert(int(ViewerShadows::Exact) == int(gl::TerrainShadows::Exact) &&
                  int(ViewerShadows::Map) == int(gl::TerrainShadows::Map) &&
                  int(ViewerShadows::Off) == int(gl::TerrainShadows::Off),
              "ViewerShadows follows gl::TerrainShadows");

// Everything the frame draws with, from the controller's state and the panel's sky.
gl::FrameSettings frameSettings(const ViewerState& state, const SunState& sun, const gl::SkySettings& sky,
                                float fog_density_per_m, double aerial_scale,
                                std::optional<double> sea_level_m, int width_px, int height_px,
                                double render_scale) {
  gl::FrameSettings fs;
  fs.renderScale = render_scale;
  fs.camera = state.camera;
  fs.width_px = width_px;
  fs.height_px = height_px;
  fs.sunDirection = sun.direction;
  if (state.sun.model == SunModel::Thesis) fs.sunColor = sun.color;  // the thesis's 12 colours
  fs.fogDensity_per_m = fog_density_per_m;
  fs.aerialDistanceScale = aerial_scale;
  fs.seaLevel_m = sea_level_m;
  fs.sky = sky;
  fs.wireframe = state.wireframe;
  fs.colorByLevel = state.color_by_level;
  fs.terrainShadows = gl::TerrainShadows(int(state.shadows));
  fs.waitForShadows = false;  // relight off the render thread: a moving sun never stalls a frame
  fs.ambientOcclusion = state.ambient_occlusion;
  fs.materials = state.materials;
  fs.splatCache = state.splat_cache;
  fs.splatCacheBudget_texels =
      splatCacheBudgetTexels(int(width_px * render_scale), int(height_px * render_scale));
  fs.lighting = state.light_map ? gl::TerrainLightingModel::LightMap : gl::TerrainLightingModel::PerPixel;
  return fs;
}

// [LOD switch] ----------------------------------------------------------------------------------------------

// Switches the LOD method live: the library's build of it (reused when built before) and the renderer's
// drawer for it (the lighting — AO, shadows — and the sky stay). On failure keeps the old method and returns
// why.
Status switchLodMethod(LodLibrary& library, const std::string& name, PreparedTerrain& terrain,
                       gl::Renderer& renderer) {
  auto method = library.get(name);
  if (!method) return method.error();
  if (auto drawer = renderer.setLodMethod(**method); !drawer) return drawer.error();
  terrain.method = std::move(*method);
  return Ok{};
}

// The viewer starts on an adaptive method, not the full grid: Geo-MipMapping, the fastest frame of the
// adaptive methods on the flight at τ = 2 (README, "Level of detail"), unless --method or the settings name
// another method than the default reference.
constexpr const char* kViewerDefaultMethod = "geomipmap";
MethodOptions viewerMethod(const AppContext& app, MethodOptions method) {
  if (method.method.empty() && app.settings.terrain.method == Settings::Terrain{}.method)
    method.method = kViewerDefaultMethod;
  return method;
}

// [Viewer] --------------------------------------------------------------------------------------------------

void runHeadlessFallback(AppContext& app, const ViewOptions& o, ResolvedScene scene);

void runView(AppContext& app, const ViewOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  app.loadSettings();
  ResolvedScene scene = resolveScene(app, o.scene);  // bad options exit 2 before any window opens
  if (!haveDisplay()) {
    runHeadlessFallback(app, o, scene);
    return;
  }
  int w = app.settings.window.width, h = app.settings.window.height;
  if (!o.size.empty()) std::tie(w, h) = parseSize(o.size, "--window");
  ViewerTerrain streamed = viewerTerrain(app, o, scene, viewerMethod(app, o.method), w, h);
  PreparedTerrain& terrain = streamed.terrain;
  InfiniteTerrain* infinite = streamed.infinite.get();
  sunAtTerrainSite(app, o.scene, terrain, scene);
  Window window(w, h, app.settings.window.vsync && o.frames == 0, app.settings.window.fullscreen);
  // The stream's GL objects (the far field's textures and drawer) go while the window's context is current:
  // `streamed` was made before the window, so without this it would outlive the context (also when an
  // exception unwinds). Declared before the renderer, so the renderer, which points at the far field, goes
  // first.
  struct StreamBeforeContext {
    ViewerTerrain& s;
    ~StreamBeforeContext() { s.infinite.reset(); }
  } stream_before_context{streamed};
  gl::DebugMessenger debug;
  debug.install();
  const gl::ContextInfo info = gl::queryContextInfo();
  std::unique_ptr<gl::Renderer> renderer = viewerRenderer(app, scene, streamed);
  const std::vector<std::string> method_names = lodMethodNames();
  // The LOD methods built in this session, the starting one first: switching back to one reuses it.
  LodLibrary lod_library(app.cache, terrain.key, *terrain.field, terrain.config);
  lod_library.adopt(terrain.method);
  const std::size_t method_index = std::size_t(
      std::find(method_names.begin(), method_names.end(), terrain.method->name()) - method_names.begin());

  ViewerConfig config;
  config.home = streamed.start;
  config.eye_height_m = app.settings.camera.eye_height_m;
  ViewerState initial;
  initial.camera = config.home;
  initial.speed_mps = std::max(app.settings.camera.speed_mps, 0.02 * terrain.field->extentX() / 10.0);
  initial.shadows = ViewerShadows(int(scene.terrain_shadows));
  initial.ambient_occlusion = scene.ambient_occlusion;
  initial.materials = scene.materials;
  initial.splat_cache = scene.splatCacheFor(true);
  initial.light_map = scene.lighting == gl::TerrainLightingModel::LightMap;
  initial.sun = scene.sun_source;
  // The manual angles start where the resolved sun is, so that switching to manual in the panel keeps it.
  initial.sun.azimuth_deg = scene.sun.azimuth_deg;
  initial.sun.elevation_deg = scene.sun.elevation_deg;
  ViewerController controller(*terrain.field, config, initial);
  ViewerPanel panel(method_names, method_index);
  gl::SkySettings sky = scene.sky;
  float fog_density = float(fogDensity(scene, *terrain.field));
  double aerial_scale = aerialDistanceScaleForExtent(*terrain.field);
  if (infinite) {
    gl::FrameSettings adjusted;
    adjusted.fogDensity_per_m = fog_density;
    infinite->adjustFrame(scene, adjusted);
    fog_density = float(adjusted.fogDensity_per_m);
    aerial_scale = adjusted.aerialDistanceScale;
  }

  // The scene: the camera (its logic part is the controller) and the sun (the day cycle, on the scene clock).
  // The clock starts at the sun's time of day when a thesis or SPA sun was asked for (--date, [sun] date),
  // else at the settings' [time] start_hour.
  SceneManager scenes;
  const double start_hour = scene.sun_source.model == SunModel::Manual ? app.settings.time.start_hour
                                                                       : timeOfDayHours(scene.sun_source);
  Scene& world = scenes.add(Scene("default", SceneTime(start_hour, app.settings.time.speed)));
  ViewerInput input;  // this frame's, read before SceneManager::frame
  SunState sun;
  std::string sun_error;
  SceneObject camera_object;
  camera_object.name = "camera";
  camera_object.position_m = controller.state().camera.position_m;
  camera_object.logic = [&](SceneObject& self, Scene& s, double frame_s) {
    controller.update(input, frame_s);
    self.position_m = controller.state().camera.position_m;
    if (controller.state().screenshot_requested) s.raise(NamedEvent{"viewer.screenshot", self.name});
  };
  world.add(std::move(camera_object));
  SceneObject sun_object;
  sun_object.name = "sun";
  sun_object.logic = [&](SceneObject& self, Scene& s, double) {
    sun = dayCycleSun(controller.state().sun, s.time().timeOfDayHours(), &sun_error);
    self.position_m = glm::dvec3(sun.direction);  // a direction: the sun is at infinity
  };
  world.add(std::move(sun_object));

  std::unique_ptr<gl::RenderTarget> target;
  DrawList list;
  int screenshot_index = 0;
  // After the frame is drawn, so the screenshot is this frame's terrain and sky (without the panel).
  world.subscribe("viewer.screenshot", [&](Scene&, const NamedEvent&) {
    const std::string path =
        (std::filesystem::path(o.screenshot_dir) / fmt::format("krajina-{:03}.png", screenshot_index++))
            .string();
    writePngRgb(path, target->width(), target->height(), target->readRgb());
    fmt::print("screenshot: {}\n", path);
  });

  ViewerPanelRequests requests;
  double frame_s = 0.0;
  RenderScale render_scale =
      o.render_scale == "auto" ? RenderScale() : RenderScale(std::stod(o.render_scale));
  const auto draw = [&](const Scene& s) {
    const auto [dw, dh] = window.drawableSize();
    if (!target || target->width() != dw || target->height() != dh)
      target = std::make_unique<gl::RenderTarget>(dw, dh);
    const ViewerState& state = controller.state();
    const auto t_select = std::chrono::steady_clock::now();
    if (!state.freeze_lod) {
      terrain.method->select(View::fromCamera(state.camera, dw, dh), terrain.error_px, list);
      if (infinite) {  // the far field's draws, for the camera in the world
        Camera world_camera = state.camera;
        world_camera.position_m += glm::dvec3(infinite->origin_m().x, 0.0, infinite->origin_m().y);
        infinite->prepareFrame(world_camera, dw, dh);
      }
    }
    const double select_ms = msSince(t_select);
    target->bind();
    const gl::GpuTimings gpu =
        renderer->render(frameSettings(state, sun, sky, fog_density, aerial_scale, scene.sea_level_m, dw, dh,
                                       render_scale.scale()),
                         list);
    glBlitNamedFramebuffer(target->framebuffer(), 0, 0, 0, dw, dh, 0, 0, dw, dh, GL_COLOR_BUFFER_BIT,
                           GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, dw, dh);

    ViewerPanelStats stats;
    stats.frame_s = frame_s;
    stats.gl_renderer = info.renderer;
    stats.triangles = list.triangles;
    stats.select_ms = select_ms;
    stats.gpu = gpu;
    stats.time_of_day_h = s.time().timeOfDayHours();
    stats.time_speed = s.time().speed();
    stats.resolved_tier = renderer->sky().tier();
    stats.sun_error = sun_error;
    window.beginUi();
    requests = panel.draw(controller.state(),
                          ViewerPanelEdits{sky, fog_density, terrain.error_px, render_scale}, stats);
    window.endUi();
  };

  int frame = 0;
  auto last = std::chrono::steady_clock::now();
  double first_frame_ms = 0.0;
  while (!controller.state().quit_requested && (o.frames == 0 || frame < o.frames)) {
    input = pollViewerInput();
    const auto now = std::chrono::steady_clock::now();
    frame_s = std::chrono::duration<double>(now - last).count();
    last = now;
    panel.recordFrame(frame_s);
    if (frame > 0) render_scale.update(frame_s * 1000.0);  // the first frame's time includes the start
    // A frozen selection is in the shown windows' coordinates: the windows stay while it is frozen (a moved
    // one would draw the old selection over the new field).
    if (infinite && !controller.state().freeze_lod) {
      // The camera in the world; when the window moved, everything in its coordinates moves with it.
      const glm::dvec2 origin = infinite->origin_m();
      Camera world_camera = controller.state().camera;
      world_camera.position_m += glm::dvec3(origin.x, 0.0, origin.y);
      if (infinite->update(world_camera.position_m, *renderer)) {
        terrain = infinite->prepared();
        controller.rebase(*terrain.field, infinite->origin_m() - origin);
      }
    }
    if (auto st = scenes.frame(frame_s, draw); !st) throw InternalError(st.error().message);
    // What the panel asked for, now that nothing of this frame uses the old values.
    if (requests.lod_method && infinite) {
      panel.setStatus("--infinite streams cdlod only: the other methods draw a whole map");
    } else if (requests.lod_method) {
      const std::size_t k = *requests.lod_method;
      if (const Status switched = switchLodMethod(lod_library, method_names[k], terrain, *renderer))
        panel.setMethod(k,
                        fmt::format("{} in {:.1f} ms", lod_library.lastReused() ? "reused, built" : "built",
                                    terrain.method->stats().buildMs));
      else
        panel.setStatus(switched.error().message);
    }
    if (requests.time_of_day_h) world.time() = SceneTime(*requests.time_of_day_h, world.time().speed());
    if (requests.time_speed) world.time().setSpeed(*requests.time_speed);
    setMouseLook(controller.state().looking);
    window.swap();
    if (frame == 0) first_frame_ms = msSince(t_start);
    if (app.settings.window.fps_limit > 0) {
      const double budget = 1.0 / app.settings.window.fps_limit;
      const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - now).count();
      if (spent < budget) SDL_Delay(Uint32((budget - spent) * 1000.0));
    }
    ++frame;
  }
  if (debug.errorCount() != 0)
    throw InternalError(fmt::format("{} OpenGL errors in the viewer", debug.errorCount()));
  if (o.frames > 0 && !app.quiet)
    fmt::print(
        "viewer: {} frames on {}, first frame after {:.0f} ms, last frame {:.1f} ms, {} triangles, render "
        "scale "
        "{:.2f}{}\n",
        frame, info.renderer, first_frame_ms, frame_s * 1000.0, list.triangles, render_scale.scale(),
        render_scale.automatic() ? " (auto)" : "");
}

// [Headless fallback] ---------------------------------------------------------------------------------------

void runHeadlessFallback(AppContext& app, const ViewOptions& o, ResolvedScene scene) {
  int w = app.settings.window.width, h = app.settings.window.height;
  if (!o.size.empty()) std::tie(w, h) = parseSize(o.size, "--window");
  auto ctx = gl::HeadlessContext::create();
  if (!ctx) throw InternalError(ctx.error().message);
  ViewerTerrain streamed = viewerTerrain(app, o, scene, viewerMethod(app, o.method), w, h);
  const PreparedTerrain& terrain = streamed.terrain;
  sunAtTerrainSite(app, o.scene, terrain, scene);
  auto renderer = viewerRenderer(app, scene, streamed);
  gl::FrameSettings fs;
  fs.camera = streamed.start;
  fs.width_px = w;
  fs.height_px = h;
  applyScene(scene, *terrain.field, fs);
  fs.splatCache = scene.splatCacheFor(false);  // one frame, as render: auto is off, --splat-cache on honoured
  if (streamed.infinite) streamed.infinite->adjustFrame(scene, fs);
  DrawList list;
  terrain.method->select(View::fromCamera(fs.camera, w, h), terrain.error_px, list);
  if (streamed.infinite) {
    Camera world_camera = fs.camera;
    world_camera.position_m +=
        glm::dvec3(streamed.infinite->origin_m().x, 0.0, streamed.infinite->origin_m().y);
    streamed.infinite->prepareFrame(world_camera, w, h);
  }
  gl::RenderTarget target(w, h);
  target.bind();
  renderer->render(fs, list, true);
  const std::string path = "krajina.png";
  writePngRgb(path, w, h, target.readRgb());
  fmt::print(
      "No display (DISPLAY and WAYLAND_DISPLAY are unset): rendered the "
      "default view headless ({}, τ = {} px, {} triangles) to {}\n",
      terrain.method->name(), terrain.error_px, list.triangles, std::filesystem::absolute(path).string());
}

}  // namespace

// [Registration] --------------------------------------------------------------------------------------------

void registerView(CLI::App& root, AppContext& app) {
  auto opt = std::make_shared<ViewOptions>();
  CLI::App* cmd = root.add_subcommand("view", "Open the interactive viewer (the default command)");
  addTerrainOptions(*cmd, opt->terrain);
  addCameraOptions(*cmd, opt->camera);
  addMethodOptions(*cmd, opt->method);
  addSceneOptions(*cmd, opt->scene);
  addInfiniteOptions(*cmd, opt->infinite);
  cmd->add_option("--window", opt->size, "Window size WxH (default: settings, 1280x720)");
  cmd->add_option("--render-scale", opt->render_scale,
                  "The frame's size relative to the window's, upscaled: auto (the largest holding 15 fps) or "
                  "0.25..1")
      ->check(CLI::IsMember({std::string("auto")}) | finiteRange(RenderScale::kMin, RenderScale::kMax))
      ->default_val(opt->render_scale);
  cmd->add_option("--frames", opt->frames, "Render this many frames, then exit (for tests)")
      ->check(CLI::Range(0, 100000000));
  cmd->add_option("--screenshot-dir", opt->screenshot_dir, "Where F12 saves screenshots")->default_val(".");
  cmd->add_flag("--keys", opt->print_keys,
                "Print the viewer's controls as a Markdown table (README's "
                "\"Viewer controls\") and exit");
  cmd->callback([&app, opt] {
    if (opt->print_keys) return void(fmt::print("{}", viewerControlsMarkdown()));
    runView(app, *opt);
  });
}

}  // namespace krajina::app
