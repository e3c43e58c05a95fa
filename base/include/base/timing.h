// Wall-clock intervals for the per-stage timings that the renderer, postfx, the game and the
// benchmarks report.
#pragma once

#include <chrono>

namespace base {

// Milliseconds from t0 to now on the steady clock.
inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace base
