#include "motion/mode_choice.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "motion/timing.h"

namespace wingbeat::motion {

Mode paper_mode(double a_y) {
  // "0.05 < a_y < −0.05" in the paper is read as −0.05 ≤ a_y ≤ 0.05.
  if (a_y > kModeThreshold) return Mode::Ascent;
  if (a_y < -kModeThreshold) return Mode::Descent;
  return Mode::Level;
}

Mode natural_mode(double u_y, Mode current) {
  if (u_y > kModeThreshold) return Mode::Ascent;
  if (u_y < -kModeThreshold) return Mode::Descent;
  const double stay = kModeThreshold - kModeHysteresis;
  if (current == Mode::Ascent && u_y > stay) return Mode::Ascent;
  if (current == Mode::Descent && u_y < -stay) return Mode::Descent;
  return Mode::Level;
}

double sample_step(const Flight& flight) {
  const double coarse = flight.desc.route_tables.sample_step_s;
  return coarse > 0 ? coarse : kModeStep;
}

double blend_rate(const Flight& flight, Mode target) {
  // natural: the paper's per-frame increments per 1/60 s (its 60-frame loops).
  const double per_frame = blend_rate_per_frame(target);
  return flight.model() == Model::Natural ? per_frame * 60.0 : per_frame;
}

std::vector<ModeEvent> choose_modes(const Flight& flight) {
  constexpr double kBeforeEverything = -std::numeric_limits<double>::max();
  std::vector<ModeEvent> events;
  if (flight.model() == Model::Keyframe || flight.desc.forced_mode) {
    const Mode only = flight.model() == Model::Keyframe ? Mode::Keyframe : *flight.desc.forced_mode;
    events.push_back({kBeforeEverything, only, 1, blend_rate(flight, only)});
    return events;
  }
  auto push = [&](double start, Mode mode) {
    if (events.empty()) {
      events.push_back({kBeforeEverything, mode, 1, blend_rate(flight, mode)});
      return;
    }
    if (events.back().target == mode) return;
    double alpha = 1;
    if (events.size() > 1) {
      const ModeEvent& prev = events.back();
      alpha = std::min(1.0, blend_rate(flight, prev.target) * (start - prev.start));
    }
    events.push_back({start, mode, alpha, blend_rate(flight, mode)});
  };
  if (flight.model() == Model::Paper) {
    const int n = flight.clip.frame_count;
    for (int k = 0; k < n; ++k) {
      const double u = n > 1 ? double(k) / (n - 1) : 0.0;
      push(k, paper_mode(flight.route.acceleration(u).y));
    }
  } else {
    // Decisions on a fixed time grid, not per frame, so the timeline is the
    // same at any frame rate. One second past the end covers the shutter.
    const double end = flight.clip.duration() + 1.0;
    const double step = std::max(sample_step(flight), end / 2e5);
    Mode current = Mode::Level;
    for (int i = 0; i * step <= end; ++i) {
      const double t = i * step;
      const RouteSample s = sample_route(flight, t);
      current = natural_mode(s.direction.y, current);
      push(t, current);
    }
  }
  return events;
}

}  // namespace wingbeat::motion
