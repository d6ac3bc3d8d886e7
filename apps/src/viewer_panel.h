// The viewer's ImGui panel (F1): statistics, the LOD method, modes, the day cycle's sun and the sky. It edits
// the controller's state and the sky in place; what must wait for the frame to end (a new LOD method, a new
// scene time) comes back as requests.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "krajina/core/sky.h"
#include "krajina/gl/renderer.h"
#include "krajina/gl/sky.h"
#include "viewer_controller.h"
#include "viewer_render_scale.h"

namespace krajina::app {

// What the panel shows this frame.
struct ViewerPanelStats {
  double frame_s = 0.0;
  std::string_view gl_renderer;  // GL_RENDERER
  std::uint64_t triangles = 0;
  double select_ms = 0.0;  // the LOD selection, CPU
  gl::GpuTimings gpu;
  double time_of_day_h = 0.0;  // the scene clock
  double time_speed = 1.0;
  SkyTier resolved_tier = SkyTier::Auto;  // what Auto chose
  std::string_view sun_error;             // why the day cycle's sun fell back to the manual angles
};

// What it edits besides the controller's state.
struct ViewerPanelEdits {
  gl::SkySettings& sky;
  float& fog_density_per_m;
  float& error_px;
  RenderScale& render_scale;
};

// What the frame loop applies once the frame is drawn.
struct ViewerPanelRequests {
  std::optional<std::size_t> lod_method;  // index into the method names
  std::optional<double> time_of_day_h;
  std::optional<double> time_speed;
};

class ViewerPanel {
 public:
  ViewerPanel(std::vector<std::string> method_names, std::size_t method_index);

  // Feeds the frame-time graph; once a frame.
  void recordFrame(double frame_s);
  // Builds the panel's ImGui window (between ImGui::NewFrame and ImGui::Render) when state.panel is set; its
  // close button clears it.
  ViewerPanelRequests draw(ViewerState& state, const ViewerPanelEdits& edits, const ViewerPanelStats& stats);
  // After a switch: the method now current and what happened (its build time) ...
  void setMethod(std::size_t index, std::string status);
  // ... or, when it failed, why (the current method stays).
  void setStatus(std::string status) { method_status_ = std::move(status); }

 private:
  std::vector<std::string> method_names_;
  std::size_t method_index_;
  std::string method_status_;
  std::array<float, 240> frame_times_ms_{};
  std::size_t frame_count_ = 0;
};

}  // namespace krajina::app
