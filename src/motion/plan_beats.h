// What the planners of intermittent flight share (glide_plan.cpp,
// hold_plan.cpp): the seeded bout lengths, the beat's timing and the
// route's rise ahead.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "motion/flight.h"
#include "motion/phase.h"
#include "motion/timing.h"

namespace wingbeat::motion::beats {

inline constexpr double kTwoPi = 2 * std::numbers::pi;

// SplitMix64 (Steele, Lea, Flood 2014): the same generator the scene's flock
// expansion uses, so a seed gives the same bouts everywhere.
struct SplitMix {
  std::uint64_t state;
  // A whole number in [range[0], range[1]].
  int beats(const int (&range)[2]) {
    std::uint64_t x = (state += 0x9e3779b97f4a7c15ULL);
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    x ^= x >> 31;
    return range[0] + static_cast<int>(x % static_cast<std::uint64_t>(range[1] - range[0] + 1));
  }
};

// The first top of the stroke (φ ≡ 0 mod 2π) at or after `time`: every
// switch comes at one, where eq. 4.1's inner wing rests. The frequency may
// vary (phase.h), so beats are counted through the phase, not in seconds.
inline double next_top(const Flight& f, double time) {
  return time_of_phase(f, kTwoPi * std::ceil(running_phase(f, time) / kTwoPi));
}
inline double first_top(const Flight& f) {
  return next_top(f, 0);
}

// The top of the stroke `n` beats after the top at `top`.
inline double after(const Flight& f, double top, int n) {
  return time_of_phase(f, kTwoPi * (std::round(running_phase(f, top) / kTwoPi) + n));
}

// The top of the first beat from `top` on that ends the bout at least
// `seconds` after it, taking at least `n` beats.
inline double after_at_least(const Flight& f, double top, int n, double seconds) {
  double end = after(f, top, n);
  while (end - top < seconds) end = after(f, end, 1);
  return end;
}

// Whether the route's direction rises (its y) more than `threshold`
// anywhere from `from` to `to` seconds, sampled every 1/60 s from `from`
// and at `to`: the most it rises there is more than `threshold`, found at
// the first sample above it (a plan asks only that, at every beat).
inline bool rises_above(const Flight& f, double from, double to, double threshold) {
  constexpr double kStep = 1.0 / 60.0;
  if (sample_route(f, to).direction.y > threshold) return true;
  for (double t = from; t <= to; t += kStep)
    if (sample_route(f, t).direction.y > threshold) return true;
  return false;
}

// What a plan ends at: one second past the clip's last frame (the shutter).
inline double plan_end(const Flight& f) {
  return f.clip.duration() + 1.0;
}

}  // namespace wingbeat::motion::beats
