// What a planned flight does that its scene may not mean, found once after
// planning so the commands can warn (docs/scene-format.md, "Warnings"): a
// bird that runs off its route before the clip ends, a turn tighter than the
// species can bank for, a route under the ground. Each is sampled at the
// clip's frames: what the clip shows.
#pragma once

#include <optional>

#include "motion/flight.h"

namespace wingbeat::motion {

// A natural or keyframe bird reaches the end of its route at `time_s` and
// flies straight on (timing.h) for `seconds_past`, `metres_past`, until the
// clip's last frame.
struct RouteOverrun {
  double time_s = 0, seconds_past = 0, metres_past = 0;
};
std::optional<RouteOverrun> route_overrun(const Flight& flight);

// The natural model's coordinated turn needs more bank than the species'
// max_bank, which caps it (attitude.cpp): the frames from `from_s` to
// `to_s`, and the worst, at `peak_s` in route segment `segment` (0-based).
struct BankShortfall {
  double from_s = 0, to_s = 0, peak_s = 0;
  int segment = 0;
  double needed_rad = 0, limit_rad = 0;
};
std::optional<BankShortfall> bank_shortfall(const Flight& flight);

// The natural model's route climbs more steeply than the species'
// max_climb, which the body takes instead (flight.cpp): the frames from
// `from_s` to `to_s`, the steepest at `peak_s` in route segment `segment`.
struct ClimbExcess {
  double from_s = 0, to_s = 0, peak_s = 0;
  int segment = 0;
  double climb_rad = 0, limit_rad = 0;
};
std::optional<ClimbExcess> climb_excess(const Flight& flight);

// The tightest turn a species flies at `speed_mps` at its max_bank: the
// coordinated turn's r = U² / (g·tan bank) (spec §6).
double tightest_turn_m(const Species& species, double speed_mps);

// The bird's body is below the ground plane at `ground_y`: from `from_s` to
// `to_s`, deepest `depth_m` at `deepest_s` in route segment `segment`.
struct BelowGround {
  double from_s = 0, to_s = 0, deepest_s = 0;
  int segment = 0;
  double depth_m = 0;
};
std::optional<BelowGround> below_ground(const Flight& flight, double ground_y);

}  // namespace wingbeat::motion
