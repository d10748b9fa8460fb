#include "motion/world_attitude.h"

#include <algorithm>
#include <cmath>

namespace wingbeat::motion {

WorldAttitude world_attitude(const glm::dquat& q) {
  const glm::dvec3 forward = q * glm::dvec3(0, 0, 1);
  const glm::dvec3 left = q * glm::dvec3(1, 0, 0);
  WorldAttitude a;
  a.yaw = std::atan2(forward.x, forward.z);
  a.pitch = std::asin(std::clamp(forward.y, -1.0, 1.0));
  // Roll about the forward axis from the level frame: left0 = up × forward
  // (horizontal), up0 = forward × left0; body_rotation's Rz(bank) lifts the
  // left axis by sin(bank) towards up0.
  const glm::dvec3 side = glm::cross(glm::dvec3(0, 1, 0), forward);
  const double n = glm::length(side);
  if (n < 1e-9) return a;  // nose straight up or down: roll undefined, 0
  const glm::dvec3 left0 = side / n;
  const glm::dvec3 up0 = glm::cross(forward, left0);
  a.roll = std::atan2(glm::dot(left, up0), glm::dot(left, left0));
  return a;
}

}  // namespace wingbeat::motion
