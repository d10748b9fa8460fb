#include "motion/phase.h"

namespace wingbeat::motion {
namespace {

// The phase table's step in bank-table steps: 1/30 s at the usual 1/240 s.
// The frequency factor is smoothed over ±0.25 s (power.h), so it changes by
// well under 1 % a step, and a flock's 100 000 birds keep an eighth of the
// bank table's memory for it.
constexpr std::size_t kPhaseStride = 8;

}  // namespace

double time_of_phase(const Flight& f, double phi) {
  const std::vector<double>& p = f.phase_table;
  if (!p.empty()) {
    // The step holding phi (the first or last, extrapolated, beyond the
    // table), inverted as running_phase() interpolates it.
    const auto it = std::upper_bound(p.begin() + 1, p.end() - 1, phi);
    const auto i = static_cast<std::size_t>(it - p.begin()) - 1;
    const double x = static_cast<double>(i) + (phi - p[i]) / (p[i + 1] - p[i]);
    return f.phase_t0 + x * f.phase_step;
  }
  const PoseConstants& h = f.hot;
  const double linear = (phi - h.phase_base) / h.phase_rate;
  if (!f.ends.active()) return linear;
  // A take-off's or landing's clock runs 1 to kEndsFrequency times as fast
  // as τ: bracket the time about the linear guess, then bisect.
  double lo = linear - 1, hi = linear + 1;
  while (running_phase(f, lo) > phi) lo -= 2 * (hi - lo);
  while (running_phase(f, hi) < phi) hi += 2 * (hi - lo);
  for (int k = 0; k < 200 && hi - lo > 1e-12 * std::max(1.0, std::abs(hi)); ++k) {
    const double mid = 0.5 * (lo + hi);
    (running_phase(f, mid) < phi ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void plan_phase(Flight& f, double base_rate, const std::vector<double>& factors) {
  const std::size_t n = factors.size();
  const std::size_t steps = (n - 1 + kPhaseStride - 1) / kPhaseStride * kPhaseStride;
  const auto clock = [&](double t) { return f.ends.active() ? ends_clock(f.ends, t) : t; };
  const auto factor = [&](std::size_t k) { return factors[std::min(k, n - 1)]; };
  // φ integrates 2π·f(τ) d clock(τ) by the trapezoid rule on the bank
  // table's steps, kept every kPhaseStride of them.
  std::vector<double> table(steps / kPhaseStride + 1);
  double phi = 0, at = clock(f.bank_t0);
  for (std::size_t k = 0; k < steps; ++k) {
    const double next = clock(f.bank_t0 + static_cast<double>(k + 1) * f.bank_step);
    phi += base_rate * 0.5 * (factor(k) + factor(k + 1)) * (next - at);
    at = next;
    if ((k + 1) % kPhaseStride == 0) table[(k + 1) / kPhaseStride] = phi;
  }
  f.phase_t0 = f.bank_t0;
  f.phase_step = f.bank_step * static_cast<double>(kPhaseStride);
  f.phase_table = std::move(table);
  // The phase offset is the phase at τ = 0, as with a constant frequency.
  const double shift = f.hot.phase_base - running_phase(f, 0);
  for (double& v : f.phase_table) v += shift;
}

}  // namespace wingbeat::motion
