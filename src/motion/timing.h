// Where on its route a bird is at clip time τ (spec §4, Timing).
#pragma once

#include <algorithm>

#include "motion/flight.h"

namespace wingbeat::motion {

struct RouteSample {
  double u = 0;                   // route parameter, clamped to [0, 1]
  glm::dvec3 position{0};         // extrapolated along the end tangent past either end
  glm::dvec3 direction{0, 0, 1};  // unit direction of travel
  double speed = 0;               // m/s
  bool on_route = true;           // false where extrapolated
};

// Unit tangent that stays defined where the derivative vanishes
// (coincident control points): falls back to ever wider differences.
glm::dvec3 travel_direction(const Route& route, double u);
// The fallback of travel_direction where the derivative vanishes.
glm::dvec3 travel_direction_by_differences(const Route& route, double u);
// The same, given route.derivative(u).
inline glm::dvec3 travel_direction(const Route& route, double u, const glm::dvec3& derivative) {
  const double n = glm::length(derivative);
  if (n > 1e-9) return derivative / n;
  return travel_direction_by_differences(route, u);
}

// The point `s` metres along the route, flying straight on along the end
// tangent past either end, at `speed_mps`.
[[gnu::always_inline]] inline RouteSample sample_at_arc(const Route& route, double s,
                                                        double speed_mps) {
  RouteSample r;
  r.u = route.u_at_distance(s);
  glm::dvec3 p, d;
  route.position_and_derivative(r.u, p, d);
  r.direction = travel_direction(route, r.u, d);
  r.speed = speed_mps;
  const double past = s < 0 ? s : std::max(0.0, s - route.length());
  r.on_route = past == 0;
  r.position = p + r.direction * past;
  return r;
}

// Arc-length timing (natural, keyframe): the point speed·τ metres along the
// route.
[[gnu::always_inline]] inline RouteSample sample_at_distance(const Route& route, double speed_mps,
                                                             double time) {
  return sample_at_arc(route, speed_mps * time, speed_mps);
}

// paper: u = τ / clip duration (uniform t); natural and keyframe: arc length
// at the given speed. Inline, so that a caller keeps the sample in registers.
[[gnu::always_inline]] inline RouteSample sample_route(const Flight& flight, double time) {
  const Route& route = flight.route;
  RouteSample r;
  if (flight.in_place()) {
    r.position = flight.desc.position;
    r.direction = travel_direction(route, 0);
    r.speed = 0;
    return r;
  }
  if (flight.model() == Model::Paper) {
    const double period = std::max(flight.clip.duration(), 1e-9);
    const double u = time / period;
    r.u = std::clamp(u, 0.0, 1.0);
    glm::dvec3 p, d;  // d = dP/du
    route.position_and_derivative(r.u, p, d);
    r.direction = travel_direction(route, r.u, d);
    r.speed = glm::length(d) / period;
    r.on_route = u == r.u;
    r.position = p + d * (u - r.u);
  } else if (flight.ends.active()) {  // take-off, landing: the speed varies
    double speed = 0;
    const double s = ends_distance(flight.ends, time, speed);
    r = sample_at_arc(route, s, speed);
  } else {
    r = sample_at_distance(route, flight.hot.speed_mps, time);
  }
  return r;
}

}  // namespace wingbeat::motion
