// The wing-beat functions of paper §4.3 (spec §3), eqs. 4.1–4.5.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <optional>
#include <string_view>

#include "motion/fast_math.h"

namespace wingbeat::motion {

enum class Mode { Level, Ascent, Descent, Keyframe };
std::string_view mode_name(Mode mode);
std::optional<Mode> parse_mode(std::string_view name);

// The left wing's joint angles, radians. flap < 0 = wingtip down, sweep > 0 =
// wingtip forward; the right wing mirrors them.
struct WingAngles {
  double arm1_flap = 0, arm2_flap = 0, arm1_sweep = 0, arm2_sweep = 0;
};

double level_arm1_flap(double phi);     // eq. 4.1 (with the fix of the last piece)
double level_arm2_flap(double phi);     // eq. 4.2, g(φ)
double ascent_arm1_flap(double phi);    // g(φ) again
double ascent_arm2_flap(double phi);    // eq. 4.3, h(φ)
double descent_arm1_sweep(double phi);  // eq. 4.4
double descent_arm2_sweep(double phi);  // eq. 4.5

WingAngles wing_angles(Mode mode, double phi);
// The same for a phase already in [0, 2π), given fast::sin and fast::cos of
// it: a pose that needs several modes at one phase takes one sine for all.
WingAngles wing_angles(Mode mode, double phi, double sin_phi, double cos_phi);

// glm::angleAxis (angle in radians about a unit axis), cheaper for 0.
inline glm::dquat axis_rotation(double angle, const glm::dvec3& axis) {
  // A zero angle (a level wing's sweep, a descending wing's flap, straight
  // level flight's climb and bank) needs no sine.
  if (angle == 0) return {1.0, axis * (angle * 0.5)};
  double s, c;
  fast::sincos(angle * 0.5, s, c);
  return {c, axis * s};
}

// Joint rotation q = q_sweep · q_flap (spec §3) for the left (+X) or right wing.
inline glm::dquat joint_rotation(double flap, double sweep, bool left) {
  // Left wing along +X: flap is a rotation about +Z (positive lifts the tip),
  // sweep about +Y by −sweep (positive brings the tip forward, +Z). The right
  // wing is the mirror image: both angles change sign.
  const double sign = left ? 1.0 : -1.0;
  // q_flap = (cf, 0, 0, sf) about Z, q_sweep = (cs, 0, ss, 0) about Y, each
  // skipping the sine of a zero angle as axis_rotation does.
  double sf = 0, cf = 1, ss = 0, cs = 1;
  if (flap != 0) fast::sincos(sign * flap * 0.5, sf, cf);
  if (sweep != 0) fast::sincos(-sign * sweep * 0.5, ss, cs);
  // q_sweep · q_flap, written out for its zero components.
  return {cs * cf, ss * sf, ss * cf, cs * sf};
}
// The inverse for the left wing: flap and sweep from a joint rotation.
void decompose_joint(const glm::dquat& q, double& flap, double& sweep);

// eq. 4.10 with the hemisphere fix.
glm::dquat nlerp(const glm::dquat& qa, glm::dquat qb, double alpha);

// Per-frame α increments of §4.5 by target motion.
double blend_rate_per_frame(Mode target);

}  // namespace wingbeat::motion
