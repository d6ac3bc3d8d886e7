// `krajina view`: the interactive viewer (SDL2 window, OpenGL 4.5 core, Dear ImGui panel). The only file that
// touches SDL2 and ImGui. Without a display (no DISPLAY or WAYLAND_DISPLAY) it renders the default view
// headless to krajina.png instead and says so.
//
// Controls: hold the right mouse button to look, WASD move, Q/E down/up, Shift fast, Ctrl slow, wheel sets
// the speed, G toggles walk mode (camera kept at eye height on the terrain), R resets the view, F1 the panel,
// F2 wireframe, F12 saves a screenshot, Esc quits.
#include <SDL.h>
#include <backends/imgui_impl_opengl3.h>
#include <backends/imgui_impl_sdl.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <span>
#include <type_traits>

#include <epoxy/gl.h>
#include <fmt/format.h>

#include "krajina/core/scene.h"
#include "krajina/core/sun.h"
#include "krajina/core/views.h"
#include "krajina/gl/context.h"
#include "krajina/gl/render_target.h"
#include "krajina/gl/renderer.h"
#include "render_common.h"
#include "sky_options.h"

namespace krajina::app {
namespace {

struct ViewOptions {
  TerrainOptions terrain;
  CameraOptions camera;
  MethodOptions method;
  SkyOptions sky;
  LightingOptions lighting;
  std::string size;
  int frames = 0;  // 0: until closed
  std::string screenshot_dir = ".";
};

bool haveDisplay() {
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (w && *w);
}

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
  SDL_Window* sdl() const { return window_; }
  std::pair<int, int> drawableSize() const {
    int w = 0, h = 0;
    SDL_GL_GetDrawableSize(window_, &w, &h);
    return {std::max(w, 1), std::max(h, 1)};
  }

 private:
  SDL_Window* window_ = nullptr;
  SDL_GLContext context_ = nullptr;
};

struct FlyState {
  bool walk = false;
  bool looking = false;
  double speed_mps = 50.0;
  bool wireframe = false;
  bool panel = true;
  bool freeze_lod = false;  // keep the last selection while flying around it
  bool color_by_level = false;
  bool ambient_occlusion = true;
  int shadows = 0;  // gl::TerrainShadows, the panel's combo index
  float sun_azimuth_deg = 135, sun_elevation_deg = 35;
};

// The day cycle: which sun, and where and when for the real one. Time of day comes from the scene time.
struct DayCycle {
  enum Model { kManual, kThesis, kReal };
  int model = kManual;
  int year = 2026, month = 6, day = 21;
  float latitude_deg = 49.2f, longitude_deg = 16.6f, utc_offset_h = 2.0f;  // Brno, summer time
  float speed = 60.0f;                                                     // scene seconds per second
};

// The sun for this frame; updates the manual sliders so switching back keeps the position.
SunState daySun(const DayCycle& dc, double hours, FlyState& fly) {
  SunState sun = sunStateFromAngles(fly.sun_azimuth_deg, fly.sun_elevation_deg);
  if (dc.model == DayCycle::kThesis) {
    sun = thesisSun(hours * 3600.0);
  } else if (dc.model == DayCycle::kReal) {
    SpaInput in;
    in.time.year = dc.year, in.time.month = dc.month, in.time.day = dc.day;
    const double s = std::clamp(hours, 0.0, 24.0 - 1e-6) * 3600.0;
    in.time.hour = int(s / 3600.0), in.time.minute = int(std::fmod(s, 3600.0) / 60.0);
    in.time.second = std::fmod(s, 60.0);
    in.time.utc_offset_h = dc.utc_offset_h;
    in.latitude_deg = dc.latitude_deg, in.longitude_deg = dc.longitude_deg;
    if (validateDateTime(in.time)) {
      if (auto pos = spaSunPosition(in)) sun = sunStateFromSpa(*pos);
    }
  }
  if (dc.model != DayCycle::kManual) {
    fly.sun_azimuth_deg = float(sun.azimuth_deg);
    fly.sun_elevation_deg = float(sun.elevation_deg);
  }
  return sun;
}

// Moves the camera by the held keys over dt seconds; in walk mode keeps it at eye height on the ground.
void moveCamera(Camera& cam, const FlyState& fly, const Heightfield& field, double eye_height_m, double dt) {
  const Uint8* keys = SDL_GetKeyboardState(nullptr);
  const SDL_Keymod mod = SDL_GetModState();
  double speed = fly.speed_mps * ((mod & KMOD_SHIFT) ? 5.0 : 1.0) * ((mod & KMOD_CTRL) ? 0.2 : 1.0);
  glm::dvec3 fwd = cam.forward(), right = cam.right();
  if (fly.walk) fwd = glm::normalize(glm::dvec3(fwd.x, 0.0, fwd.z));
  glm::dvec3 move(0.0);
  if (keys[SDL_SCANCODE_W]) move += fwd;
  if (keys[SDL_SCANCODE_S]) move -= fwd;
  if (keys[SDL_SCANCODE_D]) move += right;
  if (keys[SDL_SCANCODE_A]) move -= right;
  if (!fly.walk && keys[SDL_SCANCODE_E]) move.y += 1.0;
  if (!fly.walk && keys[SDL_SCANCODE_Q]) move.y -= 1.0;
  if (glm::length(move) > 0) cam.position_m += glm::normalize(move) * speed * dt;
  const double ground = field.sampleBilinear(float(cam.position_m.x), float(cam.position_m.z));
  if (fly.walk)
    cam.position_m.y = ground + eye_height_m;
  else
    cam.position_m.y = std::max(cam.position_m.y, ground + 0.5);  // never fly into the ground
}

void runHeadlessFallback(AppContext& app, const ViewOptions& o);

// The viewer's sky panel: model (with the thesis's colouring variants), tier, sun, fog and exposure.
void skyPanel(gl::SkySettings& sky, float& fog_density, SkyTier resolved_tier) {
  ImGui::Separator();
  const auto combo = [](const char* label, auto& value, std::span<const std::string_view> names) {
    int index = int(value);
    if (ImGui::BeginCombo(label, std::string(names[std::size_t(index)]).c_str())) {
      for (int k = 0; k < int(names.size()); ++k)
        if (ImGui::Selectable(std::string(names[std::size_t(k)]).c_str(), k == index))
          value = std::remove_reference_t<decltype(value)>(k);
      ImGui::EndCombo();
    }
  };
  combo("sky", sky.model, skyModelNames());
  combo("sky tier", sky.tier, skyTierNames());
  if (sky.tier == SkyTier::Auto) {
    ImGui::SameLine();
    ImGui::Text("(%s)", std::string(skyTierName(resolved_tier)).c_str());
  }
  if (isThesisSky(sky.model)) {
    bool add = sky.thesis.sun_term == ThesisSunTerm::Add;
    if (ImGui::Checkbox("eq. 15: sun term added", &add))
      sky.thesis.sun_term = add ? ThesisSunTerm::Add : ThesisSunTerm::Multiply;
    ImGui::ColorEdit3("AttColor", &sky.thesis.att_color.x);
  }
  if (sky.model == SkyModel::Physical) ImGui::Checkbox("aerial perspective", &sky.aerialPerspective);
  combo("sun shape", sky.sunShape, sunShapeNames());
  float size = float(sky.sunSize_deg), exposure = float(sky.exposure);
  if (ImGui::SliderFloat("sun size", &size, 0.1f, 10.0f, "%.3f deg", ImGuiSliderFlags_Logarithmic))
    sky.sunSize_deg = size;
  ImGui::SliderFloat("fog density", &fog_density, 0.0f, 1e-3f, "%.2e /m", ImGuiSliderFlags_Logarithmic);
  if (ImGui::SliderFloat("exposure", &exposure, 0.05f, 20.0f, "%.2f", ImGuiSliderFlags_Logarithmic))
    sky.exposure = exposure;
}

void runView(AppContext& app, const ViewOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  app.loadSettings();
  if (!haveDisplay()) {
    runHeadlessFallback(app, o);
    return;
  }
  int w = app.settings.window.width, h = app.settings.window.height;
  if (!o.size.empty()) std::tie(w, h) = parseSize(o.size, "--window");
  PreparedTerrain terrain = prepareTerrain(app, o.terrain, o.method);
  Window window(w, h, app.settings.window.vsync && o.frames == 0, app.settings.window.fullscreen);
  gl::DebugMessenger debug;
  debug.install();
  const gl::ContextInfo info = gl::queryContextInfo();
  auto renderer_or =
      gl::Renderer::create(*terrain.field, *terrain.method, rendererOptions(app, !o.lighting.no_ao));
  if (!renderer_or) throw InternalError(renderer_or.error().message);
  auto renderer = std::move(*renderer_or);
  const std::vector<std::string> method_names = lodMethodNames();
  int method_index =
      int(std::find(method_names.begin(), method_names.end(), terrain.method->name()) - method_names.begin());
  std::string method_status;
  // Switches the LOD method live: builds it, then a renderer for its mesh; keeps the old one on failure.
  auto switch_method = [&](int index) {
    auto made = makeLodMethod(method_names[std::size_t(index)]);
    if (!made) return void(method_status = made.error().message);
    if (auto st = (*made)->build(*terrain.field, terrain.config); !st)
      return void(method_status = st.error().message);
    auto r = gl::Renderer::create(*terrain.field, **made, rendererOptions(app, !o.lighting.no_ao));
    if (!r) return void(method_status = r.error().message);
    terrain.method = std::move(*made);
    renderer = std::move(*r);
    method_index = index;
    method_status = fmt::format("built in {:.1f} ms", terrain.method->stats().buildMs);
  };

  const Camera start = resolveCamera(app, o.camera, *terrain.field);
  Camera cam = start;
  FlyState fly;
  fly.shadows = int(terrainShadows(o.lighting));
  fly.ambient_occlusion = !o.lighting.no_ao;
  fly.speed_mps = std::max(app.settings.camera.speed_mps, 0.02 * terrain.field->extentX() / 10.0);
  const glm::vec3 sun0 = resolveSunDirection(app, o.camera);
  const SunAngles angles0 = anglesFromDirection(sun0);
  fly.sun_azimuth_deg = float(angles0.azimuth_deg);
  fly.sun_elevation_deg = float(angles0.elevation_deg);
  Scene scene("default", SceneTime(app.settings.time.start_hour, app.settings.time.speed));
  DayCycle day_cycle;
  day_cycle.speed = float(app.settings.time.speed);
  gl::SkySettings sky = resolveSky(app, o.sky);
  float fog_density = float(app.settings.fog.density);

  std::unique_ptr<gl::RenderTarget> target;
  DrawList list;
  std::array<float, 240> frame_times{};
  int frame = 0, screenshot_index = 0;
  bool running = true;
  auto last = std::chrono::steady_clock::now();
  double last_frame_s = 0.0, first_frame_ms = 0.0;
  while (running && (o.frames == 0 || frame < o.frames)) {
    bool screenshot = false;
    SDL_Event e;
    while (SDL_PollEvent(&e)) {
      ImGui_ImplSDL2_ProcessEvent(&e);
      const bool ui_mouse = ImGui::GetIO().WantCaptureMouse;
      if (e.type == SDL_QUIT) running = false;
      if (e.type == SDL_KEYDOWN && !ImGui::GetIO().WantCaptureKeyboard) {
        switch (e.key.keysym.sym) {
          case SDLK_ESCAPE:
            running = false;
            break;
          case SDLK_r:
            cam = start;
            break;
          case SDLK_g:
            fly.walk = !fly.walk;
            break;
          case SDLK_F1:
            fly.panel = !fly.panel;
            break;
          case SDLK_F2:
            fly.wireframe = !fly.wireframe;
            break;
          case SDLK_F12:
            screenshot = true;
            break;
          default:
            break;
        }
      }
      if (e.type == SDL_MOUSEBUTTONDOWN && e.button.button == SDL_BUTTON_RIGHT && !ui_mouse) {
        fly.looking = true;
        SDL_SetRelativeMouseMode(SDL_TRUE);
      }
      if (e.type == SDL_MOUSEBUTTONUP && e.button.button == SDL_BUTTON_RIGHT) {
        fly.looking = false;
        SDL_SetRelativeMouseMode(SDL_FALSE);
      }
      if (e.type == SDL_MOUSEMOTION && fly.looking) cam.turn(e.motion.xrel * 0.15, -e.motion.yrel * 0.15);
      if (e.type == SDL_MOUSEWHEEL && !ui_mouse)
        fly.speed_mps = std::clamp(fly.speed_mps * std::pow(1.25, e.wheel.y), 0.5, 20000.0);
    }
    const auto now = std::chrono::steady_clock::now();
    last_frame_s = std::chrono::duration<double>(now - last).count();
    last = now;
    scene.update(last_frame_s);
    moveCamera(cam, fly, *terrain.field, app.settings.camera.eye_height_m, std::min(last_frame_s, 0.25));

    const auto [dw, dh] = window.drawableSize();
    if (!target || target->width() != dw || target->height() != dh)
      target = std::make_unique<gl::RenderTarget>(dw, dh);
    gl::FrameSettings fs;
    fs.camera = cam;
    fs.width_px = dw;
    fs.height_px = dh;
    const SunState sun = daySun(day_cycle, scene.time().timeOfDayHours(), fly);
    fs.sunDirection = sun.direction;
    if (day_cycle.model == DayCycle::kThesis) fs.sunColor = sun.color;
    fs.fogDensity_per_m = fog_density;
    fs.sky = sky;
    fs.wireframe = fly.wireframe;
    fs.colorByLevel = fly.color_by_level;
    fs.terrainShadows = gl::TerrainShadows(fly.shadows);
    fs.waitForShadows = false;  // relight off the render thread: a moving sun never stalls a frame
    fs.ambientOcclusion = fly.ambient_occlusion;
    const auto t_select = std::chrono::steady_clock::now();
    if (!fly.freeze_lod) terrain.method->select(View::fromCamera(cam, dw, dh), terrain.error_px, list);
    const double select_ms = msSince(t_select);
    target->bind();
    const gl::GpuTimings gpu = renderer->render(fs, list);
    glBlitNamedFramebuffer(target->framebuffer(), 0, 0, 0, dw, dh, 0, 0, dw, dh, GL_COLOR_BUFFER_BIT,
                           GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, dw, dh);
    if (screenshot) {
      const std::string path =
          (std::filesystem::path(o.screenshot_dir) / fmt::format("krajina-{:03}.png", screenshot_index++))
              .string();
      writePngRgb(path, dw, dh, target->readRgb());
      fmt::print("screenshot: {}\n", path);
    }

    frame_times[std::size_t(frame) % frame_times.size()] = float(last_frame_s * 1000.0);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplSDL2_NewFrame();
    ImGui::NewFrame();
    if (fly.panel) {
      ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
      ImGui::Begin("krajina", &fly.panel, ImGuiWindowFlags_AlwaysAutoResize);
      ImGui::Text("%.1f fps  (%.2f ms)", last_frame_s > 0 ? 1.0 / last_frame_s : 0.0, last_frame_s * 1000.0);
      ImGui::PlotLines("frame ms", frame_times.data(), int(frame_times.size()),
                       frame % int(frame_times.size()), nullptr, 0.0f, 100.0f, ImVec2(240, 60));
      ImGui::Text("%s", info.renderer.c_str());
      ImGui::Text("method %s: %llu triangles", std::string(terrain.method->name()).c_str(),
                  static_cast<unsigned long long>(list.triangles));
      ImGui::Text("LOD select %.3f ms, GPU terrain %.2f ms, sky %.2f ms", select_ms, gpu.terrain_ms,
                  gpu.sky_ms);
      ImGui::Text("camera %.1f, %.1f, %.1f m", cam.position_m.x, cam.position_m.y, cam.position_m.z);
      ImGui::Text("yaw %.1f  pitch %.1f  speed %.1f m/s", cam.yaw_deg, cam.pitch_deg, fly.speed_mps);
      ImGui::Text("scene time %05.2f h (x%.0f)", scene.time().timeOfDayHours(), scene.time().speed());
      ImGui::Checkbox("walk (G)", &fly.walk);
      ImGui::SameLine();
      ImGui::Checkbox("wireframe (F2)", &fly.wireframe);
      if (ImGui::BeginCombo("LOD method", method_names[std::size_t(method_index)].c_str())) {
        for (int k = 0; k < int(method_names.size()); ++k)
          if (ImGui::Selectable(method_names[std::size_t(k)].c_str(), k == method_index) && k != method_index)
            switch_method(k);
        ImGui::EndCombo();
      }
      if (!method_status.empty()) ImGui::TextWrapped("%s", method_status.c_str());
      ImGui::SliderFloat("error (px)", &terrain.error_px, 0.25f, 16.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
      ImGui::Checkbox("colour by level (F3)", &fly.color_by_level);
      ImGui::SameLine();
      ImGui::Checkbox("freeze LOD (F4)", &fly.freeze_lod);
      ImGui::Separator();
      ImGui::Combo("shadows", &fly.shadows, "exact (CPU sweep)\0shadow map (GPU)\0off\0");
      ImGui::Checkbox("ambient occlusion", &fly.ambient_occlusion);
      ImGui::Combo("sun", &day_cycle.model, "manual\0thesis circle (12 colours)\0real sun (NREL SPA)\0");
      if (day_cycle.model == DayCycle::kManual) {
        ImGui::SliderFloat("sun azimuth", &fly.sun_azimuth_deg, 0.0f, 360.0f, "%.1f deg");
        ImGui::SliderFloat("sun elevation", &fly.sun_elevation_deg, -20.0f, 90.0f, "%.1f deg");
      } else {
        float hours = float(scene.time().timeOfDayHours());
        if (ImGui::SliderFloat("time of day", &hours, 0.0f, 23.99f, "%.2f h"))
          scene.time() = SceneTime(hours, scene.time().speed());
        if (ImGui::SliderFloat("speed", &day_cycle.speed, 0.0f, 10000.0f, "x%.0f",
                               ImGuiSliderFlags_Logarithmic))
          scene.time().setSpeed(day_cycle.speed);
        ImGui::Text("sun azimuth %.1f, elevation %.1f deg", fly.sun_azimuth_deg, fly.sun_elevation_deg);
      }
      if (day_cycle.model == DayCycle::kReal) {
        ImGui::InputInt("year", &day_cycle.year);
        ImGui::SliderInt("month", &day_cycle.month, 1, 12);
        ImGui::SliderInt("day", &day_cycle.day, 1, 31);
        ImGui::SliderFloat("latitude", &day_cycle.latitude_deg, -90.0f, 90.0f, "%.3f deg");
        ImGui::SliderFloat("longitude", &day_cycle.longitude_deg, -180.0f, 180.0f, "%.3f deg");
        ImGui::SliderFloat("UTC offset", &day_cycle.utc_offset_h, -12.0f, 14.0f, "%.1f h");
      }
      skyPanel(sky, fog_density, renderer->sky().tier());
      ImGui::End();
    }
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    SDL_GL_SwapWindow(window.sdl());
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
    fmt::print("viewer: {} frames on {}, first frame after {:.0f} ms, last frame {:.1f} ms, {} triangles\n",
               frame, info.renderer, first_frame_ms, last_frame_s * 1000.0, list.triangles);
}

void runHeadlessFallback(AppContext& app, const ViewOptions& o) {
  int w = app.settings.window.width, h = app.settings.window.height;
  if (!o.size.empty()) std::tie(w, h) = parseSize(o.size, "--window");
  auto ctx = gl::HeadlessContext::create();
  if (!ctx) throw InternalError(ctx.error().message);
  PreparedTerrain terrain = prepareTerrain(app, o.terrain, o.method);
  auto renderer =
      gl::Renderer::create(*terrain.field, *terrain.method, rendererOptions(app, !o.lighting.no_ao));
  if (!renderer) throw InternalError(renderer.error().message);
  gl::FrameSettings fs;
  fs.camera = resolveCamera(app, o.camera, *terrain.field);
  fs.width_px = w;
  fs.height_px = h;
  fs.sunDirection = resolveSunDirection(app, o.camera);
  fs.fogDensity_per_m = app.settings.fog.density;
  fs.sky = resolveSky(app, o.sky);
  applyLighting(o.lighting, fs);
  DrawList list;
  terrain.method->select(View::fromCamera(fs.camera, w, h), terrain.error_px, list);
  gl::RenderTarget target(w, h);
  target.bind();
  (*renderer)->render(fs, list, true);
  const std::string path = "krajina.png";
  writePngRgb(path, w, h, target.readRgb());
  fmt::print("No display (DISPLAY and WAYLAND_DISPLAY are unset): rendered the default view headless to {}\n",
             std::filesystem::absolute(path).string());
}

}  // namespace

void registerView(CLI::App& root, AppContext& app) {
  auto opt = std::make_shared<ViewOptions>();
  CLI::App* cmd = root.add_subcommand("view", "Open the interactive viewer (the default command)");
  addTerrainOptions(*cmd, opt->terrain);
  addCameraOptions(*cmd, opt->camera);
  addMethodOptions(*cmd, opt->method);
  addSkyOptions(*cmd, opt->sky);
  addLightingOptions(*cmd, opt->lighting);
  cmd->add_option("--window", opt->size, "Window size WxH (default: settings, 1280x720)");
  cmd->add_option("--frames", opt->frames, "Render this many frames, then exit (for tests)")
      ->check(CLI::Range(0, 100000000));
  cmd->add_option("--screenshot-dir", opt->screenshot_dir, "Where F12 saves screenshots")->default_val(".");
  cmd->callback([&app, opt] { runView(app, *opt); });
}

}  // namespace krajina::app
