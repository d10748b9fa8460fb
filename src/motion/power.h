// How hard a bird works (issue 14, docs/motion-beyond.md, "Power"): the
// natural model beats faster and deeper when the flight needs more power
// than cruise — at low speed (induced power) and in a climb (m·g·V_z).
#pragma once

#include <algorithm>
#include <glm/vec3.hpp>
#include <vector>

namespace wingbeat::motion {

struct Flight;
struct Species;

// Power required over cruise's, P/P_c, at `speed_mps` climbing at
// `climb_sine` (the direction's y): cruise taken as the minimum-power speed,
// where induced power (∝ 1/U) is three times the parasite power (∝ U³)
// (Pennycuick 2008, ch. 3), and a climb adds m·g·V_z over P_c = m·g·U_c/(L/D)
// with an effective L/D of kLiftToDrag. Capped at kMaxPowerRatio.
inline constexpr double kLiftToDrag = 10;
inline constexpr double kMaxPowerRatio = 3;
double power_ratio(double cruise_mps, double speed_mps, double climb_sine);

// The stroke's share of it: f·A ∝ (P/P_c)^(1/3) (the wake's momentum flux ∝
// (f·A)³), two thirds of that in amplitude, one third in frequency, as birds
// vary amplitude more than frequency across speeds (Tobalske & Dial 1996).
double frequency_factor(double ratio);
double amplitude_factor(double ratio);

// Whether a flight's beats follow the power required: natural, on a route,
// any flight_style but an explicit "flap" (the figure scenes' paper beats).
bool follows_power(const Flight& flight);

// The amplitude and frequency factors over time (climb and speed), on the
// bank table's steps (`directions`: the route's there) and smoothed as the
// bank is (±0.25 s): the amplitude's into flight.power_table, the
// frequency's integrated into flight.phase_table (phase.h) unless it is the
// same throughout; flight.hot.phase_rate becomes level flight's rate. The
// phase stays continuous, and the bouts count beats through it, so their
// switches stay at the top of the stroke.
void plan_power(Flight& flight, const std::vector<glm::dvec3>& directions);

// A moving average over ±w samples by prefix sums (the bank table's and
// this one's smoothing): removes the jitter of curvature and slope changes
// at segment joins without lagging them.
std::vector<double> moving_average(const std::vector<double>& raw, int w);
// The same into `out` (resized), reusing its storage: a flock plans 100 000
// birds, and each table's scratch would be an allocation a bird.
void moving_average(const std::vector<double>& raw, int w, std::vector<double>& out);

// The amplitude factor at `time` (1 where the beats do not follow power).
inline double power_amplitude(const std::vector<double>& table, double t0, double step,
                              double time) {
  if (table.empty()) return 1;
  const double x = std::clamp((time - t0) / step, 0.0, static_cast<double>(table.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(x), table.size() - 2);
  const double w = x - static_cast<double>(i);
  return table[i] * (1 - w) + table[i + 1] * w;
}

}  // namespace wingbeat::motion
