#include "motion/flight_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "motion/attitude.h"
#include "motion/timing.h"

namespace wingbeat::motion {
namespace {

// The frames of the clip where `amount(t)` > 0: the first and last such
// frame's times and the time of the largest amount.
struct Stretch {
  double from = 0, to = 0, peak_time = 0, peak = 0;
};
template <typename Amount>
std::optional<Stretch> positive_stretch(const Flight& f, Amount amount) {
  std::optional<Stretch> s;
  for (int k = 1; k <= f.clip.frame_count; ++k) {
    const double t = f.clip.time_of_frame(k);
    const double a = amount(t);
    if (!(a > 0)) continue;
    if (!s) s = Stretch{t, t, t, a};
    s->to = t;
    if (a > s->peak) s->peak = a, s->peak_time = t;
  }
  return s;
}

// Each segment an equal share of u (route.h).
int segment_at(const Route& route, double u) {
  const int n = route.segment_count();
  return std::min(static_cast<int>(std::clamp(u, 0.0, 1.0) * n), n - 1);
}

}  // namespace

std::optional<RouteOverrun> route_overrun(const Flight& f) {
  // A landing bird stays at rest on the route's last point.
  if (f.in_place() || f.model() == Model::Paper || f.ends.landing) return std::nullopt;
  const double speed = f.hot.speed_mps;
  const double end = f.ends.active() ? f.ends.arrive : f.route.length() / speed;
  const double last = f.clip.duration();
  // A millimetre's slack: the derived clip length rounds to whole frames.
  if (!((last - end) * speed > 1e-3)) return std::nullopt;
  return RouteOverrun{end, last - end, (last - end) * speed};
}

std::optional<BankShortfall> bank_shortfall(const Flight& f) {
  if (f.in_place() || f.model() != Model::Natural) return std::nullopt;
  const double limit = f.desc.species.max_bank_rad;
  // The bank the turn needs, averaged as the shown bank is (over
  // ±kBankSmoothing): a join of two segments can spike the curvature for an
  // instant, which the bird never shows.
  const auto needed = [&](double t) {
    constexpr int kSamples = 25;
    double sum = 0;
    for (int i = 0; i < kSamples; ++i) {
      const double at = t + kBankSmoothing * (2.0 * i / (kSamples - 1) - 1);
      sum += coordinated_turn_bank_needed(f, sample_route(f, at));
    }
    return sum / kSamples;
  };
  // Where: the stretches plan() marked for the record's `limited` column
  // (the same average on its bank table's finer steps), so the warning and
  // the record agree frame for frame.
  const auto s = positive_stretch(f, [&](double t) {
    return limited_at(f, t) ? std::max(1e-12, std::abs(needed(t)) - limit) : 0.0;
  });
  if (!s) return std::nullopt;
  return BankShortfall{s->from,         s->to,
                       s->peak_time,    segment_at(f.route, sample_route(f, s->peak_time).u),
                       s->peak + limit, limit};
}

std::optional<ClimbExcess> climb_excess(const Flight& f) {
  if (f.climb_spans.empty()) return std::nullopt;
  const double limit = f.desc.species.max_climb_rad;
  // The route's climb where pose() clamps it (the same comparison, frame by
  // frame), so the warning and the record's `limited` agree.
  const auto s = positive_stretch(f, [&](double t) {
    const glm::dvec3 d = sample_route(f, t).direction;
    return climb_of(d, std::sqrt(d.x * d.x + d.z * d.z)) - limit;
  });
  if (!s) return std::nullopt;
  return ClimbExcess{s->from,         s->to,
                     s->peak_time,    segment_at(f.route, sample_route(f, s->peak_time).u),
                     s->peak + limit, limit};
}

double tightest_turn_m(const Species& species, double speed_mps) {
  return speed_mps * speed_mps / (kGravity * std::tan(species.max_bank_rad));
}

namespace {

// Whether every frame of the clip shows the bird on its route (not flown
// straight on past an end) with every control point above `ground_y`: the
// Bézier curve stays in its points' convex hull, so none is under the
// ground and below_ground need not sample it (a flock's 100 000 birds).
bool surely_above(const Flight& f, double ground_y) {
  if (f.in_place() || f.ends.active()) return false;
  if (f.model() != Model::Paper && f.hot.speed_mps * f.clip.duration() > f.route.length())
    return false;
  double lowest = std::numeric_limits<double>::infinity();
  for (const glm::dvec3& p : f.route.control_points()) lowest = std::min(lowest, p.y);
  // A margin far above the Bézier sum's rounding.
  return lowest - ground_y > 1e-9 * (1 + std::abs(lowest));
}

}  // namespace

std::optional<BelowGround> below_ground(const Flight& f, double ground_y) {
  if (surely_above(f, ground_y)) return std::nullopt;
  const auto s =
      positive_stretch(f, [&](double t) { return ground_y - sample_route(f, t).position.y; });
  if (!s) return std::nullopt;
  return BelowGround{s->from, s->to, s->peak_time,
                     segment_at(f.route, sample_route(f, s->peak_time).u), s->peak};
}

}  // namespace wingbeat::motion
