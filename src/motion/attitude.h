// Body attitude (paper §4.4.1–4.4.2, spec §6): heading, climb and bank.
#pragma once

#include "motion/flight.h"
#include "motion/timing.h"

namespace wingbeat::motion {

// ψ = atan2(V_x, V_z); where the travel is vertical, the heading of the
// nearest route point that has one (never NaN).
double heading_at(const Route& route, double u, const glm::dvec3& direction);
// The same, given hypot(direction.x, direction.z).
double heading_at(const Route& route, double u, const glm::dvec3& direction,
                  double horizontal_length);
// γ = atan2(V_y, |V_xz|).
double climb_of(const glm::dvec3& direction);
// The same, given hypot(direction.x, direction.z).
double climb_of(const glm::dvec3& direction, double horizontal_length);

// Bank angles: positive = right wing down (a roll to the right). Both bank
// into the turn.
// paper, eq. 4.9: magnitude |arccos(Â·V̂) − π/2|, side from (V × A)_y.
double paper_bank(const Route& route, double u);
// natural: coordinated turn, tan(bank) = a⊥ / g, clamped to ±max_bank.
double coordinated_turn_bank(const Flight& flight, const RouteSample& sample);

// Body orientation: heading about world up, then climb, then bank about the
// forward axis.
glm::dquat body_rotation(double heading, double climb, double bank);
// The same for heading and climb of a unit direction of travel (ψ = atan2(d.x,
// d.z), γ = atan2(d.y, h), h = |d.xz| > 0), without their sines and cosines.
glm::dquat body_rotation(const glm::dvec3& direction, double horizontal_length, double bank);

}  // namespace wingbeat::motion
