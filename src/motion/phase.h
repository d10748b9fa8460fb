// The wing-beat phase (spec §3) at one instant: one function for pose() and
// the batched poses (pose_batch.*), so both show the same beat. Where the
// beats follow the power required (power.h) the frequency varies along the
// flight and φ is its integral, φ(τ) = φ(0) + ∫ 2π·f(τ) dτ, held in
// Flight::phase_table; elsewhere φ = 2π·f·clock(τ) + offset, the clock
// being τ, a take-off's or landing's (takeoff_landing.h), or stopped.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "motion/flight.h"
#include "motion/takeoff_landing.h"

namespace wingbeat::motion {

// The running phase (radians, not reduced) at clip time τ. The table is
// read by linear interpolation, so φ is continuous and the frequency
// constant over each of its steps; beyond either end it runs on at the end
// step's frequency.
[[gnu::always_inline]] inline double running_phase(const Flight& f, double time) {
  const PoseConstants& h = f.hot;
  if (f.phase_table.empty())
    return h.phase_rate * (f.ends.active() ? ends_clock(f.ends, time) : time) + h.phase_base;
  const std::vector<double>& p = f.phase_table;
  const double x = (time - f.phase_t0) / f.phase_step;
  const auto i = static_cast<std::size_t>(std::clamp(x, 0.0, static_cast<double>(p.size() - 2)));
  return p[i] + (p[i + 1] - p[i]) * (x - static_cast<double>(i));
}

// floor(x) without the call into libm: exact for every double (those of
// magnitude 2⁵² and more are integers already).
inline double floor_of(double x) {
  if (!(std::abs(x) < 4503599627370496.0)) return x;
  const double t = static_cast<double>(static_cast<long long>(x));
  return t > x ? t - 1 : t;
}

// The phase φ ∈ [0, 2π) at clip time τ, what pose() shows and records.
[[gnu::always_inline]] inline double wing_phase(const Flight& f, double time) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  const double running = running_phase(f, time);
  // Reduced by a multiple of 2π rather than fmod (a slow exact remainder);
  // the difference is a rounding of 2π·n, 1e-14 rad after a thousand beats.
  double phase = running - kTwoPi * floor_of(running / kTwoPi);
  if (phase >= kTwoPi) phase -= kTwoPi;
  if (phase < 0) phase += kTwoPi;
  return phase;
}

// The clip time at which the running phase reaches `phi` (its inverse; the
// planners of intermittent flight find the tops of the stroke with it).
double time_of_phase(const Flight& f, double phi);

// Fills f.phase_table from the frequency factor on the bank table's steps,
// `factors` (times `base_rate` = 2π × the bird's frequency, radians a
// second, and a take-off's or landing's clock), so that φ(0) = phase_base.
void plan_phase(Flight& f, double base_rate, const std::vector<double>& factors);

}  // namespace wingbeat::motion
