// The relighter's worker and buffer hand-off (relight.h). One mutex guards the request slot and the buffer
// roles; the maps themselves are written by the worker outside the lock and read by the render thread after
// poll() took the lock, so the mutex orders every write of a map before its reads.
#include "krajina/core/relight.h"

#include <cassert>
#include <utility>

namespace krajina {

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
  return true;
}

Status SunRelighter::waitIdle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return !busy_ && !pending_; });
  return status_;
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
    back_ = 0;
    while (back_ == front_ || back_ == ready_) ++back_;
    assert(back_ < kBuffers);
    const std::span<float> back = buffers_[back_];
    lock.unlock();

    SunShadowParams p = params_;
    p.sunAzimuth_deg = r.azimuth_deg;
    p.sunElevation_deg = r.elevation_deg;
    Status st = computeSunShadows(field_, p, {{}, back});

    lock.lock();
    if (st.ok()) {
      ready_ = back_;  // a published map never polled is dropped: its buffer is free again
      readyRequest_ = r;
    }
    back_ = kNone;
    status_ = std::move(st);
    busy_ = false;
    idle_.notify_all();
  }
}

}  // namespace krajina
