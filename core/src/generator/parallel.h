// A tiny fork-join loop for the generator. Work items must not depend on each other: then the result is the
// same whatever the thread count, which is what GeneratorOptions::threads promises.
#pragma once

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace krajina::generator {

// Calls f(i) for every i in [0, count) on up to `threads` threads (the calling thread is one of them).
template <typename F>
void parallelFor(int count, int threads, const F& f) {
  const int workers = std::clamp(threads, 1, std::max(count, 1));
  if (workers == 1) {
    for (int i = 0; i < count; ++i) f(i);
    return;
  }
  std::atomic<int> next{0};
  const auto work = [&] {
    for (int i = next.fetch_add(1, std::memory_order_relaxed); i < count;
         i = next.fetch_add(1, std::memory_order_relaxed)) {
      f(i);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(std::size_t(workers - 1));
  for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
}

}  // namespace krajina::generator
