// Private to gl/src: wall-clock milliseconds since a time point (CPU costs reported in timings and tests).
#pragma once

#include <chrono>

namespace krajina::gl {

inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace krajina::gl
