#include "motion/head_tail.h"

#include <algorithm>

#include "motion/attitude.h"

namespace wingbeat::motion {

HeadTail head_and_tail(const BodyMotion& m) {
  HeadTail r;
  // Gaze: birds hold the head level against the body's roll and pitch
  // (Pete et al., J. R. Soc. Interface 2015; Kress et al., PLoS ONE 2015)
  // and lead a turn with the head. A right turn (bank > 0) lowers ψ.
  const double yaw = std::clamp(-kHeadYaw * m.bank, -kHeadYawMax, kHeadYawMax);
  const double body_pitch = m.climb + m.pitch_up;
  const double neck = std::clamp(body_pitch - kHeadPitch * m.climb, -kNeckPitch, kNeckPitch);
  r.head_world = body_rotation(m.heading + yaw, body_pitch - neck, kHeadRoll * m.bank);
  // Tail: trailing edge up > 0, a rotation about the body's X (the tail
  // points along −Z); twist about its long axis; spread by the slowness.
  r.tail_pitch = std::clamp(-kTailClimb * m.climb, -kTailClimbMax, kTailClimbMax) -
                 kTailTakeoff * m.takeoff - kTailLanding * std::max(m.landing, m.flare);
  r.tail_twist = std::clamp(kTailTwist * m.bank, -kTailTwistMax, kTailTwistMax);
  r.tail_spread = kTailSpreadMax * std::clamp(std::max(m.slowness, m.flare), 0.0, 1.0);
  r.tail_joint = axis_rotation(r.tail_pitch, glm::dvec3(1, 0, 0)) *
                 axis_rotation(r.tail_twist, glm::dvec3(0, 0, 1));
  return r;
}

}  // namespace wingbeat::motion
