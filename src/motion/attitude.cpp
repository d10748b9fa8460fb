#include "motion/attitude.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motion/fast_math.h"

namespace wingbeat::motion {
namespace {
constexpr double kHalfPi = std::numbers::pi / 2;
}

double borrowed_heading(const Route& route, double u) {
  auto horizontal = [](const glm::dvec3& d) { return std::hypot(d.x, d.z) > 1e-9; };
  // Vertical here: look for the closest route point, earlier first, that
  // travels horizontally ("keep the last defined heading", spec §6).
  for (int k = 1; k <= 256; ++k) {
    for (double v : {u - k / 256.0, u + k / 256.0}) {
      if (v < 0 || v > 1) continue;
      const glm::dvec3 d = travel_direction(route, v);
      if (horizontal(d)) return std::atan2(d.x, d.z);
    }
  }
  return 0;  // a route that is vertical everywhere faces +Z
}

double paper_bank(const Route& route, double u) {
  const glm::dvec3 v = route.velocity(u), a = route.acceleration(u);
  const double nv = glm::length(v), na = glm::length(a);
  if (nv < 1e-12 || na < 1e-12) return 0;
  // eq. 4.9 as printed gives θ = arccos(r̂2·r̂1) − π/2; its sign rule picks the
  // side. We take the side from (V × A)_y (y is up here, spec §6) so the bird
  // always banks into the turn: a left turn, (V × A)_y > 0, lowers the left
  // wing, which is a negative bank in our convention.
  const double theta = std::acos(std::clamp(glm::dot(a, v) / (na * nv), -1.0, 1.0)) - kHalfPi;
  const double side = glm::cross(v, a).y;
  if (side == 0) return 0;
  return side > 0 ? -std::abs(theta) : std::abs(theta);
}

double coordinated_turn_bank(const Flight& flight, const RouteSample& s) {
  const double limit = flight.desc.species.max_bank_rad;
  return std::clamp(coordinated_turn_bank_needed(flight, s), -limit, limit);
}

double coordinated_turn_bank_needed(const Flight& flight, const RouteSample& s) {
  if (!s.on_route) return 0;  // straight flight past the route's ends
  const Route& route = flight.route;
  const glm::dvec3 d1 = route.derivative(s.u), d2 = route.second_derivative(s.u);
  const double n2 = glm::dot(d1, d1);
  const glm::dvec3 h{s.direction.x, 0, s.direction.z};
  const double hn = glm::length(h);
  if (n2 < 1e-18 || hn < 1e-9) return 0;
  const glm::dvec3 t = d1 / std::sqrt(n2);
  const glm::dvec3 curvature = (d2 - glm::dot(d2, t) * t) / n2;  // 1/m, towards the centre
  const glm::dvec3 left = glm::cross(glm::dvec3(0, 1, 0), h / hn);
  const double a_side = s.speed * s.speed * glm::dot(curvature, left);  // m/s², > 0 turning left
  return -std::atan(a_side / kGravity);
}

glm::dquat body_rotation(double heading, double climb, double bank) {
  // Rx(−γ) lifts the nose (+Z) for a climb; Rz(bank) lowers the right wing
  // (−X) for bank > 0.
  return axis_rotation(heading, glm::dvec3(0, 1, 0)) * axis_rotation(-climb, glm::dvec3(1, 0, 0)) *
         axis_rotation(bank, glm::dvec3(0, 0, 1));
}

}  // namespace wingbeat::motion
