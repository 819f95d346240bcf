// Elapsed wall time, for progress, deadlines and the times outputs report: one steady clock, one function.
#pragma once

#include <chrono>

namespace tubeswarm {

using Clock = std::chrono::steady_clock;

// [s] since `start`.
inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace tubeswarm
