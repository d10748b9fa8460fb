// Head and tail beyond the paper (issue 14, docs/motion-beyond.md): the head
// stabilises the gaze against the body's roll and pitch and looks a little
// into a turn; the tail pitches with climb and descent, twists in turns and
// fans at low speed, in take-off and landing.
#pragma once

#include <glm/gtc/quaternion.hpp>

namespace wingbeat::motion {

// Head: its world roll is kHeadRoll of the bank (issue: at most 20 %); its
// world pitch kHeadPitch of the route's climb, the rest of the body's pitch
// (climb and take-off/landing pitch-up) taken up by the neck, at most
// kNeckPitch; it turns kHeadYaw of the bank into a turn, at most kHeadYawMax.
inline constexpr double kHeadRoll = 0.1;
inline constexpr double kHeadPitch = 0.3;
inline constexpr double kNeckPitch = 0.6981317007977318;  // 40°
inline constexpr double kHeadYaw = 0.15;
inline constexpr double kHeadYawMax = 0.10471975511965977;  // 6°
// Tail: pitch −kTailClimb of the climb (lowered in a climb, raised in a
// descent) within ±kTailClimbMax; lowered by kTailTakeoff / kTailLanding at
// rest in take-off / landing; twisted kTailTwist of the bank within
// ±kTailTwistMax; fanned by kTailSpreadMax at rest, closed at cruise.
inline constexpr double kTailClimb = 0.3;
inline constexpr double kTailClimbMax = 0.2617993877499535;  // 15°
inline constexpr double kTailTakeoff = 0.2617993877499535;   // 15°
inline constexpr double kTailLanding = 0.5235987755982988;   // 30°
inline constexpr double kTailTwist = 0.3;
inline constexpr double kTailTwistMax = 0.2617993877499535;   // 15°
inline constexpr double kTailSpreadMax = 0.8726646259971648;  // 50°

// What the body is doing, for the head and the tail.
struct BodyMotion {
  double heading = 0, climb = 0, bank = 0;  // the route's (spec §6)
  double pitch_up = 0;                      // take-off/landing nose-up beyond the climb
  double slowness = 0;                      // 1 − speed/cruise, ≥ 0
  double takeoff = 0, landing = 0;          // slowness inside each end, else 0
  double flare = 0;                         // flare weight
};

struct HeadTail {
  glm::dquat head_world{1, 0, 0, 0};  // the head's rotation in world space
  glm::dquat tail_joint{1, 0, 0, 0};  // the tail's rotation in the body's frame
  double tail_pitch = 0, tail_twist = 0, tail_spread = 0;
};

HeadTail head_and_tail(const BodyMotion& m);

}  // namespace wingbeat::motion
