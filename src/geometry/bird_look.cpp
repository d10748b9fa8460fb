#include "geometry/bird_look.h"

#include <string_view>

namespace wingbeat::geometry {
namespace {

// Each preset as the fields where it departs from BirdLook's defaults.
BirdLook sparrow() {
  return {.plumage = PlumageKind::Sparrow,
          .group = motion::WingGroup::Elliptical,
          .root_thickness = 0.05f,
          .head_radius = 0.72f,  // small birds have big heads
          .beak_length = 0.06f,
          .beak_depth = 0.42f,  // a seed-eater's stout cone
          .tail_length = 0.26f,
          .tail_root_width = 0.45f,
          .tail_tip_width = 0.85f,
          .tail_round = -0.05f};  // slightly notched
}

BirdLook pigeon() {
  return {.plumage = PlumageKind::Pigeon,
          .group = motion::WingGroup::Elliptical,
          .head_radius = 0.52f,
          .beak_length = 0.055f,
          .beak_depth = 0.22f,
          .tail_length = 0.26f,
          .tail_root_width = 0.45f,
          .tail_tip_width = 0.85f,
          .tail_round = 0.06f};
}

BirdLook gull() {
  return {.plumage = PlumageKind::Gull,
          .group = motion::WingGroup::LongNarrow,
          .root_thickness = 0.05f,
          .wrist_thickness = 0.045f,
          .hand_sweep_deg = 14,
          .head_radius = 0.52f,
          .beak_length = 0.09f,
          .beak_depth = 0.32f,
          .beak_hook = 0.08f,
          .tail_length = 0.2f,
          .tail_root_width = 0.5f,
          .tail_tip_width = 0.9f,
          .tail_round = 0.02f};  // square
}

// The gull's wing section, with its own head, beak and tail.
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
  return {.plumage = PlumageKind::Buzzard,
          .group = motion::WingGroup::BroadSlotted,
          .root_thickness = 0.045f,
          .wrist_thickness = 0.04f,
          .arm_camber = 0.055f,
          .hand_camber = 0.04f,
          .fingers = 6,
          .head_radius = 0.68f,
          .beak_length = 0.045f,
          .beak_depth = 0.34f,
          .beak_hook = 0.3f,  // raptor's hook
          .tail_length = 0.24f,
          .tail_root_width = 0.45f,
          .tail_tip_width = 1.05f,  // broad fan
          .tail_round = 0.16f};     // rounded end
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
