// Flap–gliding (issue 14, docs/motion-beyond.md): plan() lays out the bouts of
// flapping and the glides once; pose() reads the glide weight from them.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace wingbeat::motion {

struct Flight;

// One switch: from `start` (seconds) the wings blend towards the glide pose
// (`glide`) or back to flapping, from the weight `source` shown then, at
// `rate` per second (spec §7's natural rates: towards descent / level).
struct GlideEvent {
  double start = 0;
  bool glide = false;
  double source = 0;
  double rate = 0;
};

// The flight's glides: empty unless the natural model flies a flap-glide
// style on a route. Glides start only where the route is level or descending
// for the whole glide and its blend back; bout lengths come from a
// generator seeded by `seed`.
std::vector<GlideEvent> plan_glides(const Flight& flight, std::uint64_t seed);

// The glide weight at `time` (0 flapping, 1 the glide pose) and whether the
// bird is gliding (a glide event in force, its blend in included).
inline double glide_weight(const std::vector<GlideEvent>& events, double time, bool& gliding) {
  const auto it = std::upper_bound(events.begin(), events.end(), time,
                                   [](double t, const GlideEvent& e) { return t < e.start; });
  if (it == events.begin()) {
    gliding = false;
    return 0;
  }
  const GlideEvent& e = *(it - 1);
  gliding = e.glide;
  const double moved = e.rate * (time - e.start);
  return e.glide ? std::min(1.0, e.source + moved) : std::max(0.0, e.source - moved);
}

}  // namespace wingbeat::motion
