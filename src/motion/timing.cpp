#include "motion/timing.h"

#include <algorithm>
#include <cmath>

namespace wingbeat::motion {

glm::dvec3 travel_direction(const Route& route, double u) {
  return travel_direction(route, u, route.derivative(u));
}

glm::dvec3 travel_direction(const Route& route, double u, const glm::dvec3& d) {
  const double n = glm::length(d);
  if (n > 1e-9) return d / n;
  for (double delta = 1e-6; delta <= 1.0; delta *= 10) {
    const glm::dvec3 diff =
        route.position(std::min(1.0, u + delta)) - route.position(std::max(0.0, u - delta));
    const double m = glm::length(diff);
    if (m > 1e-12) return diff / m;
  }
  return {0, 0, 1};  // unreachable for a validated route (not all points equal)
}

RouteSample sample_route(const Flight& flight, double time) {
  const Route& route = flight.route;
  RouteSample r;
  if (flight.desc.in_place) {
    r.position = flight.desc.position;
    r.direction = travel_direction(route, 0);
    r.speed = 0;
    return r;
  }
  if (flight.desc.model == Model::Paper) {
    const double period = std::max(flight.clip.duration(), 1e-9);
    const double u = time / period;
    r.u = std::clamp(u, 0.0, 1.0);
    glm::dvec3 p, d;  // d = dP/du
    route.position_and_derivative(r.u, p, d);
    r.direction = travel_direction(route, r.u, d);
    r.speed = glm::length(d) / period;
    r.on_route = u == r.u;
    r.position = p + d * (u - r.u);
  } else {
    const double s = flight.speed_mps * time;
    r.u = route.u_at_distance(s);
    glm::dvec3 p, d;
    route.position_and_derivative(r.u, p, d);
    r.direction = travel_direction(route, r.u, d);
    r.speed = flight.speed_mps;
    const double past = s < 0 ? s : std::max(0.0, s - route.length());
    r.on_route = past == 0;
    r.position = p + r.direction * past;
  }
  return r;
}

}  // namespace wingbeat::motion
