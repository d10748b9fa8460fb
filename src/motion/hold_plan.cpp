// Bounding and soaring (issue 14, docs/motion-beyond.md): the holds of
// glide_plan.h for the two styles that are not flap-gliding.
#include <algorithm>
#include <bit>
#include <cmath>

#include "motion/glide_plan.h"
#include "motion/mode_choice.h"
#include "motion/plan_beats.h"

namespace wingbeat::motion {
namespace {

// Bounding (docs/motion-beyond.md), in wing beats: a burst of flapping and
// then the wings folded (blend in and held) — Tobalske, Peacock & Dial 1999:
// bursts of a few beats, bounds of a fraction of a second. Faster flight
// bounds more (Tobalske 1995): one beat fewer in a burst from 1.3 × cruise,
// one more folded beat from cruise and from 1.3 × cruise.
constexpr int kBurstBeats[2] = {3, 5};
constexpr int kBoundBeats[2] = {2, 2};
constexpr int kFirstBurstBeats[2] = {1, 4};
// Soaring: a bout of beats where the route climbs, at least long enough for
// the blend back to full beats (spec §7's 0.96/s), then held again.
constexpr int kSoarBeats[2] = {3, 5};
// The route rises enough to need beats: the ascent mode's threshold (spec
// §5), over the bout and a second ahead.
constexpr double kSoarClimb = kModeThreshold;

struct Rates {
  double in, out;  // per second
};

// Spec §7's increments towards the held wings of descent and back to level.
// Natural: per 1/60 s (1.92/s, 0.96/s). A bound's: per 1/60 of a wing beat,
// since a small bird folds within its beat (a sparrow at 14 Hz would need 7
// beats to fold at 1.92/s, longer than its whole burst).
Rates hold_rates(double per) {
  return {blend_rate_per_frame(Mode::Descent) * 60.0 * per,
          blend_rate_per_frame(Mode::Level) * 60.0 * per};
}

// Appends a switch at `t` towards the hold (or away), starting from the
// weight the last switch's blend shows then (no jump, spec §7).
void push(std::vector<GlideEvent>& events, double t, bool hold, const Rates& r) {
  double w = 0;
  if (!events.empty()) {
    const GlideEvent& e = events.back();
    w = e.glide ? std::min(1.0, e.source + e.rate * (t - e.start))
                : std::max(0.0, e.source - e.rate * (t - e.start));
  }
  events.push_back({t, hold, w, hold ? r.in : r.out});
}

}  // namespace

std::vector<GlideEvent> plan_bounds(const Flight& f, std::uint64_t seed) {
  std::vector<GlideEvent> events;
  // The blends' rates per beat, for the beat that begins at `top`.
  const auto rates = [&](double top) { return hold_rates(1.0 / (beats::after(f, top, 1) - top)); };
  const double share = f.hot.speed_mps / f.desc.species.cruise_mps;
  const int burst[2] = {kBurstBeats[0], kBurstBeats[1] - (share >= 1.3 ? 1 : 0)};
  const int bound[2] = {kBoundBeats[0], kBoundBeats[1] + (share >= 1.0) + (share >= 1.3)};
  beats::SplitMix rng{seed};
  const double end = beats::plan_end(f);
  double t = beats::after(f, beats::first_top(f), rng.beats(kFirstBurstBeats));
  while (t < end) {
    const double held_end = beats::after(f, t, rng.beats(bound));
    // No bound in a climb (the ascent mode's rise): flap on, try a beat later.
    if (beats::rises_above(f, t, held_end, kModeThreshold)) {
      t = beats::after(f, t, 1);
      continue;
    }
    push(events, t, true, rates(t));
    push(events, held_end, false, rates(held_end));
    t = beats::after(f, held_end, rng.beats(burst));
  }
  return events;
}

std::vector<ArcPiece> plan_arcs(const std::vector<GlideEvent>& bounds) {
  // Each bound (from the wings' full fold to their opening) a ballistic arc
  // from a height h back to it (rising at v = g·T_b/2, falling to −v); the
  // flapping between turns −v into the next
  // bound's +v with a velocity linear plus a parabolic bump (ArcPiece's c)
  // that ends at that bound's h, so height and vertical speed are
  // continuous. h = g·T_b·(T_f − T_b)/12, T_f the burst after the bound,
  // puts a cycle's mean height on the route (docs/motion-beyond.md).
  constexpr double kEase = 0.25;  // seconds to leave and rejoin the route
  std::vector<ArcPiece> arcs;
  double t = 0, h = 0, v = 0;  // the end of the last piece, its height and vertical speed
  const auto flap_to = [&](double end, double h1, double v1) {
    const double T = end - t;
    arcs.push_back({t, end, h, v, (v1 - v) / T, (h1 - h) / T - (v + v1) / 2});
  };
  for (std::size_t i = 0; i + 1 < bounds.size(); i += 2) {
    // Ballistic once the wings are folded (the fold's blend in done), until
    // they open again.
    const double t0 = bounds[i].start + 1.0 / bounds[i].rate, t1 = bounds[i + 1].start;
    const double burst =
        i + 2 < bounds.size() ? bounds[i + 2].start + 1.0 / bounds[i + 2].rate - t1 : kEase;
    const double held = t1 - t0, rise = kGravity * held / 2;
    const double height = kGravity * held * (burst - held) / 12;
    if (arcs.empty()) t = std::min(t0 - kEase, 0.0);
    if (t0 > t) flap_to(t0, height, rise);
    arcs.push_back({t0, t1, height, rise, -kGravity, 0});
    t = t1, h = height, v = -rise;
  }
  if (!arcs.empty()) flap_to(t + kEase, 0, 0);
  return arcs;
}

std::vector<GlideEvent> plan_soaring(const Flight& f, std::uint64_t seed) {
  const Rates r = hold_rates(1.0);
  // Held from before the clip on, so the first frame shows the held wings.
  std::vector<GlideEvent> events{{-2.0, true, 1.0, r.in}};
  beats::SplitMix rng{seed};
  const double end = beats::plan_end(f);
  for (double t = beats::first_top(f); t < end; t = beats::after(f, t, 1)) {
    if (!beats::rises_above(f, t, t + 1.0, kSoarClimb)) continue;
    push(events, t, false, r);
    // A bout of beats, at least as long as the blend back to full beats; the
    // top of its last beat.
    double last = beats::after(f, t, rng.beats(kSoarBeats) - 1);
    while (beats::after(f, last, 1) - t < 1.0 / r.out) last = beats::after(f, last, 1);
    // Beat on while the route still climbs, then hold again.
    for (double next = beats::after(f, last, 1);
         next < end && beats::rises_above(f, next, next + 1.0, kSoarClimb);
         next = beats::after(f, last, 1))
      last = next;
    t = beats::after(f, last, 1);
    push(events, t, true, r);
  }
  return events;
}

void plan_holds(Flight& f, FlightStyle style) {
  if (style != FlightStyle::FlapGlide && style != FlightStyle::Bound && style != FlightStyle::Soar)
    return;
  // The bouts' seed: the scene's per-bird seed, the phase offset and the
  // route's start (a flock's birds differ in the last two).
  const FlightSetup& desc = f.desc;
  std::uint64_t seed = desc.style_seed * 0x9e3779b97f4a7c15ULL;
  seed ^= std::bit_cast<std::uint64_t>(desc.phase_offset_rad) + (seed << 6) + (seed >> 2);
  if (!desc.route_points.empty())
    for (int c = 0; c < 3; ++c)
      seed ^=
          std::bit_cast<std::uint64_t>(desc.route_points.front()[c]) + (seed << 6) + (seed >> 2);
  f.glide_arm1_flap = kGlideDihedral - desc.species.stroke_offset_rad;
  switch (style) {
    case FlightStyle::Bound:
      f.hold_style = Style::Bound;
      f.glides = plan_bounds(f, seed);
      f.arcs = plan_arcs(f.glides);
      break;
    case FlightStyle::Soar:
      f.hold_style = Style::Soar;
      f.glides = plan_soaring(f, seed);
      break;
    default:
      f.hold_style = Style::Glide;
      f.glides = plan_glides(f, seed);
  }
}

}  // namespace wingbeat::motion
