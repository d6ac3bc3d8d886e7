// Relighting off the render thread: soft sun visibility (shadow_height.h) recomputed for each new sun on a
// worker thread, so that a moving sun never stalls a frame on the 4097² sweep (tens of milliseconds).
//
// The render thread calls request() when the sun moves and poll() every frame; both only take a mutex for a
// few index swaps and never wait for a computation. The worker computes into a back buffer and publishes it;
// poll() hands out the newest published map, which stays readable (for an upload) until the next poll().
//
// Latency: requests that arrive while a computation runs replace each other, and the newest is started as
// soon as that computation ends, so however often the sun moves (a 1000× day cycle asks every frame) the
// worker runs back to back and never falls behind. A map is computed for the newest sun at its start: the
// map shown lags the newest request by at most one computation in flight plus its own, and poll() hands it
// out on the first call after it finished. At 4097² on two cores a computation takes tens of milliseconds;
// at 1000× the sun moves 4.2°/s, so the shown sun is a fraction of a degree behind.
//
// East–west suns: the exact sweep runs its lines along the light's dominant axis, and for an x-dominant sun
// (|sin azimuth| > |cos azimuth|) those are columns, whose strided writes make it 2–3× slower than a
// z-dominant one. The terrain does not change, so the relighter keeps a transposed copy of it (made once, on
// the first such sun) and sweeps that with the mirrored azimuth 270° − a, which is z-dominant: every sun
// takes the fast path, and the map comes out transposed (RelitSunVisibility::transposed) — the renderer
// samples it with its coordinates swapped instead of transposing 67 MB back. Diagonal suns (|sin| = |cos|)
// stay untransposed.
//
// Memory: three maps of 4 bytes per texel — the one the render thread holds, the newest finished one and the
// one being computed — 12.6 MB at 1025², 201 MB at 4097² — and, once an east–west sun came, the transposed
// terrain (4 bytes per sample: 4.2 MB, 67 MB). Three so that the worker never waits for the
// render thread to take a map; with two it would idle until the next poll().
//
// Threads: one worker, started by the constructor and joined by the destructor, for the relighter's
// lifetime. Each computation is one computeSunShadows() call, which splits its sweep over `threads` threads
// (SunShadowParams::threads: the worker is one of them, the others are short-lived helpers of that call).
// Leave a core for the render thread: threads = hardware threads − 1 is a good choice.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include "krajina/core/heightfield.h"
#include "krajina/core/result.h"
#include "krajina/core/shadow_height.h"

namespace krajina {

// A finished sun-visibility map: sunVisibility as computeSunShadows() writes it, row-major like the heights.
struct RelitSunVisibility {
  std::span<const float> sunVisibility;  // field.sampleCount() values; valid until the next poll()
  double sunAzimuth_deg = 0.0;           // the sun it was computed for
  double sunElevation_deg = 0.0;
  std::uint64_t request = 0;  // request() calls before and including the one it answers, from 1
  // True: the map is of the transposed terrain, field.width() rows of field.height() values — the value for
  // sample (i, j) is at index i·height + j — for an x-dominant sun (see above).
  bool transposed = false;
};

class SunRelighter {
 public:
  // `field` must not be empty and must outlive the relighter, unchanged. From `params` the relighter takes
  // sunAngularRadius_deg and threads; each request() gives the azimuth and elevation. Starts the worker.
  explicit SunRelighter(const Heightfield& field, const SunShadowParams& params = {});
  // Drops a waiting request, lets a running computation finish (at most one; it cannot be interrupted) and
  // joins the worker.
  ~SunRelighter();
  SunRelighter(const SunRelighter&) = delete;
  SunRelighter& operator=(const SunRelighter&) = delete;

  // Asks for the sun visibility of a new sun; returns at once. Replaces a request that has not started.
  // Parameters are checked by the computation: a bad one (see computeSunShadows) publishes no map and sets
  // status() to its Error.
  void request(double azimuth_deg, double elevation_deg);

  // Never waits for a computation. When a map has been finished since the last poll(), sets `out` to the
  // newest one and returns true; the map stays valid and unchanged until the next poll() or the destructor.
  // Otherwise returns false and leaves `out` alone (the previous map stays valid). Maps finished in between
  // and never polled are skipped. Call from one thread (the render thread).
  bool poll(RelitSunVisibility& out);

  // Blocks until no request is waiting or running (for tests and headless renders); returns status().
  Status waitIdle();

  // The newest finished computation's Status: Ok, or the Error of a request with bad parameters.
  Status status() const;

  // True while a request waits or a computation runs (the worker reads the field); false when idle, so the
  // relighter can be destroyed without touching the field (a streamed terrain retires it off the frame).
  bool busy() const;

 private:
  struct Request {
    double azimuth_deg = 0.0, elevation_deg = 0.0;
    std::uint64_t id = 0;
  };
  static constexpr int kBuffers = 3;
  static constexpr int kNone = -1;

  void run();

  const Heightfield& field_;
  const SunShadowParams params_;
  std::vector<float> buffers_[kBuffers];
  bool transposed_[kBuffers] = {};  // what each buffer holds
  Heightfield transposed_field_;    // the worker's, made on the first x-dominant sun

  mutable std::mutex mutex_;
  std::condition_variable wake_;  // the worker: a request or stop
  std::condition_variable idle_;  // waitIdle(): a computation finished
  // Guarded by mutex_. A buffer is at any time the render thread's (front_), published (ready_), being
  // written by the worker (the one run() picks) or free.
  std::optional<Request> pending_;
  std::uint64_t requests_ = 0;
  bool busy_ = false;
  bool stop_ = false;
  int front_ = kNone, ready_ = kNone;
  Request readyRequest_;
  Status status_ = Ok{};

  std::thread worker_;  // last: starts after everything it reads
};

}  // namespace krajina
