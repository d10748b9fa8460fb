#include "geometry/wing_planform.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "util/angles.h"

namespace wingbeat::geometry {
namespace {

constexpr float kDeg = util::kRadPerDegF;

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

float lerp(float a, float b, float t) {
  return a + (b - a) * t;
}

// The hand wing of a broad-winged bird ends just outside its finger roots.
constexpr float kSlottedHandEnd = 0.66f;
// …and starts rounding off here, its trailing edge curving forward.
constexpr float kSlottedHandRound = 0.42f;
// Squared fraction of the wrist's thickness left at the tip, for its cap.
constexpr float kTipThickness = 0.06f;
// Integration steps for the planform area: plenty for a smooth outline.
constexpr int kAreaSteps = 2000;

}  // namespace

Planform::Planform(const BirdLook& look, const motion::Rig& rig, double span_m, double aspect_ratio)
    : look_(look),
      arm1_(static_cast<float>(rig.arm1_length)),
      arm2_(static_cast<float>(rig.arm2_length)) {
  if (look.group == motion::WingGroup::BroadSlotted) {
    finger_count_ = std::max(look.fingers, 1);
    fingers_ = {0.36f, 0.08f, 0.76f, 0.19f, 8.0f, -22.0f};
  }
  // Area per unit root chord, by the midpoint rule; then scale to the target.
  const float x_end = arm1_ + hand_end() * arm2_;
  double wing = 0;
  for (int i = 0; i < kAreaSteps; ++i) {
    const float X = (static_cast<float>(i) + 0.5f) / kAreaSteps * x_end;
    wing += unit_station(X).chord();
  }
  wing *= x_end / kAreaSteps;
  const double shoulder_x = rig.pivot[motion::index(motion::Part::LeftArm1)].x;
  const double unit_area = 2 * wing + 2 * shoulder_x * unit_station(0).chord() + finger_area_unit();
  const double target = span_m * span_m / aspect_ratio;
  c0_ = static_cast<float>(target / unit_area);
  // A shear along the chord changes no chord, so the area above holds.
  if (look.group != motion::WingGroup::BroadSlotted) {
    const WingStation tip = station(span());
    tip_shift_ = 0.5f * (tip.le + tip.te);
  }
}

float Planform::hand_end() const {
  return look_.group == motion::WingGroup::BroadSlotted ? kSlottedHandEnd : 1.0f;
}

float Planform::finger_tip(int i) const {
  // Middle fingers longest, the outer (leading) and inner ones shorter: the
  // rounded tip of a soaring buzzard's spread hand.
  const float mid = 0.45f * static_cast<float>(finger_count_ - 1);
  const float d = (static_cast<float>(i) - mid) / std::max(mid, 1.0f);
  return 1.0f - 0.07f * d * d;
}

float Planform::finger_angle_deg(int i) const {
  const float t =
      finger_count_ > 1 ? static_cast<float>(i) / static_cast<float>(finger_count_ - 1) : 0;
  return lerp(fingers_.first_angle_deg, fingers_.last_angle_deg, t);
}

float Planform::finger_length(int i) const {
  const float cos_a = std::cos(finger_angle_deg(i) * kDeg);
  return (finger_tip(i) - fingers_.root_u) * arm2_ / cos_a;
}

float Planform::finger_root_width() const {
  return fingers_.root_width * station(arm1_ + fingers_.root_u * arm2_).chord();
}

float Planform::finger_profile(float s) {
  return (1 - 0.2f * s) * std::max(0.3f, std::sqrt(std::max(0.0f, 1 - std::pow(s, 4.0f))));
}

WingStation Planform::unit_station(float X) const {
  X = std::max(X, 0.0f);  // the buried root keeps the shoulder's section
  // More of the root chord ahead of the shoulder than of the wrist's chord
  // ahead of the wrist: the root's trailing edge then stays where the body
  // is still deep enough to bury it.
  const float h = look_.hinge_fraction + look_.root_hinge_shift * std::max(0.0f, 1 - X / arm1_);
  const float eta = X / span();
  const float u = (X - arm1_) / arm2_;  // < 0 on the arm wing
  float c = 1, le = h;
  float thickness = 0;
  switch (look_.group) {
    case motion::WingGroup::Elliptical: {
      // Elliptical outline over the whole wing: both edges curve in towards a
      // rounded tip, the leading edge more (real wings keep a straight-ish
      // trailing edge of secondaries).
      c = std::max(0.12f, std::sqrt(std::max(0.0f, 1 - std::pow(eta, 2.5f))));
      le = h - 0.6f * (1 - c);
      break;
    }
    case motion::WingGroup::LongNarrow: {
      // Near-constant arm chord, then a hand tapering to a point.
      const float cw = 0.88f;
      if (u <= 0) {
        c = 1 - 0.12f * X / arm1_;
      } else {
        c = cw * std::max(0.05f, std::pow(std::max(0.0f, 1 - std::pow(u, 1.5f)), 0.75f));
      }
      le = h * c;
      break;
    }
    case motion::WingGroup::BroadSlotted: {
      // Broad and nearly rectangular, the trailing edge bulging a little
      // along the secondaries and curving forward where the fingers begin,
      // under a straight leading edge.
      const float straight = u <= 0 ? 1 - 0.04f * X / arm1_ : 0.96f * (1 - 0.08f * u);
      c = straight;
      if (u <= 0) {
        const float s = std::sin(std::numbers::pi_v<float> * X / arm1_);
        c *= 1 + 0.08f * s * s;
      } else if (u > kSlottedHandRound) {
        const float e = (u - kSlottedHandRound) / (kSlottedHandEnd - kSlottedHandRound);
        c *= 1 - 0.35f * e * e;
      }
      le = h * straight;
      break;
    }
  }
  if (u <= 0) {
    thickness = lerp(look_.root_thickness, look_.wrist_thickness, X / arm1_);
  } else {
    // Thinning towards the tip, where a round cap closes the wing.
    float end = std::sqrt(std::max(kTipThickness, 1 - std::pow(u, 6.0f)));
    if (look_.group == motion::WingGroup::BroadSlotted) {
      // The hand's own surface thins out where the fingers take over.
      const float e = (u - kSlottedHandRound) / (kSlottedHandEnd - kSlottedHandRound);
      end = u <= kSlottedHandRound ? 1.0f : std::sqrt(std::max(kTipThickness, 1 - e * e));
    }
    thickness = look_.wrist_thickness * (1 - 0.3f * u) * end;
  }
  // The camber fades to nothing at both joints: there the section is
  // symmetric about the hinge line, so at the wrist the round caps of the two
  // arms are the same discs whatever the angle between them, and at the
  // shoulder the root turns about its own middle and stays inside the body.
  const float fade =
      smoothstep(0.0f, 0.12f, std::abs(X - arm1_) / span()) * smoothstep(0.0f, 0.12f, X / span());
  const float camber = u <= 0 ? look_.arm_camber * fade : look_.hand_camber * fade * (1 - 0.6f * u);
  return {le, le - c, thickness * c, camber * c};
}

WingStation Planform::station(float X) const {
  WingStation s = unit_station(X);
  s.le *= c0_;
  s.te *= c0_;
  s.half_thickness *= c0_;
  s.camber *= c0_;
  if (look_.group == motion::WingGroup::LongNarrow && X > arm1_) {
    // The hand of a long narrow wing is swept back from the wrist.
    const float u = std::min((X - arm1_) / arm2_, 1.0f);
    const float back = std::tan(look_.hand_sweep_deg * kDeg) * arm2_ * std::pow(u, 1.4f);
    s.le -= back;
    s.te -= back;
  }
  if (X > arm1_) {
    // The hand is sheared until its tip lies on the hinge line: zero at the
    // wrist (whose caps must match the arm wing's) and flat there too — a
    // smoothstep, so the hand's outline leaves the wrist in the arm wing's
    // direction and a swept hand opens no gap at the joint — reaching the
    // whole shift at the tip.
    const float u = std::min((X - arm1_) / arm2_, 1.0f);
    const float w = u * u * (3 - 2 * u);
    s.le -= tip_shift_ * w;
    s.te -= tip_shift_ * w;
  }
  return s;
}

float Planform::finger_area_unit() const {
  if (finger_count_ == 0) return 0;
  const float root_x = arm1_ + fingers_.root_u * arm2_;
  const float hand_x = arm1_ + hand_end() * arm2_;
  const float root_width = fingers_.root_width * unit_station(root_x).chord();
  double area = 0;
  for (int i = 0; i < finger_count_; ++i) {
    const float cos_a = std::cos(finger_angle_deg(i) * kDeg);
    const float length = finger_length(i);
    for (int k = 0; k < kAreaSteps; ++k) {
      const float s = (static_cast<float>(k) + 0.5f) / kAreaSteps;
      if (root_x + s * length * cos_a < hand_x) continue;  // overlaps the hand's own area
      area += root_width * finger_profile(s) * length / kAreaSteps;
    }
  }
  return static_cast<float>(2 * area);
}

}  // namespace wingbeat::geometry
