// Intermittent flight (issue 14, docs/motion-beyond.md): plan() lays out the
// bouts of flapping and the holds between them once — glides (flap-glide),
// folded bounds (bound) or soaring (soar) — and pose() reads the hold's
// weight and, for bounding, the body's ballistic arc from them.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

namespace wingbeat::motion {

struct Flight;

// One switch: from `start` (seconds) the wings blend towards the held pose
// (`glide`: glide, fold or soar) or back to flapping, from the weight
// `source` shown then, at `rate` per second (spec §7's natural rates:
// towards descent / level).
struct GlideEvent {
  double start = 0;
  bool glide = false;
  double source = 0;
  double rate = 0;
};

// One piece of a bounding bird's vertical offset from its route (metres):
// over [start, end], y = h0 + v0·s + ½·a·s² + c·(3s²T − 2s³)/T², s = t −
// start, T = end − start. A bound is a ballistic arc (a = −g, c = 0); the
// flapping between two bounds turns the fall back into the next rise, its c
// bringing the body back to the route's height at the next bound.
struct ArcPiece {
  double start = 0, end = 0, h0 = 0, v0 = 0, a = 0, c = 0;
};

// The flight's glides: empty unless the natural model flies a flap-glide
// style on a route. Glides start only where the route is level or descending
// for the whole glide and its blend back; bout lengths come from a
// generator seeded by `seed`.
std::vector<GlideEvent> plan_glides(const Flight& flight, std::uint64_t seed);

// Bounding: bursts of a few beats, then the wings folded for whole beats
// (the blends at spec §7's rates per 1/60 of a beat), more bounding the
// faster the bird flies.
std::vector<GlideEvent> plan_bounds(const Flight& flight, std::uint64_t seed);
// The bounds' ballistic arcs and the flapping between them.
std::vector<ArcPiece> plan_arcs(const std::vector<GlideEvent>& bounds);

// Soaring: the wings held out from the start; beats only where the route
// climbs, a few at a time.
std::vector<GlideEvent> plan_soaring(const Flight& flight, std::uint64_t seed);

enum class FlightStyle;
// Fills flight.glides (and hold_style, glide_arm1_flap, arcs) for a natural
// bird on a route flying `style` (flap-glide, bound or soar); flap and
// auto leave them empty. Each bird's bouts are seeded by its scene seed, its
// phase offset and its route's start, so no two birds switch in step.
void plan_holds(Flight& flight, FlightStyle style);

// The glide weight at `time` (0 flapping, 1 the held pose) and whether the
// bird is holding (a hold event in force, its blend in included).
inline double glide_weight(std::span<const GlideEvent> events, double time, bool& gliding) {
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

// The vertical offset of the arcs at `time` (0 outside them).
inline double arc_offset(std::span<const ArcPiece> arcs, double time) {
  const auto it = std::upper_bound(arcs.begin(), arcs.end(), time,
                                   [](double t, const ArcPiece& p) { return t < p.start; });
  if (it == arcs.begin()) return 0;
  const ArcPiece& p = *(it - 1);
  if (time > p.end) return 0;
  const double s = time - p.start, T = p.end - p.start;
  return p.h0 + p.v0 * s + 0.5 * p.a * s * s + p.c * (3 * s * s * T - 2 * s * s * s) / (T * T);
}

}  // namespace wingbeat::motion
