#include "motion/rig.h"

#include <algorithm>

namespace wingbeat::motion {

std::string_view part_name(Part part) {
  switch (part) {
    case Part::Body: return "Body";
    case Part::Head: return "Head";
    case Part::Tail: return "Tail";
    case Part::LeftArm1: return "LeftArm1";
    case Part::LeftArm2: return "LeftArm2";
    case Part::RightArm1: return "RightArm1";
    case Part::RightArm2: return "RightArm2";
  }
  return "?";
}

Part part_parent(Part part) {
  switch (part) {
    case Part::LeftArm2: return Part::LeftArm1;
    case Part::RightArm2: return Part::RightArm1;
    default: return Part::Body;
  }
}

Rig make_rig(double span_m, double body_length_m, double hand_wing_fraction) {
  Rig rig;
  rig.body_length = body_length_m;
  rig.body_radius = 0.13 * body_length_m;
  // Shoulders sit on the back, slightly ahead of the centre of mass, a little
  // inside the body's outline so the wing root is covered by the body.
  const double shoulder_x = 0.8 * rig.body_radius;
  const glm::dvec3 shoulder{shoulder_x, 0.45 * rig.body_radius, 0.08 * body_length_m};
  const double wing = std::max(span_m / 2 - shoulder_x, 1e-3);
  rig.arm2_length = wing * std::clamp(hand_wing_fraction, 0.1, 0.9);
  rig.arm1_length = wing - rig.arm2_length;
  rig.pivot[index(Part::Body)] = {0, 0, 0};
  rig.pivot[index(Part::Head)] = {0, 0.35 * rig.body_radius, 0.30 * body_length_m};  // neck
  rig.pivot[index(Part::Tail)] = {0, 0.1 * rig.body_radius, -0.28 * body_length_m};  // rump
  rig.pivot[index(Part::LeftArm1)] = shoulder;
  rig.pivot[index(Part::RightArm1)] = {-shoulder.x, shoulder.y, shoulder.z};
  rig.pivot[index(Part::LeftArm2)] = {rig.arm1_length, 0, 0};  // wrist, in Arm1's frame
  rig.pivot[index(Part::RightArm2)] = {-rig.arm1_length, 0, 0};
  return rig;
}

}  // namespace wingbeat::motion
