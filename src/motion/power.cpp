#include "motion/power.h"

#include <cmath>
#include <limits>

#include "motion/attitude.h"
#include "motion/flight.h"
#include "motion/phase.h"

namespace wingbeat::motion {

double power_ratio(double cruise_mps, double speed_mps, double climb_sine) {
  const double u = std::max(speed_mps, 0.1 * cruise_mps) / cruise_mps;
  // Induced 3/4, parasite 1/4 of the power at the minimum-power speed.
  const double level = 0.75 / u + 0.25 * u * u * u;
  // m·g·V_z over m·g·U_c/(L/D); a descent needs no less than gliding.
  const double climb = kLiftToDrag * std::max(0.0, climb_sine) * u;
  return std::min(kMaxPowerRatio, level + climb);
}

double frequency_factor(double ratio) {
  return std::pow(ratio, 1.0 / 9.0);
}

double amplitude_factor(double ratio) {
  return std::pow(ratio, 2.0 / 9.0);
}

bool follows_power(const Flight& f) {
  return f.model() == Model::Natural && !f.in_place() && f.desc.flight_style != FlightStyle::Flap &&
         !f.desc.forced_mode && !f.desc.frozen_phase_rad;
}

std::vector<double> moving_average(const std::vector<double>& raw, int w) {
  std::vector<double> out;
  moving_average(raw, w, out);
  return out;
}

void moving_average(const std::vector<double>& raw, int w, std::vector<double>& out) {
  const int n = static_cast<int>(raw.size());
  thread_local std::vector<double> prefix;
  prefix.assign(raw.size() + 1, 0);
  out.resize(raw.size());
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + raw[i];
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - w), b = std::min(n - 1, i + w);
    out[i] = (prefix[b + 1] - prefix[a]) / (b - a + 1);
  }
}

void plan_power(Flight& f, const std::vector<glm::dvec3>& directions) {
  const double cruise = f.desc.species.cruise_mps, speed = f.hot.speed_mps;
  const std::size_t n = directions.size();
  // Scratch kept per thread (a flock's birds are planned one after another).
  thread_local std::vector<double> amplitude, frequency, smoothed;
  amplitude.resize(n);
  frequency.resize(n);
  bool steady = true;  // whether the power's frequency factor is the same throughout
  const double level = power_ratio(cruise, speed, 0);
  // The factors of the last ratio: a level or descending stretch repeats
  // one ratio (a descent needs no less than level), so most steps reuse it.
  double last = std::numeric_limits<double>::quiet_NaN(), last_amplitude = 1, last_frequency = 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double ratio = power_ratio(cruise, speed, directions[i].y);
    if (!(ratio == last)) {
      last = ratio;
      last_amplitude = amplitude_factor(ratio);
      last_frequency = frequency_factor(ratio);
    }
    amplitude[i] = last_amplitude;
    frequency[i] = last_frequency;
    steady = steady && ratio == level;
  }
  const int w = std::max(1, static_cast<int>(kBankSmoothing / f.bank_step));
  moving_average(amplitude, w, f.power_table);
  const double base_rate = f.hot.phase_rate;
  f.hot.phase_rate *= frequency_factor(level);
  // A level flight at one speed keeps φ = phase_rate·τ + offset exactly.
  if (steady) return;
  moving_average(frequency, w, smoothed);
  plan_phase(f, base_rate, smoothed);
}

}  // namespace wingbeat::motion
