#include "motion/timing.h"

#include <algorithm>
#include <cmath>

namespace wingbeat::motion {

glm::dvec3 travel_direction(const Route& route, double u) {
  return travel_direction(route, u, route.derivative(u));
}

glm::dvec3 travel_direction_by_differences(const Route& route, double u) {
  for (double delta = 1e-6; delta <= 1.0; delta *= 10) {
    const glm::dvec3 diff =
        route.position(std::min(1.0, u + delta)) - route.position(std::max(0.0, u - delta));
    const double m = glm::length(diff);
    if (m > 1e-12) return diff / m;
  }
  return {0, 0, 1};  // unreachable for a validated route (not all points equal)
}

}  // namespace wingbeat::motion
