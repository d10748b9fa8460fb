#include "motion/attitude.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motion/fast_math.h"

namespace wingbeat::motion {
namespace {
constexpr double kHalfPi = std::numbers::pi / 2;
}

double heading_at(const Route& route, double u, const glm::dvec3& direction) {
  return heading_at(route, u, direction, std::hypot(direction.x, direction.z));
}

double heading_at(const Route& route, double u, const glm::dvec3& direction,
                  double horizontal_length) {
  auto horizontal = [](const glm::dvec3& d) { return std::hypot(d.x, d.z) > 1e-9; };
  if (horizontal_length > 1e-9) return fast::atan2(direction.x, direction.z);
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

double climb_of(const glm::dvec3& d) {
  return climb_of(d, std::hypot(d.x, d.z));
}

double climb_of(const glm::dvec3& d, double horizontal_length) {
  return fast::atan2(d.y, horizontal_length);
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
  const double bank = -std::atan(a_side / kGravity);
  const double limit = flight.desc.species.max_bank_rad;
  return std::clamp(bank, -limit, limit);
}

glm::dquat body_rotation(const glm::dvec3& d, double horizontal_length, double bank) {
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
  return glm::dquat(ch, 0, sh, 0) * glm::dquat(cc, sc, 0, 0) *
         axis_rotation(bank, glm::dvec3(0, 0, 1));
}

glm::dquat body_rotation(double heading, double climb, double bank) {
  // Rx(−γ) lifts the nose (+Z) for a climb; Rz(bank) lowers the right wing
  // (−X) for bank > 0.
  return axis_rotation(heading, glm::dvec3(0, 1, 0)) * axis_rotation(-climb, glm::dvec3(1, 0, 0)) *
         axis_rotation(bank, glm::dvec3(0, 0, 1));
}

}  // namespace wingbeat::motion
