// The viewer's behaviour on plain data: one frame's input (keys, mouse) in, the viewer's state (camera,
// modes, requests) out. No SDL, ImGui or GL: viewer_sdl_input.cpp turns SDL's events into a ViewerInput,
// cmd_view.cpp turns the state into gl::FrameSettings, and krajina_viewer_tests drives it on the CPU.
//
// Keys act only through the key table (viewer_keys.h). In the frame loop (core/scene.h) the controller is
// the camera object's logic part.
#pragma once

#include <bitset>
#include <cstdint>
#include <string>

#include "krajina/core/camera.h"
#include "krajina/core/heightfield.h"
#include "krajina/core/materials.h"
#include "krajina/core/sun.h"
#include "krajina/core/sun_source.h"
#include "viewer_keys.h"

namespace krajina::app {

// One frame's input. Edges (pressed, released) are this frame's events; held is the state after them.
struct ViewerInput {
  std::bitset<kKeyCount> pressed;   // went down this frame (key repeat does not count)
  std::bitset<kKeyCount> released;  // went up this frame
  std::bitset<kKeyCount> held;      // down now; Shift and Ctrl here are the modifier state
  double look_dx_px = 0.0;          // mouse motion this frame, right and down positive
  double look_dy_px = 0.0;
  double wheel_notches = 0.0;  // away from the user positive
  bool close_window = false;   // the window's close button (or the system's quit)

  bool wasPressed(Key k) const { return pressed.test(std::size_t(k)); }
  bool wasReleased(Key k) const { return released.test(std::size_t(k)); }
  bool isHeld(Key k) const { return held.test(std::size_t(k)); }
  // A press this frame: an edge, and the key down.
  void press(Key k) {
    pressed.set(std::size_t(k));
    held.set(std::size_t(k));
  }
  void release(Key k) {
    released.set(std::size_t(k));
    held.reset(std::size_t(k));
  }
  void hold(Key k) { held.set(std::size_t(k)); }
};

// The terrain's shadows, in gl::TerrainShadows's order (cmd_view.cpp checks it at compile time).
enum class ViewerShadows : std::uint8_t { Exact, Map, Off };

struct ViewerState {
  Camera camera;
  double speed_mps = 50.0;  // flying speed before Shift / Ctrl
  bool walk = false;        // eye height above the ground, moving horizontally
  bool looking = false;     // right button held: the mouse turns the camera (the window captures it)
  bool wireframe = false;
  bool panel = true;
  bool freeze_lod = false;  // keep the last selection while flying around it
  bool color_by_level = false;
  ViewerShadows shadows = ViewerShadows::Exact;
  bool ambient_occlusion = true;
  MaterialMode materials = MaterialMode::Splat;  // the terrain's colouring (the panel's combo)
  bool light_map = false;                        // lit by the baked light map instead of per pixel
  bool splat_cache = true;                       // splat read from the splat cache (gl/splat_cache.h)
  // The day cycle's sun: manual angles, or the thesis circle / SPA at the scene's time of day (the scene
  // clock runs the day; the panel sets its speed).
  SunSource sun;
  bool quit_requested = false;        // stays set
  bool screenshot_requested = false;  // this frame only
};

struct ViewerConfig {
  Camera home;                // where R returns
  double eye_height_m = 1.8;  // walk mode: above the ground
};

class ViewerController {
 public:
  static constexpr double kLookDegPerPx = 0.15;
  static constexpr double kWheelFactor = 1.25;  // speed × this per notch
  static constexpr double kMinSpeed_mps = 0.5;
  static constexpr double kMaxSpeed_mps = 20000.0;
  static constexpr double kFastFactor = 5.0;      // Shift
  static constexpr double kSlowFactor = 0.2;      // Ctrl
  static constexpr double kMinClearance_m = 0.5;  // flying never goes below the ground + this
  // A longer frame (a stall, a breakpoint) moves the camera as far as this would: no jump across the map.
  static constexpr double kMaxStep_s = 0.25;

  // Precondition: field outlives the controller. The state's camera starts where `initial` puts it.
  ViewerController(const Heightfield& field, ViewerConfig config, ViewerState initial);

  // One frame: the table's edge keys (in table order), mouse look, wheel, then movement over dt_s seconds
  // (clamped to kMaxStep_s) and the ground. Clears screenshot_requested first. Precondition: dt_s >= 0.
  void update(const ViewerInput& input, double dt_s);

  const ViewerState& state() const { return state_; }
  ViewerState& state() { return state_; }  // the panel edits modes in place
  const ViewerConfig& config() const { return config_; }

  // The terrain's height under the camera, in metres.
  double groundHeight_m() const;

  // Streamed terrain (--infinite): the terrain is now `field`, whose origin lies `shift_m` (x, z) east and
  // south of the old one's; the camera and the home view move by −shift_m, so they stay where they were in
  // the world. Precondition: field outlives the controller.
  void rebase(const Heightfield& field, glm::dvec2 shift_m);

 private:
  const Heightfield* field_;
  ViewerConfig config_;
  ViewerState state_;
};

// The day cycle's sun at `time_of_day_h` hours. Manual: the source's angles. Thesis and SPA: the source
// evaluated at that time of day (atTimeOfDay); the source's manual angles then follow it, so that switching
// back to manual keeps the sun where it was. A source that does not evaluate (the panel's 31 February)
// gives the manual angles and, if `error` is given, the reason there (else it is cleared).
SunState dayCycleSun(SunSource& source, double time_of_day_h, std::string* error = nullptr);

}  // namespace krajina::app
