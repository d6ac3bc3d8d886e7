// Fork-join for the bakes, made for a shared machine. Like generator::parallelFor the caller is one of the
// threads and items are claimed one at a time, but the caller never waits for a helper to start: it returns
// as soon as every item is done, and a helper the scheduler starts later finds nothing left and ends on its
// own (helpers are detached and hold only the shared counters). Under load the cost of a helper that cannot
// run is nothing, where a join would wait for it to be scheduled — milliseconds on a busy 2-core machine,
// longer than a 1025² bake.
//
// Items must not throw, and must not depend on each other (any thread may run any item).
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>

namespace krajina::bake {

// threads > 0: that many. 0: every core, but at least `min_texels_per_thread` texels each, so that small maps
// do not pay for threads.
inline int resolveThreads(int threads, std::size_t texels, std::size_t min_texels_per_thread = 65536) {
  if (threads > 0) return threads;
  const int cores = std::max(1, int(std::thread::hardware_concurrency()));
  return int(std::clamp<std::size_t>(texels / min_texels_per_thread, 1, std::size_t(cores)));
}

// Calls f(i) for every i in [0, count) on up to `threads` threads.
template <typename F>
void parallelItems(int count, int threads, const F& f) {
  const int helpers = std::clamp(threads, 1, std::max(count, 1)) - 1;
  if (helpers == 0) {
    for (int i = 0; i < count; ++i) f(i);
    return;
  }
  struct Shared {
    std::atomic<int> next{0};
    std::atomic<int> done{0};
    int count = 0;
    std::mutex mutex;
    std::condition_variable finished;
  };
  auto shared = std::make_shared<Shared>();
  shared->count = count;
  // f is touched only after claiming an item, and every item is claimed before the caller returns.
  const auto run = [](Shared& s, const F* fn) {
    for (int i = s.next.fetch_add(1, std::memory_order_relaxed); i < s.count;
         i = s.next.fetch_add(1, std::memory_order_relaxed)) {
      (*fn)(i);
      if (s.done.fetch_add(1, std::memory_order_acq_rel) + 1 == s.count) {
        const std::lock_guard lock(s.mutex);
        s.finished.notify_all();
      }
    }
  };
  for (int t = 0; t < helpers; ++t) {
    try {
      std::thread([shared, fp = &f, run] { run(*shared, fp); }).detach();
    } catch (const std::system_error&) {
      break;  // no more threads to be had: the caller does the rest
    }
  }
  run(*shared, &f);
  std::unique_lock lock(shared->mutex);
  shared->finished.wait(lock, [&] { return shared->done.load(std::memory_order_acquire) == count; });
}

}  // namespace krajina::bake
