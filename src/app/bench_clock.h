// The clock every bench measure reads: wall seconds on the steady clock.
#pragma once

#include <chrono>

namespace wingbeat::app {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace wingbeat::app
