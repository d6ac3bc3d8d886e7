// The viewer's render scale: the HDR frame's size relative to the window's (gl::FrameSettings::renderScale),
// fixed or automatic. Automatic: the largest scale in [0.25, 1] whose frames hold 15 fps. Once per window of
// frames it takes the window's median (one slow frame — a shader compile, a method switch — does not move it)
// and models the frame as t = a + b·s²: a fixed part (vertices, the CPU) and one per pixel. From the last two
// decisions at different scales it fits a and b and moves to the scale that meets the target; where even the
// smallest scale cannot (a above the target: a vertex-bound frame), to where the pixels cost a third of the
// fixed part, rather than blurring the frame for nothing. Before two points exist it assumes t ∝ s². It grows
// by at most 25 % per decision and only when well under the target, so it settles instead of oscillating; on
// a GPU the frames are fast and it stays at 1. Plain data: krajina_viewer_tests runs it.
#pragma once

#include <array>
#include <cstddef>
#include <optional>

namespace krajina::app {

class RenderScale {
 public:
  static constexpr double kMin = 0.25, kMax = 1.0;
  static constexpr double kTargetMs = 1000.0 / 15.0;
  static constexpr std::size_t kWindow = 8;  // frames per decision

  // fixed: that scale (clamped to [kMin, kMax]); nullopt: automatic, starting at kMax.
  explicit RenderScale(std::optional<double> fixed = std::nullopt);

  // After each frame, its time; returns the scale for the next frame.
  double update(double frame_ms);
  double scale() const { return scale_; }
  bool automatic() const { return automatic_; }
  void setAutomatic();
  void setFixed(double scale);

 private:
  double scale_ = kMax;
  bool automatic_ = true;
  std::array<double, kWindow> window_{};
  std::size_t count_ = 0;
  double last_scale_ = 0.0, last_ms_ = 0.0;  // the previous decision's scale and median (0: none)
  double fit_a_ = 0.0, fit_b_ = 0.0;         // the model t = a + b·s², ms
  bool fitted_ = false;
};

}  // namespace krajina::app
