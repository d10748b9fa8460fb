// Body attitude (paper §4.4.1–4.4.2, spec §6): heading, climb and bank.
#pragma once

#include <cmath>

#include "motion/fast_math.h"
#include "motion/flight.h"
#include "motion/timing.h"

namespace wingbeat::motion {

// Where the travel is vertical: the heading of the nearest route point that
// has one.
double borrowed_heading(const Route& route, double u);
// ψ = atan2(V_x, V_z) given hypot(direction.x, direction.z); where the travel
// is vertical, the borrowed heading (never NaN).
inline double heading_at(const Route& route, double u, const glm::dvec3& direction,
                         double horizontal_length) {
  if (horizontal_length > 1e-9) return fast::atan2(direction.x, direction.z);
  return borrowed_heading(route, u);
}
// γ = atan2(V_y, |V_xz|), given |V_xz| = hypot(direction.x, direction.z).
inline double climb_of(const glm::dvec3& d, double horizontal_length) {
  return fast::atan2(d.y, horizontal_length);
}

// Bank angles: positive = right wing down (a roll to the right). Both bank
// into the turn.
// paper, eq. 4.9: magnitude |arccos(Â·V̂) − π/2|, side from (V × A)_y.
double paper_bank(const Route& route, double u);
// natural: coordinated turn, tan(bank) = a⊥ / g, clamped to ±max_bank (the
// bank table of flight.cpp averages it over ±kBankSmoothing seconds).
inline constexpr double kBankSmoothing = 0.25;
double coordinated_turn_bank(const Flight& flight, const RouteSample& sample);
// The same before the clamp: the bank the turn needs (the scene's warnings
// say where it is more than the species' max_bank).
double coordinated_turn_bank_needed(const Flight& flight, const RouteSample& sample);

// Body orientation: heading about world up, then climb, then bank about the
// forward axis.
glm::dquat body_rotation(double heading, double climb, double bank);
// The same for heading and climb of a unit direction of travel (ψ = atan2(d.x,
// d.z), γ = atan2(d.y, h), h = |d.xz| > 0), without their sines and cosines.
inline glm::dquat body_rotation(const glm::dvec3& d, double horizontal_length, double bank) {
  // Half-angle formulas from the direction's own sines and cosines, each
  // half computed where it is large and the other from sin ψ = 2 s c, so no
  // cancellation: cos ψ = d.z / h, sin ψ = d.x / h; cos γ = h, sin γ = d.y.
  const double h = horizontal_length;
  const double cos_h = d.z / h, sin_h = d.x / h;
  double ch, sh;  // cos(ψ/2) ≥ 0, sin(ψ/2) with the sign of ψ, as atan2 gives it
  if (cos_h >= 0) {
    ch = std::sqrt(0.5 * (1 + cos_h));
    sh = sin_h / (2 * ch);
  } else {
    sh = std::copysign(std::sqrt(0.5 * (1 - cos_h)), d.x);
    ch = sin_h / (2 * sh);
  }
  const double cc = std::sqrt(0.5 * (1 + h));  // cos(γ/2), γ ∈ [−π/2, π/2]
  const double sc = -d.y / (2 * cc);           // sin(−γ/2)
  // Heading about Y, then climb about X: (ch, 0, sh, 0) · (cc, sc, 0, 0),
  // then bank about Z, (cb, 0, 0, sb), the products written out for their
  // zero components.
  const double w = ch * cc, x = ch * sc, y = sh * cc, z = -(sh * sc);
  double sb = 0, cb = 1;
  if (bank != 0) fast::sincos(bank * 0.5, sb, cb);
  return {w * cb - z * sb, x * cb + y * sb, y * cb - x * sb, w * sb + z * cb};
}

}  // namespace wingbeat::motion
