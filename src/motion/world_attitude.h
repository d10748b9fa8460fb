// A part's attitude in world space as heading, pitch and roll, the body's
// own convention (spec §6): what the record's head columns show.
#pragma once

#include <glm/gtc/quaternion.hpp>

namespace wingbeat::motion {

struct WorldAttitude {
  double yaw = 0;    // ψ = atan2(forward.x, forward.z)
  double pitch = 0;  // nose above the horizon
  double roll = 0;   // > 0 = right side down; 0 = the part's left axis is level
};

// q maps the part's frame (+Z forward, +Y up, +X left) to world space.
WorldAttitude world_attitude(const glm::dquat& q);

}  // namespace wingbeat::motion
