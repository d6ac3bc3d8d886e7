#include "viewer_controller.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>

namespace krajina::app {

ViewerController::ViewerController(const Heightfield& field, ViewerConfig config, ViewerState initial)
    : field_(&field), config_(config), state_(std::move(initial)) {}

void ViewerController::rebase(const Heightfield& field, glm::dvec2 shift_m) {
  field_ = &field;
  for (Camera* c : {&state_.camera, &config_.home}) {
    c->position_m.x -= shift_m.x;
    c->position_m.z -= shift_m.y;
  }
}

double ViewerController::groundHeight_m() const {
  return field_->sampleBilinear(float(state_.camera.position_m.x), float(state_.camera.position_m.z));
}

void ViewerController::update(const ViewerInput& in, double dt_s) {
  assert(dt_s >= 0.0);
  ViewerState& s = state_;
  s.screenshot_requested = false;
  if (in.close_window) s.quit_requested = true;
  // The held movement keys, in the camera's axes: turned into world directions after the loop, once the
  // frame's look and reset have set the camera.
  glm::dvec3 intent(0.0);     // x right, y up, z forward
  double speed_factor = 1.0;  // Shift, Ctrl
  for (const ViewerControl& c : kViewerControls) {
    const bool pressed = in.wasPressed(c.key), held = in.isHeld(c.key);
    switch (c.action) {
      case ViewerAction::Look:
        // Press, motion, release in this order: a click and a drag within one frame still turn.
        if (pressed) s.looking = true;
        if (s.looking) s.camera.turn(in.look_dx_px * kLookDegPerPx, -in.look_dy_px * kLookDegPerPx);
        if (in.wasReleased(c.key)) s.looking = false;
        break;
      case ViewerAction::ChangeSpeed:
        if (in.wheel_notches != 0.0)
          s.speed_mps = std::clamp(s.speed_mps * std::pow(kWheelFactor, in.wheel_notches), kMinSpeed_mps,
                                   kMaxSpeed_mps);
        break;
      case ViewerAction::MoveForward:
        if (held) intent.z += 1.0;
        break;
      case ViewerAction::MoveBack:
        if (held) intent.z -= 1.0;
        break;
      case ViewerAction::MoveRight:
        if (held) intent.x += 1.0;
        break;
      case ViewerAction::MoveLeft:
        if (held) intent.x -= 1.0;
        break;
      case ViewerAction::MoveUp:
        if (held) intent.y += 1.0;
        break;
      case ViewerAction::MoveDown:
        if (held) intent.y -= 1.0;
        break;
      case ViewerAction::Faster:
        if (held) speed_factor *= kFastFactor;
        break;
      case ViewerAction::Slower:
        if (held) speed_factor *= kSlowFactor;
        break;
      case ViewerAction::ToggleWalk:
        if (pressed) s.walk = !s.walk;
        break;
      case ViewerAction::ResetView:
        if (pressed) s.camera = config_.home;
        break;
      case ViewerAction::TogglePanel:
        if (pressed) s.panel = !s.panel;
        break;
      case ViewerAction::ToggleWireframe:
        if (pressed) s.wireframe = !s.wireframe;
        break;
      case ViewerAction::ToggleColorByLevel:
        if (pressed) s.color_by_level = !s.color_by_level;
        break;
      case ViewerAction::ToggleFreezeLod:
        if (pressed) s.freeze_lod = !s.freeze_lod;
        break;
      case ViewerAction::Screenshot:
        if (pressed) s.screenshot_requested = true;
        break;
      case ViewerAction::Quit:
        if (pressed) s.quit_requested = true;
        break;
    }
  }
  Camera& cam = s.camera;
  glm::dvec3 fwd = cam.forward();
  if (s.walk) {
    fwd = glm::normalize(glm::dvec3(fwd.x, 0.0, fwd.z));
    intent.y = 0.0;  // walking: Q and E do nothing
  }
  const glm::dvec3 move = fwd * intent.z + cam.right() * intent.x + glm::dvec3(0.0, intent.y, 0.0);
  if (glm::length(move) > 0.0)
    cam.position_m += glm::normalize(move) * s.speed_mps * speed_factor * std::min(dt_s, kMaxStep_s);
  const double ground = groundHeight_m();
  if (s.walk)
    cam.position_m.y = ground + config_.eye_height_m;
  else
    cam.position_m.y = std::max(cam.position_m.y, ground + kMinClearance_m);  // never into the ground
}

SunState dayCycleSun(SunSource& source, double time_of_day_h, std::string* error) {
  if (error) error->clear();
  const SunState manual = sunStateFromAngles(source.azimuth_deg, source.elevation_deg);
  if (source.model == SunModel::Manual) return manual;
  const Result<SunState> sun = evaluateSun(atTimeOfDay(source, time_of_day_h));
  if (!sun) {
    if (error) *error = sun.error().message;
    return manual;
  }
  source.azimuth_deg = sun->azimuth_deg;
  source.elevation_deg = sun->elevation_deg;
  return *sun;
}

}  // namespace krajina::app
