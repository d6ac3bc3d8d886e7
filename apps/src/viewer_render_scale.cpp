#include "viewer_render_scale.h"

#include <algorithm>
#include <cmath>

namespace krajina::app {

RenderScale::RenderScale(std::optional<double> fixed) {
  if (fixed) setFixed(*fixed);
}

void RenderScale::setAutomatic() {
  automatic_ = true;
  count_ = 0;
  last_scale_ = last_ms_ = 0.0;
  fitted_ = false;
}

void RenderScale::setFixed(double scale) {
  automatic_ = false;
  scale_ = std::clamp(scale, kMin, kMax);
}

double RenderScale::update(double frame_ms) {
  if (!automatic_ || !std::isfinite(frame_ms) || frame_ms <= 0.0) return scale_;
  window_[count_++] = frame_ms;
  if (count_ < kWindow) return scale_;
  count_ = 0;
  std::array<double, kWindow> sorted = window_;
  std::nth_element(sorted.begin(), sorted.begin() + kWindow / 2, sorted.end());
  const double median = sorted[kWindow / 2];
  // t = a + b·s², refitted whenever this decision's scale differs from the previous one's; before the first
  // fit, t ∝ s² (a = 0).
  const double ds2 = last_scale_ * last_scale_ - scale_ * scale_;
  if (last_scale_ > 0.0 && std::abs(ds2) > 0.01 && last_ms_ > median) {
    fit_b_ = (last_ms_ - median) / ds2;
    fit_a_ = std::max(0.0, median - fit_b_ * scale_ * scale_);
    fitted_ = true;
  } else if (fitted_) {
    // The same scale, another scene cost: the model keeps its shape and takes this median.
    const double k = median / (fit_a_ + fit_b_ * scale_ * scale_);
    fit_a_ *= k, fit_b_ *= k;
  }
  last_scale_ = scale_, last_ms_ = median;
  const double a = fitted_ ? fit_a_ : 0.0, b = fitted_ ? fit_b_ : median / (scale_ * scale_);
  // The scale that meets the target (a little under it, so it lands below), or, when the fixed part alone
  // misses it, where the pixels cost a third of the fixed part.
  const bool reachable = a < 0.95 * kTargetMs;
  const double ideal =
      std::clamp(reachable ? std::sqrt((0.97 * kTargetMs - a) / b) : std::sqrt(a / (3.0 * b)), kMin, kMax);
  if (ideal < scale_ && (median > kTargetMs || !reachable))
    scale_ = ideal;
  else if (ideal > scale_ * 1.02 && (median < 0.7 * kTargetMs || !reachable))
    scale_ = std::min(ideal, scale_ * 1.25);  // grow slowly
  return scale_;
}

}  // namespace krajina::app
