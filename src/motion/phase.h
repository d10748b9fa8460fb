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
#include <span>
#include <vector>

#include "motion/flight.h"
#include "motion/takeoff_landing.h"

namespace wingbeat::motion {

// A table sampled every `step` seconds from t0, read by linear
// interpolation and held at its ends: the bank's and the power amplitude's
// (flight.cpp's bank_at, power.h), here so that pose() and the batched
// poses read them alike. The table has at least two entries.
[[gnu::always_inline]] inline double sampled_at(std::span<const double> table, double t0,
                                                double step, double time) {
  const double x = std::clamp((time - t0) / step, 0.0, static_cast<double>(table.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(x), table.size() - 2);
  const double w = x - static_cast<double>(i);
  return table[i] * (1 - w) + table[i + 1] * w;
}

// A phase table's running phase at clip time τ: linear interpolation on
// steps of `step` seconds from t0, so φ is continuous and the frequency
// constant over each step; beyond either end it runs on at the end step's
// frequency. Over a span so that the batched poses (pose_batch.h) read
// their own copy of the table's place the same way.
[[gnu::always_inline]] inline double table_phase(std::span<const double> p, double t0, double step,
                                                 double time) {
  const double x = (time - t0) / step;
  const auto i = static_cast<std::size_t>(std::clamp(x, 0.0, static_cast<double>(p.size() - 2)));
  return p[i] + (p[i + 1] - p[i]) * (x - static_cast<double>(i));
}

// The running phase (radians, not reduced) at clip time τ: the table's
// where the frequency varies, else 2π·f·clock(τ) + offset.
[[gnu::always_inline]] inline double running_phase(const Flight& f, double time) {
  const PoseConstants& h = f.hot;
  if (f.phase_table.empty())
    return h.phase_rate * (f.ends.active() ? ends_clock(f.ends, time) : time) + h.phase_base;
  return table_phase(f.phase_table, f.phase_t0, f.phase_step, time);
}

// floor(x) without the call into libm: exact for every double (those of
// magnitude 2⁵² and more are integers already), as Highway's Floor is
// in the batched lanes.
inline double floor_of(double x) {
  if (!(std::abs(x) < 4503599627370496.0)) return x;
  const double t = static_cast<double>(static_cast<long long>(x));
  return t > x ? t - 1 : t;
}

// A running phase reduced to [0, 2π), by a multiple of 2π rather than fmod
// (a slow exact remainder); the difference is a rounding of 2π·n, 1e-14 rad
// after a thousand beats. pose_batch.cpp repeats these steps in its lanes.
inline double reduced_phase(double running) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  double phase = running - kTwoPi * floor_of(running / kTwoPi);
  if (phase >= kTwoPi) phase -= kTwoPi;
  if (phase < 0) phase += kTwoPi;
  return phase;
}

// The phase φ ∈ [0, 2π) at clip time τ, what pose() shows and records.
[[gnu::always_inline]] inline double wing_phase(const Flight& f, double time) {
  return reduced_phase(running_phase(f, time));
}

// The clip time at which the running phase reaches `phi` (its inverse; the
// planners of intermittent flight find the tops of the stroke with it).
double time_of_phase(const Flight& f, double phi);

// Fills f.phase_table from the frequency factor on the bank table's steps,
// `factors` (times `base_rate` = 2π × the bird's frequency, radians a
// second, and a take-off's or landing's clock), so that φ(0) = phase_base.
void plan_phase(Flight& f, double base_rate, const std::vector<double>& factors);

}  // namespace wingbeat::motion
