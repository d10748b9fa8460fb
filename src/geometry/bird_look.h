// What makes each preset look like its species beyond the rig's numbers:
// section shape, head, beak and tail proportions, and which plumage to paint.
#pragma once

#include "motion/species.h"

namespace wingbeat::geometry {

enum class PlumageKind { Sparrow, Pigeon, Gull, Albatross, Buzzard };

struct BirdLook {
  PlumageKind plumage = PlumageKind::Pigeon;
  motion::WingGroup group = motion::WingGroup::Elliptical;

  // Wing section; thickness and camber are fractions of the local chord.
  // Fraction of the wrist's chord ahead of the hinge line. The motion core
  // sweeps the hand up to 5° back and 2° forward; with the hinge this far
  // back the two edges of the wrist open by the same least amount.
  float hinge_fraction = 0.29f;
  float root_hinge_shift = 0.1f;  // added at the shoulder, fading out to the wrist
  float root_thickness = 0.045f, wrist_thickness = 0.04f;  // half-thickness
  float arm_camber = 0.05f, hand_camber = 0.035f;
  float hand_sweep_deg = 0;  // leading-edge sweep of the hand wing
  int fingers = 0;           // separated primaries (BroadSlotted)

  // Head, relative to rig.body_radius (radii) and rig.body_length (lengths).
  float head_radius = 0.45f;
  float beak_length = 0.08f;
  float beak_depth = 0.35f;  // base half-height, relative to the head radius
  float beak_hook = 0.0f;    // tip droop, relative to the beak length

  // Tail fan.
  float tail_length = 0.22f;                             // of the body length, from the rump pivot
  float tail_root_width = 0.45f, tail_tip_width = 0.7f;  // half-widths, of body_radius
  float tail_round = 0.0f;  // centre feathers longer than the outer (<0: notched), of tail_length
};

// The preset of that name, or a custom bird's base preset (its name starts
// with the preset's), else the group's typical bird.
BirdLook look_for(const motion::Species& species);

}  // namespace wingbeat::geometry
