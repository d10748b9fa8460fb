#include "app/scene_warnings.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include "motion/flight_checks.h"

namespace wingbeat::app {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string seconds(double t) {
  return fixed(t, 2) + " s";
}

std::string where(const scene::SceneDesc& sc, std::size_t bird) {
  std::string w = sc.path;
  const scene::SourcePos pos = bird < sc.bird_pos.size() ? sc.bird_pos[bird] : scene::SourcePos{};
  if (pos.known()) w += ":" + std::to_string(pos.line) + ":" + std::to_string(pos.column);
  return w + ": warning: bird \"" + sc.bird_names[bird] + "\": ";
}

std::string segment_text(const motion::Flight& f, int segment) {
  return "route segment " + std::to_string(segment + 1) + " of " +
         std::to_string(f.route.segment_count());
}

// One kind of warning: its lines, capped, and how many birds were left out.
struct Kind {
  std::string what;  // for the count line: "more birds leave their routes early"
  std::vector<std::string> lines;
  int more = 0;
  void add(std::string line) {
    if (static_cast<int>(lines.size()) < kMaxWarningsPerKind)
      lines.push_back(std::move(line));
    else
      ++more;
  }
};

std::string overrun_line(const scene::SceneDesc& sc, std::size_t b, const motion::RouteOverrun& o) {
  return where(sc, b) + "reaches the end of its route at " + seconds(o.time_s) +
         " and flies straight on for " + seconds(o.seconds_past) + " (" + fixed(o.metres_past, 1) +
         " m past the end) until the clip's last frame at " + seconds(sc.clip.duration()) +
         "; set clip.duration or the bird's speed to keep it on the route";
}

// A limit the route asks past (docs/motion-beyond.md, "Limits"): what it
// asks at its peak, the species' limit, and what the bird flies instead.
std::string limit_line(const scene::SceneDesc& sc, std::size_t b, const motion::Flight& f,
                       const std::string& asks, double peak_s, double limit_rad,
                       const std::string& flown, double from_s, double to_s,
                       const std::string& hint) {
  return where(sc, b) + asks + " at " + seconds(peak_s) + ", more than the " + f.desc.species.name +
         "'s limit of " + fixed(limit_rad * kDeg, 0) + "°; " + flown + " from " + seconds(from_s) +
         " to " + seconds(to_s) + " (" + hint + ")";
}

std::string bank_line(const scene::SceneDesc& sc, std::size_t b, const motion::Flight& f,
                      const motion::BankShortfall& s) {
  const double speed = f.hot.speed_mps;
  return limit_line(sc, b, f,
                    "its turn in " + segment_text(f, s.segment) + " needs a " +
                        fixed(s.needed_rad * kDeg, 0) + "° bank",
                    s.peak_s, s.limit_rad, "it banks only that much", s.from_s, s.to_s,
                    "its tightest turn at " + fixed(speed, 1) + " m/s is " +
                        fixed(motion::tightest_turn_m(f.desc.species, speed), 1) +
                        " m in radius; a wider turn or a lower speed needs less");
}

std::string climb_line(const scene::SceneDesc& sc, std::size_t b, const motion::Flight& f,
                       const motion::ClimbExcess& c) {
  return limit_line(sc, b, f,
                    "its route in " + segment_text(f, c.segment) + " climbs at " +
                        fixed(c.climb_rad * kDeg, 0) + "°",
                    c.peak_s, c.limit_rad, "its body climbs only that steeply", c.from_s, c.to_s,
                    "the route is flown on; a longer climb needs less");
}

std::string ground_line(const scene::SceneDesc& sc, std::size_t b, const motion::Flight& f,
                        const motion::BelowGround& g) {
  std::string line = where(sc, b) + "flies under the ground (y = " + fixed(sc.ground.height, 2) +
                     ") from " + seconds(g.from_s) + " to " + seconds(g.to_s) + ", " +
                     fixed(g.depth_m, 2) + " m deep at " + seconds(g.deepest_s);
  if (!f.in_place()) line += " in " + segment_text(f, g.segment);
  return line;
}

// The birds of one [flock] share its table's position; a [[bird]] has its
// own. The end of the run of birds that starts at `first`.
std::size_t flock_end(const scene::SceneDesc& sc, std::size_t first) {
  const auto same = [&](std::size_t b) {
    return b < sc.bird_pos.size() && sc.bird_pos[b].line == sc.bird_pos[first].line &&
           sc.bird_pos[b].column == sc.bird_pos[first].column;
  };
  std::size_t end = first + 1;
  if (!sc.bird_pos.empty() && sc.bird_pos[first].known())
    while (end < sc.birds.size() && same(end)) ++end;
  return end;
}

// A flock's birds are jittered on purpose: one line per kind for the whole
// flock (how many, and the worst), not one per bird.
// Bird b's plan: the one given, or made here and kept in `own`.
const motion::Flight& flight_of(const scene::SceneDesc& sc, std::span<const motion::Flight> planned,
                                std::size_t b, std::optional<motion::Flight>& own) {
  if (b < planned.size()) return planned[b];
  return own.emplace(motion::plan(sc.birds[b], sc.clip));
}

// How many of a flock's birds show one kind of finding, and the worst: the
// bird, its finding and its route's segment count.
template <class T>
struct Worst {
  int count = 0;
  std::size_t bird = 0;
  T value{};
  int segments = 1;
  // Counts `found` (if any) and keeps it when its `measure` is the largest.
  void take(const std::optional<T>& found, double (*measure)(const T&), std::size_t b, int segs) {
    if (!found) return;
    if (count++ == 0 || measure(*found) > measure(value)) value = *found, bird = b, segments = segs;
  }
};

struct FlockFindings {
  Worst<motion::RouteOverrun> overrun;
  Worst<motion::BankShortfall> bank;
  Worst<motion::ClimbExcess> climb;
  Worst<motion::BelowGround> ground;
};

// Each bird of [first, end) checked on its own (in parallel: a flock has up
// to 100 000), then counted in bird order.
FlockFindings check_flock(const scene::SceneDesc& sc, std::span<const motion::Flight> planned,
                          std::size_t first, std::size_t end, bool has_ground) {
  struct Checks {
    std::optional<motion::RouteOverrun> overrun;
    std::optional<motion::BankShortfall> bank;
    std::optional<motion::ClimbExcess> climb;
    std::optional<motion::BelowGround> ground;
    int segments = 1;
  };
  std::vector<Checks> checks(end - first);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(first, end), [&](const auto& r) {
    std::optional<motion::Flight> own;
    for (std::size_t b = r.begin(); b < r.end(); ++b) {
      const motion::Flight& f = flight_of(sc, planned, b, own);
      Checks& c = checks[b - first];
      c.overrun = motion::route_overrun(f);
      c.bank = motion::bank_shortfall(f);
      c.climb = motion::climb_excess(f);
      if (has_ground) c.ground = motion::below_ground(f, sc.ground.height);
      c.segments = f.route.segment_count();
    }
  });
  FlockFindings w;
  for (std::size_t b = first; b < end; ++b) {
    const Checks& c = checks[b - first];
    w.overrun.take(
        c.overrun, [](const motion::RouteOverrun& o) { return o.metres_past; }, b, 1);
    w.bank.take(
        c.bank, [](const motion::BankShortfall& s) { return s.needed_rad; }, b, c.segments);
    w.climb.take(
        c.climb, [](const motion::ClimbExcess& x) { return x.climb_rad; }, b, c.segments);
    w.ground.take(
        c.ground, [](const motion::BelowGround& g) { return g.depth_m; }, b, c.segments);
  }
  return w;
}

std::string in_segment(int segment, int segments) {
  return " in route segment " + std::to_string(segment + 1) + " of " + std::to_string(segments);
}

std::vector<std::string> flock_lines(const scene::SceneDesc& sc,
                                     std::span<const motion::Flight> planned, std::size_t first,
                                     std::size_t end, bool has_ground) {
  const FlockFindings w = check_flock(sc, planned, first, end, has_ground);
  const std::string of = " of the flock's " + std::to_string(end - first) + " birds ";
  // "<file>: warning: flock "a" to "b": <count> of the flock's <n> birds
  // <what> "<the worst bird>", <rest>".
  const auto line = [&](int count, std::size_t worst, const std::string& what,
                        const std::string& rest) {
    const std::string at = where(sc, first);
    return at.substr(0, at.find("bird \"")) + "flock \"" + sc.bird_names[first] + "\" to \"" +
           sc.bird_names[end - 1] + "\": " + std::to_string(count) + of + what + "\"" +
           sc.bird_names[worst] + "\", " + rest;
  };
  std::vector<std::string> lines;
  if (const auto& o = w.overrun; o.count > 0)
    lines.push_back(
        line(o.count, o.bird,
             "reach the end of their routes before the clip's last frame at " +
                 seconds(sc.clip.duration()) + "; the farthest, ",
             "flies on " + fixed(o.value.metres_past, 1) + " m from " + seconds(o.value.time_s)));
  if (const auto& b = w.bank; b.count > 0)
    lines.push_back(line(b.count, b.bird, "need more bank than their species has; the most, ",
                         fixed(b.value.needed_rad * kDeg, 0) + "° at " + seconds(b.value.peak_s) +
                             in_segment(b.value.segment, b.segments) + " (its limit " +
                             fixed(b.value.limit_rad * kDeg, 0) + "°)"));
  if (const auto& c = w.climb; c.count > 0)
    lines.push_back(
        line(c.count, c.bird, "climb more steeply than their species can; the steepest, ",
             fixed(c.value.climb_rad * kDeg, 0) + "° at " + seconds(c.value.peak_s) +
                 in_segment(c.value.segment, c.segments) + " (its limit " +
                 fixed(c.value.limit_rad * kDeg, 0) + "°; its body climbs only that steeply)"));
  if (const auto& g = w.ground; g.count > 0)
    lines.push_back(line(g.count, g.bird, "fly under the ground; the deepest, ",
                         fixed(g.value.depth_m, 2) + " m at " + seconds(g.value.deepest_s) +
                             in_segment(g.value.segment, g.segments)));
  return lines;
}

}  // namespace

std::vector<std::string> scene_warnings(const scene::SceneDesc& sc,
                                        std::span<const motion::Flight> planned) {
  if (planned.size() != sc.birds.size()) planned = {};
  Kind overrun{"more birds leave their routes before the clip ends", {}, 0};
  Kind bank{"more birds need more bank than their species has", {}, 0};
  Kind ground{"more birds fly under the ground", {}, 0};
  Kind climb{"more birds climb more steeply than their species can", {}, 0};
  const bool has_ground = sc.ground.kind != scene::GroundDesc::Kind::None;
  for (std::size_t first = 0, end = 0; first < sc.birds.size(); first = end) {
    end = flock_end(sc, first);
    if (end - first > 1) {
      for (std::string& line : flock_lines(sc, planned, first, end, has_ground))
        overrun.lines.push_back(line);
      continue;
    }
    std::optional<motion::Flight> own;
    const motion::Flight& f = flight_of(sc, planned, first, own);
    if (const auto o = motion::route_overrun(f)) overrun.add(overrun_line(sc, first, *o));
    if (const auto s = motion::bank_shortfall(f)) bank.add(bank_line(sc, first, f, *s));
    if (const auto c = motion::climb_excess(f)) climb.add(climb_line(sc, first, f, *c));
    if (has_ground)
      if (const auto g = motion::below_ground(f, sc.ground.height))
        ground.add(ground_line(sc, first, f, *g));
  }
  std::vector<std::string> out;
  for (const Kind* k : {&overrun, &bank, &climb, &ground}) {
    out.insert(out.end(), k->lines.begin(), k->lines.end());
    if (k->more > 0)
      out.push_back(sc.path + ": warning: " + std::to_string(k->more) + " " + k->what +
                    " (as above)");
  }
  return out;
}

void print_scene_warnings(const scene::SceneDesc& scene, std::span<const motion::Flight> planned) {
  for (const std::string& line : scene_warnings(scene, planned))
    std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace wingbeat::app
