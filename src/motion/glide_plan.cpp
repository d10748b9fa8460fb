#include "motion/glide_plan.h"

#include <cmath>
#include <numbers>

#include "motion/flight.h"
#include "motion/timing.h"

namespace wingbeat::motion {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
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
constexpr double kRouteCheckStep = 1.0 / 60.0;

// SplitMix64 (Steele, Lea, Flood 2014): the same generator the scene's flock
// expansion uses, so a seed gives the same bouts everywhere.
struct SplitMix {
  std::uint64_t state;
  // A whole number in [range[0], range[1]].
  int beats(const int (&range)[2]) {
    std::uint64_t x = (state += 0x9e3779b97f4a7c15ULL);
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    x ^= x >> 31;
    return range[0] + static_cast<int>(x % static_cast<std::uint64_t>(range[1] - range[0] + 1));
  }
};

bool level_or_descending(const Flight& f, double from, double to) {
  for (double t = from; t <= to; t += kRouteCheckStep)
    if (sample_route(f, t).direction.y > kMaxGlideRise) return false;
  return sample_route(f, to).direction.y <= kMaxGlideRise;
}

}  // namespace

std::vector<GlideEvent> plan_glides(const Flight& f, std::uint64_t seed) {
  std::vector<GlideEvent> events;
  // natural: spec §7's per-frame increments per 1/60 s, towards the held
  // wings of descent (1.92/s) and back towards level flapping (0.96/s).
  const double rate_in = blend_rate_per_frame(Mode::Descent) * 60.0;
  const double rate_out = blend_rate_per_frame(Mode::Level) * 60.0;
  SplitMix rng{seed};
  const double end = f.clip.duration() + 1.0;  // the shutter looks past the last frame
  const double beat = kTwoPi / f.hot.phase_rate;
  // The first top of the stroke (φ = phase_rate·t + phase_base ≡ 0) at or after 0.
  const double first_top =
      (kTwoPi * std::ceil(f.hot.phase_base / kTwoPi) - f.hot.phase_base) / f.hot.phase_rate;
  const int min_flap = static_cast<int>(std::ceil(1.0 / (rate_out * beat)));
  double t = first_top + beat * rng.beats(kFirstFlapBeats);
  double weight = 0;  // the glide weight at the last event's end
  while (t < end) {
    const double glide = beat * rng.beats(kGlideBeats);
    if (!level_or_descending(f, t, t + glide + 1.0 / rate_out)) {
      t += beat;
      continue;
    }
    events.push_back({t, true, weight, rate_in});
    weight = std::min(1.0, weight + rate_in * glide);
    events.push_back({t + glide, false, weight, rate_out});
    const double flap = beat * std::max(min_flap, rng.beats(kFlapBeats));
    weight = std::max(0.0, weight - rate_out * flap);
    t += glide + flap;
  }
  return events;
}

}  // namespace wingbeat::motion
