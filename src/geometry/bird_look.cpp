#include "geometry/bird_look.h"

#include <string_view>

namespace wingbeat::geometry {
namespace {

BirdLook sparrow() {
  BirdLook l;
  l.plumage = PlumageKind::Sparrow;
  l.group = motion::WingGroup::Elliptical;
  l.root_thickness = 0.05f;
  l.head_radius = 0.72f;  // small birds have big heads
  l.beak_length = 0.06f;
  l.beak_depth = 0.42f;  // a seed-eater's stout cone
  l.tail_length = 0.26f;
  l.tail_root_width = 0.45f;
  l.tail_tip_width = 0.85f;
  l.tail_round = -0.05f;  // slightly notched
  return l;
}

BirdLook pigeon() {
  BirdLook l;
  l.plumage = PlumageKind::Pigeon;
  l.group = motion::WingGroup::Elliptical;
  l.head_radius = 0.52f;
  l.beak_length = 0.055f;
  l.beak_depth = 0.22f;
  l.tail_length = 0.26f;
  l.tail_root_width = 0.45f;
  l.tail_tip_width = 0.85f;
  l.tail_round = 0.06f;
  return l;
}

BirdLook gull() {
  BirdLook l;
  l.plumage = PlumageKind::Gull;
  l.group = motion::WingGroup::LongNarrow;
  l.root_thickness = 0.05f;
  l.wrist_thickness = 0.045f;
  l.hand_sweep_deg = 14;
  l.head_radius = 0.52f;
  l.beak_length = 0.09f;
  l.beak_depth = 0.32f;
  l.beak_hook = 0.08f;
  l.tail_length = 0.2f;
  l.tail_root_width = 0.5f;
  l.tail_tip_width = 0.9f;
  l.tail_round = 0.02f;  // square
  return l;
}

BirdLook albatross() {
  BirdLook l = gull();
  l.plumage = PlumageKind::Albatross;
  l.hand_sweep_deg = 10;
  l.head_radius = 0.48f;
  l.beak_length = 0.12f;
  l.beak_depth = 0.34f;
  l.beak_hook = 0.12f;
  l.tail_length = 0.15f;  // short
  l.tail_root_width = 0.4f;
  l.tail_tip_width = 0.55f;
  l.tail_round = 0.12f;
  return l;
}

BirdLook buzzard() {
  BirdLook l;
  l.plumage = PlumageKind::Buzzard;
  l.group = motion::WingGroup::BroadSlotted;
  l.root_thickness = 0.045f;
  l.wrist_thickness = 0.04f;
  l.arm_camber = 0.055f;
  l.hand_camber = 0.04f;
  l.fingers = 6;
  l.head_radius = 0.68f;
  l.beak_length = 0.045f;
  l.beak_depth = 0.34f;
  l.beak_hook = 0.3f;  // raptor's hook
  l.tail_length = 0.24f;
  l.tail_root_width = 0.45f;
  l.tail_tip_width = 1.05f;  // broad fan
  l.tail_round = 0.16f;      // rounded end
  return l;
}

}  // namespace

BirdLook look_for(const motion::Species& species) {
  const std::string_view name = species.name;
  if (name.starts_with("sparrow")) return sparrow();
  if (name.starts_with("pigeon")) return pigeon();
  if (name.starts_with("gull")) return gull();
  if (name.starts_with("albatross")) return albatross();
  if (name.starts_with("buzzard")) return buzzard();
  switch (species.group) {
    case motion::WingGroup::Elliptical:
      return pigeon();
    case motion::WingGroup::LongNarrow:
      return gull();
    case motion::WingGroup::BroadSlotted:
      return buzzard();
  }
  return pigeon();
}

}  // namespace wingbeat::geometry
