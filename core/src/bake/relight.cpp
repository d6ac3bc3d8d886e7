// The relighter's worker and buffer hand-off (relight.h). One mutex guards the request slot and the buffer
// roles; the maps themselves are written by the worker outside the lock and read by the render thread after
// poll() took the lock, so the mutex orders every write of a map before its reads.
#include "krajina/core/relight.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <utility>

namespace krajina {
namespace {

// Sample (i, j) of `field` at (j, i): rows become columns. Blocked so both sides stay in cache.
Heightfield transposedCopy(const Heightfield& field) {
  const int w = field.width(), h = field.height();
  std::vector<float> out(field.sampleCount());
  const std::span<const float> in = field.heights();
  constexpr int kBlock = 64;
  for (int j0 = 0; j0 < h; j0 += kBlock)
    for (int i0 = 0; i0 < w; i0 += kBlock)
      for (int j = j0; j < std::min(j0 + kBlock, h); ++j)
        for (int i = i0; i < std::min(i0 + kBlock, w); ++i)
          out[std::size_t(i) * std::size_t(h) + std::size_t(j)] =
              in[std::size_t(j) * std::size_t(w) + std::size_t(i)];
  Heightfield t(h, w, field.spacing(), std::move(out));
  t.updateRange();
  return t;
}

}  // namespace

SunRelighter::SunRelighter(const Heightfield& field, const SunShadowParams& params)
    : field_(field), params_(params) {
  assert(!field.empty());
  for (std::vector<float>& b : buffers_) b.resize(field.sampleCount());
  worker_ = std::thread([this] { run(); });
}

SunRelighter::~SunRelighter() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
    pending_.reset();
  }
  wake_.notify_one();
  worker_.join();
}

void SunRelighter::request(double azimuth_deg, double elevation_deg) {
  {
    const std::lock_guard lock(mutex_);
    pending_ = Request{azimuth_deg, elevation_deg, ++requests_};
  }
  wake_.notify_one();
}

bool SunRelighter::poll(RelitSunVisibility& out) {
  const std::lock_guard lock(mutex_);
  if (ready_ == kNone) return false;
  // The previous front buffer goes back to the free ones; the worker never waits for it (a third buffer).
  front_ = std::exchange(ready_, kNone);
  out.sunVisibility = buffers_[front_];
  out.sunAzimuth_deg = readyRequest_.azimuth_deg;
  out.sunElevation_deg = readyRequest_.elevation_deg;
  out.request = readyRequest_.id;
  out.transposed = transposed_[front_];
  return true;
}

Status SunRelighter::waitIdle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return !busy_ && !pending_; });
  return status_;
}

bool SunRelighter::busy() const {
  const std::lock_guard lock(mutex_);
  return busy_ || pending_.has_value();
}

Status SunRelighter::status() const {
  const std::lock_guard lock(mutex_);
  return status_;
}

void SunRelighter::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
    if (stop_) return;
    const Request r = *pending_;
    pending_.reset();
    busy_ = true;
    // With three buffers one is always free: at most one is the front and one published.
    int back_index = 0;
    while (back_index == front_ || back_index == ready_) ++back_index;
    assert(back_index < kBuffers);
    const std::span<float> back = buffers_[back_index];
    lock.unlock();

    SunShadowParams p = params_;
    p.sunAzimuth_deg = r.azimuth_deg;
    p.sunElevation_deg = r.elevation_deg;
    // An x-dominant sun sweeps the transposed terrain with the mirrored azimuth (relight.h); a non-finite
    // azimuth goes to computeSunShadows as it is, for its error.
    const double a = r.azimuth_deg * std::numbers::pi / 180.0;
    const bool transpose = std::isfinite(a) && std::abs(std::sin(a)) > std::abs(std::cos(a)) + 1e-12;
    if (transpose && transposed_field_.empty()) transposed_field_ = transposedCopy(field_);
    if (transpose) p.sunAzimuth_deg = 270.0 - r.azimuth_deg;
    Status st = computeSunShadows(transpose ? transposed_field_ : field_, p, {{}, back});

    lock.lock();
    if (st.ok()) {
      transposed_[back_index] = transpose;
      ready_ = back_index;  // a published map never polled is dropped: its buffer is free again
      readyRequest_ = r;
    }
    status_ = std::move(st);
    busy_ = false;
    idle_.notify_all();
  }
}

}  // namespace krajina
