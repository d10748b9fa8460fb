// Where on its route a bird is at clip time τ (spec §4, Timing).
#pragma once

#include "motion/flight.h"

namespace wingbeat::motion {

struct RouteSample {
  double u = 0;            // route parameter, clamped to [0, 1]
  glm::dvec3 position{0};  // extrapolated along the end tangent past either end
  glm::dvec3 direction{0, 0, 1};  // unit direction of travel
  double speed = 0;               // m/s
  bool on_route = true;           // false where extrapolated
};

// paper: u = τ / clip duration (uniform t); natural and keyframe: arc length
// at the given speed.
RouteSample sample_route(const Flight& flight, double time);

// Unit tangent that stays defined where the derivative vanishes
// (coincident control points): falls back to ever wider differences.
glm::dvec3 travel_direction(const Route& route, double u);
// The same, given route.derivative(u).
glm::dvec3 travel_direction(const Route& route, double u, const glm::dvec3& derivative);

}  // namespace wingbeat::motion
