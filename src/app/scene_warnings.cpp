#include "app/scene_warnings.h"

#include <cmath>
#include <cstdio>
#include <numbers>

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

std::string bank_line(const scene::SceneDesc& sc, std::size_t b, const motion::Flight& f,
                      const motion::BankShortfall& s) {
  return where(sc, b) + "its turn in " + segment_text(f, s.segment) + " needs a " +
         fixed(s.needed_rad * kDeg, 0) + "° bank at " + seconds(s.peak_s) + ", more than the " +
         f.desc.species.name + "'s limit of " + fixed(s.limit_rad * kDeg, 0) +
         "°; it banks only that much from " + seconds(s.from_s) + " to " + seconds(s.to_s) +
         " (a wider turn or a lower speed needs less)";
}

std::string ground_line(const scene::SceneDesc& sc, std::size_t b, const motion::Flight& f,
                        const motion::BelowGround& g) {
  std::string line = where(sc, b) + "flies under the ground (y = " + fixed(sc.ground.height, 2) +
                     ") from " + seconds(g.from_s) + " to " + seconds(g.to_s) + ", " +
                     fixed(g.depth_m, 2) + " m deep at " + seconds(g.deepest_s);
  if (!f.desc.in_place) line += " in " + segment_text(f, g.segment);
  return line;
}

}  // namespace

std::vector<std::string> scene_warnings(const scene::SceneDesc& sc) {
  Kind overrun{"more birds leave their routes before the clip ends", {}, 0};
  Kind bank{"more birds need more bank than their species has", {}, 0};
  Kind ground{"more birds fly under the ground", {}, 0};
  const bool has_ground = sc.ground.kind != scene::GroundDesc::Kind::None;
  for (std::size_t b = 0; b < sc.birds.size(); ++b) {
    const motion::Flight f = motion::plan(sc.birds[b], sc.clip);
    if (const auto o = motion::route_overrun(f)) overrun.add(overrun_line(sc, b, *o));
    if (const auto s = motion::bank_shortfall(f)) bank.add(bank_line(sc, b, f, *s));
    if (has_ground)
      if (const auto g = motion::below_ground(f, sc.ground.height))
        ground.add(ground_line(sc, b, f, *g));
  }
  std::vector<std::string> out;
  for (const Kind* k : {&overrun, &bank, &ground}) {
    out.insert(out.end(), k->lines.begin(), k->lines.end());
    if (k->more > 0)
      out.push_back(sc.path + ": warning: " + std::to_string(k->more) + " " + k->what +
                    " (as above)");
  }
  return out;
}

void print_scene_warnings(const scene::SceneDesc& scene) {
  for (const std::string& line : scene_warnings(scene)) std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace wingbeat::app
