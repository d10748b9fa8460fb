// The wing's outline and section along the span, per wing group (paper §2.1):
// elliptical with a rounded tip, long and narrow with a swept pointed hand,
// or broad with a hand that ends in separated fingers.
#pragma once

#include "geometry/bird_look.h"

namespace wingbeat::geometry {

// One spanwise station, in the arm's frame: chord along z (leading edge at
// `le`, trailing edge at `te`, both measured from the hinge line z = 0).
struct WingStation {
  float le = 0, te = 0;
  float half_thickness = 0;
  float camber = 0;
  float chord() const { return le - te; }
};

struct FingerLayout {
  float root_u = 0;                 // on the hand wing, fraction of arm2_length
  float first_xi = 0, last_xi = 0;  // chord fractions of the first and last finger's root
  float root_width = 0;             // of the hand's chord at the root
  float first_angle_deg = 0, last_angle_deg = 0;  // > 0 points forward
};

class Planform {
 public:
  // Scales the chord so that span² / (both wings + the body strip between the
  // shoulders) matches the species' aspect ratio.
  Planform(const BirdLook& look, const motion::Rig& rig, double span_m, double aspect_ratio);

  // X is the distance along the span from the shoulder (0) to the tip
  // (arm1 + arm2); X < 0 is the root buried in the body. The tip's section
  // is centred on the hinge line, at the rig's wingtip (arm2, 0, 0 in the
  // hand's frame), the point `wingbeat motion` records as tip_l/tip_r: the
  // mesh's outermost point is the record's wingtip. Not for a hand that ends
  // in separated fingers, whose tips fan out around it.
  WingStation station(float X) const;

  float arm1() const { return arm1_; }
  float arm2() const { return arm2_; }
  float span() const { return arm1_ + arm2_; }  // one wing, shoulder to tip
  float root_chord() const { return c0_; }
  // Where the hand wing's own surface ends, as a fraction of arm2 (1 unless
  // fingers carry the tip).
  float hand_end() const;
  const FingerLayout& fingers() const { return fingers_; }
  int finger_count() const { return finger_count_; }
  // One finger's outer tip reaches this far along arm2 (fraction of arm2).
  float finger_tip(int i) const;
  float finger_angle_deg(int i) const;
  float finger_length(int i) const;  // root to tip along the finger's axis
  float finger_root_width() const;
  // Width along a finger, s = 0 root … 1 tip, relative to the root width: an
  // emarginated primary narrows outward and ends round.
  static float finger_profile(float s);

 private:
  WingStation unit_station(float X) const;  // for a root chord of 1
  float finger_area_unit() const;           // both wings' fingers outside the hand, root chord 1

  BirdLook look_;
  float arm1_ = 0, arm2_ = 0, c0_ = 1;
  // How far back of the hinge line the tip's mid-chord would lie (the hand's
  // sweep, the elliptical outline's curve); station() shears the hand
  // forward by tip_shift_ · u, so the tip sits on the rig's wrist-tip line.
  float tip_shift_ = 0;
  int finger_count_ = 0;
  FingerLayout fingers_;
};

}  // namespace wingbeat::geometry
