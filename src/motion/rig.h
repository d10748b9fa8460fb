// The bird rig of paper §4.2 (spec §2): seven rigid parts, Body the root.
#pragma once

#include <array>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <string_view>

namespace wingbeat::motion {

enum class Part : int { Body = 0, Head, Tail, LeftArm1, LeftArm2, RightArm1, RightArm2 };
inline constexpr int kPartCount = 7;
inline constexpr std::array<Part, kPartCount> kParts = {
    Part::Body,     Part::Head,      Part::Tail,     Part::LeftArm1,
    Part::LeftArm2, Part::RightArm1, Part::RightArm2};

std::string_view part_name(Part part);
// Body is its own parent (the root).
Part part_parent(Part part);
inline int index(Part part) { return static_cast<int>(part); }

// Where each part's pivot sits in its parent's frame, in metres, bird-local
// axes (spec §1: +Z forward, +Y up, +X the bird's left). Body's pivot is the
// body origin (roughly the centre of mass). A wing part extends from its pivot
// along +X (left) or -X (right); `arm1_length` reaches the wrist, `arm2_length`
// the wingtip.
struct Rig {
  std::array<glm::dvec3, kPartCount> pivot{};
  double arm1_length = 0;
  double arm2_length = 0;
  double body_length = 0;  // beak tip to tail tip, for meshes and framing
  double body_radius = 0;  // half the body's width at the shoulders
};

// Builds the rig for a bird of the given span with the proportions of its
// wing group (shoulder offset, inner/hand wing split).
Rig make_rig(double span_m, double body_length_m, double hand_wing_fraction);

// A rigid transform: x_world = rotation * x_local + translation.
struct RigidTransform {
  glm::dquat rotation{1, 0, 0, 0};
  glm::dvec3 translation{0};
  glm::dvec3 apply(const glm::dvec3& p) const { return rotation * p + translation; }
  RigidTransform operator*(const RigidTransform& child) const {
    return {rotation * child.rotation, rotation * child.translation + translation};
  }
};

}  // namespace wingbeat::motion
