#include "motion/wingbeat.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motion/fast_math.h"
#include "motion/names.h"
#include "util/angles.h"

namespace wingbeat::motion {
namespace {

constexpr double kPi = std::numbers::pi;

// A sine whose amplitude differs between the down- and up-stroke halves, the
// shape shared by eqs. 4.2, 4.3 and 4.5; p in [0, 2π), sin_p its sine.
double split_sine(double p, double sin_p, double first_half, double second_half) {
  return (p < kPi ? first_half : second_half) * sin_p;
}

// The equations on a wrapped phase p with its sine (or cosine) given.
// eq. 4.2, g(φ): down to −60°, up to +30°.
double g_of(double p, double sin_p) {
  return split_sine(p, sin_p, -kPi / 3.0, -kPi / 6.0);
}
// eq. 4.3, h(φ): −80° and +50°.
double h_of(double p, double sin_p) {
  return split_sine(p, sin_p, -4.0 * kPi / 9.0, -5.0 * kPi / 18.0);
}
// eq. 4.4: ±1° flutter of the inner wing.
double arm1_flutter(double sin_p) {
  return util::kRadPerDeg * sin_p;
}
// eq. 4.5: −5° and +2° flutter of the hand wing.
double arm2_flutter(double p, double sin_p) {
  return split_sine(p, sin_p, -kPi / 36.0, -kPi / 90.0);
}

}  // namespace

constexpr NameTable<Mode, 4> kModeNames = {{{Mode::Level, "level"},
                                            {Mode::Ascent, "ascent"},
                                            {Mode::Descent, "descent"},
                                            {Mode::Keyframe, "keyframe"}}};

std::string_view mode_name(Mode mode) {
  return name_in(kModeNames, mode);
}

std::optional<Mode> parse_mode(std::string_view name) {
  return parse_in(kModeNames, name);
}

// eq. 4.1, the trapezoid. (fix) the last piece's slope is +2/3, not −2/3.
double level_arm1_flap(double phi) {
  const double p = util::wrap_turn(phi);
  if (p < kPi / 2) return 0.0;
  if (p < kPi) return -(2.0 / 3.0) * p + kPi / 3.0;
  if (p < 3 * kPi / 2) return -kPi / 3.0;
  return (2.0 / 3.0) * p - (4.0 / 3.0) * kPi;
}

double level_arm2_flap(double phi) {
  const double p = util::wrap_turn(phi);
  return g_of(p, fast::sin(p));
}
double ascent_arm1_flap(double phi) {
  return level_arm2_flap(phi);
}
double ascent_arm2_flap(double phi) {
  const double p = util::wrap_turn(phi);
  return h_of(p, fast::sin(p));
}
double descent_arm1_sweep(double phi) {
  return arm1_flutter(fast::sin(util::wrap_turn(phi)));
}
double descent_arm2_sweep(double phi) {
  const double p = util::wrap_turn(phi);
  return arm2_flutter(p, fast::sin(p));
}

namespace {
// The keyframe baseline on a wrapped phase, given its cosine.
WingAngles keyframe_of(double cos_p) {
  // Two keys an animator would set: wings up (+35°, hand +15°) at φ = 0 and
  // wings down (−45°, hand −25°) at φ = π, eased by a cosine in between.
  constexpr double kDeg = util::kRadPerDeg;
  const double down = 0.5 * (1.0 - cos_p);
  WingAngles a;
  a.arm1_flap = (35.0 + (-45.0 - 35.0) * down) * kDeg;
  a.arm2_flap = (15.0 + (-25.0 - 15.0) * down) * kDeg;
  return a;
}
}  // namespace

WingAngles wing_angles(Mode mode, double phi, double sin_phi, double cos_phi) {
  WingAngles a;
  switch (mode) {
    case Mode::Level:
      a.arm1_flap = level_arm1_flap(phi);  // eq. 4.1
      a.arm2_flap = g_of(phi, sin_phi);    // eq. 4.2
      break;
    case Mode::Ascent:
      a.arm1_flap = g_of(phi, sin_phi);  // eq. 4.2
      a.arm2_flap = h_of(phi, sin_phi);  // eq. 4.3
      break;
    case Mode::Descent:
      a.arm1_sweep = arm1_flutter(sin_phi);       // eq. 4.4
      a.arm2_sweep = arm2_flutter(phi, sin_phi);  // eq. 4.5
      break;
    case Mode::Keyframe:
      a = keyframe_of(cos_phi);
      break;
  }
  return a;
}

WingAngles wing_angles(Mode mode, double phi) {
  const double p = util::wrap_turn(phi);
  double s, c;
  fast::sincos(p, s, c);
  return wing_angles(mode, p, s, c);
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
    case Mode::Level:
      return 0.016;
    case Mode::Ascent:
      return 0.036;
    case Mode::Descent:
      return 0.032;
    case Mode::Keyframe:
      return 1.0;
  }
  return 1.0;
}

}  // namespace wingbeat::motion
