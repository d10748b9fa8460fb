#include "motion/glide_plan.h"

#include <cmath>

#include "motion/flight.h"
#include "motion/plan_beats.h"

namespace wingbeat::motion {
namespace {

// Bout lengths in wing beats (docs/motion-beyond.md): a glide (from the
// start of its blend in to the start of its blend back), the flapping bout
// after it (at least the 1.04 s the blend back takes, spec §7), and the first
// bout, which also sets each bird's own rhythm apart. Whole beats: every
// switch comes at the top of the stroke (φ = 0), where the inner wing rests
// (eq. 4.1's flat piece), so no joint moves faster than in flapping.
constexpr int kGlideBeats[2] = {5, 7};
constexpr int kFlapBeats[2] = {4, 5};
constexpr int kFirstFlapBeats[2] = {0, 4};
constexpr double kMaxGlideRise = 0.02;

}  // namespace

std::vector<GlideEvent> plan_glides(const Flight& f, std::uint64_t seed) {
  std::vector<GlideEvent> events;
  // natural: spec §7's per-frame increments per 1/60 s, towards the held
  // wings of descent (1.92/s) and back towards level flapping (0.96/s).
  const double rate_in = blend_rate_per_frame(Mode::Descent) * 60.0;
  const double rate_out = blend_rate_per_frame(Mode::Level) * 60.0;
  beats::SplitMix rng{seed};
  const double end = beats::plan_end(f);
  double t = beats::after(f, beats::first_top(f), rng.beats(kFirstFlapBeats));
  double weight = 0;  // the glide weight at the last event's end
  while (t < end) {
    const double glide_end = beats::after(f, t, rng.beats(kGlideBeats));
    if (beats::rises_above(f, t, glide_end + 1.0 / rate_out, kMaxGlideRise)) {
      t = beats::after(f, t, 1);
      continue;
    }
    events.push_back({t, true, weight, rate_in});
    weight = std::min(1.0, weight + rate_in * (glide_end - t));
    events.push_back({glide_end, false, weight, rate_out});
    // At least the blend back's seconds of flapping.
    const double flap_end =
        beats::after_at_least(f, glide_end, rng.beats(kFlapBeats), 1.0 / rate_out);
    weight = std::max(0.0, weight - rate_out * (flap_end - glide_end));
    t = flap_end;
  }
  return events;
}

}  // namespace wingbeat::motion
