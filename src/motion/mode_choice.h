// Choosing the motion (paper §4.4.1, spec §5) and the blend timeline it makes.
#pragma once

#include <algorithm>
#include <span>
#include <vector>

#include "motion/flight.h"

namespace wingbeat::motion {

inline constexpr double kModeThreshold = 0.05;    // both rules (≈ 2.9° for the direction rule)
inline constexpr double kModeHysteresis = 0.02;   // natural: leaving a mode needs this margin
inline constexpr double kModeStep = 1.0 / 240.0;  // natural: seconds between decisions
// The flight's step of natural decisions and tables: kModeStep, or its
// route's coarser sample_step_s (a flock's simulated routes).
double sample_step(const Flight& flight);

// paper: the acceleration rule on A(t).y of eq. 4.8, per frame.
Mode paper_mode(double acceleration_y);
// natural: the direction-of-travel rule, with hysteresis around `current`.
Mode natural_mode(double direction_y, Mode current);

// The whole clip's events: events[0] is the starting mode; every later one a
// change of target with the α its predecessor had reached.
std::vector<ModeEvent> choose_modes(const Flight& flight);

// The index of the event in force at `position` (seconds or frames) and its
// α (spec §7), over the events `ev` of a timeline whose blends show `lead`
// steps at their first frame. Inline: pose() asks it once per pose.
inline int event_in(std::span<const ModeEvent> ev, double lead, double position, double& alpha) {
  const auto it = std::upper_bound(ev.begin(), ev.end(), position,
                                   [](double p, const ModeEvent& e) { return p < e.start; });
  const int e = std::max(0, static_cast<int>(it - ev.begin()) - 1);
  // paper: "the first frame of a blend already shows one step" (timeline_lead).
  alpha = e > 0 ? std::clamp(ev[e].rate * (position - ev[e].start + lead), 0.0, 1.0) : 1.0;
  return e;
}
inline int event_at(const Flight& flight, double position, double& alpha) {
  return event_in(flight.events, flight.hot.timeline_lead, position, alpha);
}

// Blend rate per unit of the timeline (per frame or per second) for a target.
double blend_rate(const Flight& flight, Mode target);

}  // namespace wingbeat::motion
