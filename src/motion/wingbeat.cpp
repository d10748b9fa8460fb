#include "motion/wingbeat.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motion/fast_math.h"

namespace wingbeat::motion {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * std::numbers::pi;

// Phase into [0, 2π); the piecewise functions are defined on one cycle.
double wrap(double phi) {
  // fmod is exact, so a phase already in [0, 2π) (pose's own) is returned as
  // it would be, without the call.
  if (phi >= 0 && phi < kTwoPi) return phi;
  double p = std::fmod(phi, kTwoPi);
  if (p < 0) p += kTwoPi;
  return p >= kTwoPi ? 0.0 : p;
}

// A sine whose amplitude differs between the down- and up-stroke halves, the
// shape shared by eqs. 4.2, 4.3 and 4.5.
double split_sine(double phi, double first_half, double second_half) {
  const double p = wrap(phi);
  return (p < kPi ? first_half : second_half) * fast::sin(p);
}

}  // namespace

std::string_view mode_name(Mode mode) {
  switch (mode) {
    case Mode::Level: return "level";
    case Mode::Ascent: return "ascent";
    case Mode::Descent: return "descent";
    case Mode::Keyframe: return "keyframe";
  }
  return "?";
}

std::optional<Mode> parse_mode(std::string_view name) {
  for (Mode m : {Mode::Level, Mode::Ascent, Mode::Descent, Mode::Keyframe})
    if (mode_name(m) == name) return m;
  return std::nullopt;
}

// eq. 4.1, the trapezoid. (fix) the last piece's slope is +2/3, not −2/3.
double level_arm1_flap(double phi) {
  const double p = wrap(phi);
  if (p < kPi / 2) return 0.0;
  if (p < kPi) return -(2.0 / 3.0) * p + kPi / 3.0;
  if (p < 3 * kPi / 2) return -kPi / 3.0;
  return (2.0 / 3.0) * p - (4.0 / 3.0) * kPi;
}

// eq. 4.2, g(φ): down to −60°, up to +30°.
double level_arm2_flap(double phi) { return split_sine(phi, -kPi / 3.0, -kPi / 6.0); }
double ascent_arm1_flap(double phi) { return level_arm2_flap(phi); }
// eq. 4.3, h(φ): −80° and +50°.
double ascent_arm2_flap(double phi) { return split_sine(phi, -4.0 * kPi / 9.0, -5.0 * kPi / 18.0); }
// eq. 4.4: ±1° flutter of the inner wing.
double descent_arm1_sweep(double phi) { return (kPi / 180.0) * fast::sin(wrap(phi)); }
// eq. 4.5: −5° and +2° flutter of the hand wing.
double descent_arm2_sweep(double phi) { return split_sine(phi, -kPi / 36.0, -kPi / 90.0); }

WingAngles keyframe_angles(double phi) {
  // Two keys an animator would set: wings up (+35°, hand +15°) at φ = 0 and
  // wings down (−45°, hand −25°) at φ = π, eased by a cosine in between.
  constexpr double kDeg = kPi / 180.0;
  const double down = 0.5 * (1.0 - fast::cos(wrap(phi)));
  WingAngles a;
  a.arm1_flap = (35.0 + (-45.0 - 35.0) * down) * kDeg;
  a.arm2_flap = (15.0 + (-25.0 - 15.0) * down) * kDeg;
  return a;
}

WingAngles wing_angles(Mode mode, double phi) {
  WingAngles a;
  switch (mode) {
    case Mode::Level:
      a.arm1_flap = level_arm1_flap(phi);
      a.arm2_flap = level_arm2_flap(phi);
      break;
    case Mode::Ascent:
      a.arm1_flap = ascent_arm1_flap(phi);
      a.arm2_flap = ascent_arm2_flap(phi);
      break;
    case Mode::Descent:
      a.arm1_sweep = descent_arm1_sweep(phi);
      a.arm2_sweep = descent_arm2_sweep(phi);
      break;
    case Mode::Keyframe: a = keyframe_angles(phi); break;
  }
  return a;
}

glm::dquat axis_rotation(double angle, const glm::dvec3& axis) {
  // As glm::angleAxis. A zero angle (a level wing's sweep, a descending
  // wing's flap, straight level flight's climb and bank) needs no sine.
  if (angle == 0) return {1.0, axis * (angle * 0.5)};
  double s, c;
  fast::sincos(angle * 0.5, s, c);
  return {c, axis * s};
}

glm::dquat joint_rotation(double flap, double sweep, bool left) {
  // Left wing along +X: flap is a rotation about +Z (positive lifts the tip),
  // sweep about +Y by −sweep (positive brings the tip forward, +Z). The right
  // wing is the mirror image: both angles change sign.
  const double s = left ? 1.0 : -1.0;
  const glm::dquat q_flap = axis_rotation(s * flap, glm::dvec3(0, 0, 1));
  const glm::dquat q_sweep = axis_rotation(-s * sweep, glm::dvec3(0, 1, 0));
  return q_sweep * q_flap;
}

void decompose_joint(const glm::dquat& q, double& flap, double& sweep) {
  // The wing's span axis after q is (cos f cos s, sin f, cos f sin s).
  const glm::dvec3 d = q * glm::dvec3(1, 0, 0);
  flap = fast::asin(std::clamp(d.y, -1.0, 1.0));
  sweep = fast::atan2(d.z, d.x);
}

glm::dquat nlerp(const glm::dquat& qa, glm::dquat qb, double alpha) {
  // (fix) take the short way round: q and −q are the same rotation.
  if (glm::dot(qa, qb) < 0) qb = -qb;
  const glm::dquat q = qa * (1.0 - alpha) + qb * alpha;
  const double n = glm::length(q);
  return n > 0 ? q / n : qa;
}

double blend_rate_per_frame(Mode target) {
  switch (target) {
    case Mode::Level: return 0.016;
    case Mode::Ascent: return 0.036;
    case Mode::Descent: return 0.032;
    case Mode::Keyframe: return 1.0;
  }
  return 1.0;
}

}  // namespace wingbeat::motion
