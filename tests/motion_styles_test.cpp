// Bounding, soaring, `auto` by speed, beats that follow the power required
// and the climb limit (issue 14, docs/motion-beyond.md), checked on the
// motion record the way a biologist would check a film.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "motion_checks.h"

using namespace wingbeat::testing;
namespace fs = std::filesystem;

namespace {

// One [[bird]] per entry of `styles` (its flight_style; "" = auto), named
// b0, b1, ..., on `route_key = route`.
fs::path scene_of(const fs::path& dir, const std::string& name, const std::string& species, int fps,
                  const std::string& route_key, const std::string& route,
                  const std::vector<std::string>& styles, const std::string& extra = "") {
  const fs::path scene = dir / (name + ".toml");
  std::string text = "[clip]\nfps = " + std::to_string(fps) + "\n";
  for (std::size_t b = 0; b < styles.size(); ++b) {
    text +=
        "[[bird]]\nname = \"b" + std::to_string(b) + "\"\nspecies = \"" + species + "\"\n" + extra;
    if (!styles[b].empty()) text += "flight_style = \"" + styles[b] + "\"\n";
    text += route_key + " = " + route + "\n";
  }
  write_text(scene, text);
  return scene;
}

// 60 m level and straight at 20 m.
const std::string kLevel60 = "[[0, 20, 0], [20, 20, 0], [40, 20, 0], [60, 20, 0]]";

// The bounding sparrow's folded wing (docs/motion-beyond.md), every angle
// within 1°.
bool folded(const RecordTable& rec, std::size_t i) {
  return rec.text(i, "style") == "bound" && std::abs(rec.num(i, "arm1_flap_deg") + 10) <= 1 &&
         std::abs(rec.num(i, "arm1_sweep_deg") + 80) <= 1 &&
         std::abs(rec.num(i, "arm2_flap_deg")) <= 1 &&
         std::abs(rec.num(i, "arm2_sweep_deg") - 5) <= 1;
}

// The phase's advance (degrees) from row i − 1 to row i.
double phase_step(const RecordTable& rec, std::size_t i) {
  const double d = rec.num(i, "phase_deg") - rec.num(i - 1, "phase_deg");
  return d < 0 ? d + 360 : d;
}

// Wing beats begun between rows a and b: the phase wrapping past 360°.
int beats_between(const RecordTable& rec, std::size_t a, std::size_t b) {
  int beats = 0;
  for (std::size_t i = a + 1; i <= b; ++i)
    beats += rec.num(i, "phase_deg") < rec.num(i - 1, "phase_deg");
  return beats;
}

}  // namespace

// A sparrow at cruise (auto = bound) on a 60 m level route: wings folded
// (style bound, every angle within 1° of the fold) ≥ 20 % of the time,
// bursts of ≤ 6 beats between bounds, the body within a few centimetres of
// the route and on it on average.
TEST(Bound, ASparrowIsFoldedAFifthOfTheTimeInBurstsOfAtMostSixBeats) {
  const fs::path dir = test_case_dir("motion_styles");
  const RecordTable rec =
      motion_record(scene_of(dir, "sparrow_bound", "sparrow", 240, "route", kLevel60, {""}), dir);
  ASSERT_GT(rec.rows.size(), 1000u);
  int held = 0, bounds = 0, most_beats = 0;
  std::size_t last_folded = 0;
  double mean_dy = 0, most_dy = 0;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) {
    const double dy = rec.num(i, "y") - 20;
    mean_dy += dy / double(rec.rows.size());
    most_dy = std::max(most_dy, std::abs(dy));
    if (!folded(rec, i)) continue;
    ++held;
    if (i > 0 && !folded(rec, i - 1)) {
      ++bounds;
      if (bounds > 1) most_beats = std::max(most_beats, beats_between(rec, last_folded, i));
    }
    last_folded = i;
  }
  const double share = double(held) / double(rec.rows.size());
  std::printf(
      "folded %.1f %% of %zu rows in %d bounds, at most %d beats between; "
      "height off the route: mean %.4f m, most %.4f m\n",
      100 * share, rec.rows.size(), bounds, most_beats, mean_dy, most_dy);
  EXPECT_GE(share, 0.20);
  EXPECT_GE(bounds, 5);
  EXPECT_LE(most_beats, 6);
  EXPECT_GT(most_dy, 0.01);  // the body does follow an arc
  EXPECT_LE(most_dy, 0.15);
  EXPECT_LE(std::abs(mean_dy), 0.02);
}

// An albatross (auto = soar) on a route of a long level arc and one short
// climb: it flaps (style flap) < 10 % of the time and only near the climb,
// and banks into the arc (|bank| > 10°) with its wings held.
TEST(Soar, AnAlbatrossFlapsUnderATenthOfTheTimeAndBanksOnArcs) {
  const fs::path dir = test_case_dir("motion_styles");
  // 60 m straight, a half circle of 60 m radius, 60 m straight, a 20 m
  // climb of 3 m, 180 m level.
  std::string route = "[[0, 20, 0], [30, 20, 0], [60, 20, 0]";
  for (int a = 30; a <= 180; a += 30) {
    const double r = a * kRadPerDegree;
    route += ", [" + std::to_string(60 + 60 * std::sin(r)) + ", 20, " +
             std::to_string(60 - 60 * std::cos(r)) + "]";
  }
  route +=
      ", [30, 20, 120], [0, 20, 120], [-20, 23, 120], [-60, 23, 120], [-120, 23, 120],"
      " [-200, 23, 120]]";
  const RecordTable rec = motion_record(
      scene_of(dir, "albatross_soar", "albatross", 60, "waypoints", route, {""}), dir);
  ASSERT_GT(rec.rows.size(), 1200u);
  int flapping = 0, flap_far = 0, turning = 0, banked = 0;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) {
    const bool flap = rec.text(i, "style") == "flap";
    flapping += flap;
    // The climb spans x from 0 to −20 m: beats within 40 m of it (a second
    // ahead of it the wings start to blend back to beats).
    const double x = rec.num(i, "x"), z = rec.num(i, "z");
    if (flap && !(z > 100 && x < 40 && x > -60)) ++flap_far;
    if (z > 10 && z < 110 && x > 70) {  // on the half circle
      ++turning;
      banked += std::abs(rec.num(i, "bank_deg")) > 10 && rec.text(i, "style") == "soar";
    }
  }
  const double share = double(flapping) / double(rec.rows.size());
  std::printf(
      "flapping %.1f %% of %zu rows (%d away from the climb); banked > 10 deg soaring in "
      "%d of %d rows on the arc\n",
      100 * share, rec.rows.size(), flap_far, banked, turning);
  EXPECT_GT(flapping, 0);  // an occasional beat where the route climbs
  EXPECT_LT(share, 0.10);
  EXPECT_EQ(flap_far, 0);
  ASSERT_GT(turning, 100);
  EXPECT_GE(double(banked) / turning, 0.8);
}

// At 60 fps (and at 240, where a fast beat's own steps are smaller and a
// jump would show) no joint turns between two frames by more than it does in
// steady flapping (the same bird with flight_style = "flap", its stroke
// scaled by the largest amplitude and its beat by the largest frequency the
// record shows against it, both following the climb): no jump where a
// sparrow folds or unfolds, or where an albatross starts and stops beating.
TEST(Styles, NoJointJumpsAtTheSwitches) {
  const fs::path dir = test_case_dir("motion_styles");
  const std::string climb = "[[0, 20, 0], [60, 20, 0], [80, 24, 0], [140, 24, 0]]";
  struct Case {
    const char* species;
    std::string route;
  };
  for (int fps : {60, 240})
    for (const Case& c : {Case{"sparrow", kLevel60}, Case{"albatross", climb}}) {
      const std::string name = c.species + std::to_string(fps);
      const RecordTable styled = motion_record(
          scene_of(dir, name + "_switch", c.species, fps, "waypoints", c.route, {""}), dir);
      const RecordTable flapped = motion_record(
          scene_of(dir, name + "_steady", c.species, fps, "waypoints", c.route, {"flap"}), dir);
      double harder = 1, faster = 1;
      int switches = 0;
      for (std::size_t i = 1; i < styled.rows.size(); ++i) {
        harder = std::max(harder, styled.num(i, "amplitude") / flapped.num(i, "amplitude"));
        faster = std::max(faster, phase_step(styled, i) / phase_step(flapped, i));
        switches += styled.text(i, "style") != styled.text(i - 1, "style");
      }
      const double scale = harder * faster;
      EXPECT_GE(switches, 2) << name;
      for (int joint : {1, 2}) {
        const double s = largest_joint_step(styled, joint);
        const double f = largest_joint_step(flapped, joint) * scale;
        std::printf(
            "%s at %d fps arm%d: largest step %.2f deg with its style (%d switches), "
            "%.2f deg flapping (x %.3f)\n",
            c.species, fps, joint, s, switches, f, scale);
        EXPECT_LE(s, f) << name << " arm" << joint;
      }
    }
}

// A [flock]'s birds never switch in step: the first two birds' style columns
// differ in ≥ 20 % of the frames (≥ 5 % for soaring albatrosses, which all
// beat where the route climbs). How often both switch in one frame is
// printed: a sparrow switches every few frames at 60 fps, so a few fall
// together by chance.
TEST(Styles, FlockBirdsDoNotSwitchInStep) {
  const fs::path dir = test_case_dir("motion_styles");
  for (const std::string species : {"sparrow", "gull", "albatross"}) {
    const fs::path scene = dir / (species + "_flock.toml");
    const std::string route =
        species == "albatross" ? "[[0, 20, 0], [40, 26, 0], [80, 20, 0], [120, 26, 0]]" : kLevel60;
    write_text(scene, "[clip]\nfps = 60\n[flock]\ncount = 4\nspecies = \"" + species +
                          "\"\nbehaviour = \"offset\"\nspread = [2, 1, 2]\nseed = 3\nroute = " +
                          route + "\n");
    const RecordTable rec = motion_record(scene, dir);
    const auto a = rows_of(rec, rec.text(0, "bird")), b = rows_of(rec, rec.text(1, "bird"));
    ASSERT_EQ(a.size(), b.size()) << species;
    ASSERT_GT(a.size(), 200u) << species;
    int differ = 0, held = 0, together = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      differ += rec.text(a[k], "style") != rec.text(b[k], "style");
      held += rec.text(a[k], "style") != "flap";
      if (k > 0)
        together += rec.text(a[k], "style") != rec.text(a[k - 1], "style") &&
                    rec.text(b[k], "style") != rec.text(b[k - 1], "style");
    }
    std::printf(
        "%s flock: first two birds' styles differ in %d of %zu frames (%d held), "
        "%d switches in the same frame\n",
        species.c_str(), differ, a.size(), held, together);
    EXPECT_GT(held, 0) << species;
    EXPECT_GE(double(differ) / double(a.size()), species == "albatross" ? 0.05 : 0.20) << species;
  }
}

namespace {

// The share of rows in style `style`.
double style_share(const RecordTable& rec, const std::string& style) {
  int n = 0;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) n += rec.text(i, "style") == style;
  return double(n) / double(rec.rows.size());
}

// Beats a second, from the phase column's advance.
double beat_rate(const RecordTable& rec, std::size_t from, std::size_t to) {
  double turns = 0;
  for (std::size_t i = from + 1; i <= to; ++i) turns += phase_step(rec, i) / 360;
  return turns / (rec.num(to, "time_s") - rec.num(from, "time_s"));
}
double beat_rate(const RecordTable& rec) {
  return beat_rate(rec, 0, rec.rows.size() - 1);
}

}  // namespace

// `auto` follows the species and its speed: a sparrow flap-glides when slow
// (Tobalske & Dial 1994's budgerigars) and bounds at cruise, more at 1.3 ×
// cruise (Tobalske 1995's starlings); an albatross soars; a pigeon flaps.
TEST(Styles, AutoFollowsTheSpeciesAndItsSpeed) {
  const fs::path dir = test_case_dir("motion_styles");
  const auto record = [&](const std::string& species, double speed) {
    const std::string name = species + "_auto_" + std::to_string(int(speed));
    return motion_record(scene_of(dir, name, species, 60, "route", kLevel60, {""},
                                  "speed = " + std::to_string(speed) + "\n"),
                         dir);
  };
  const RecordTable slow = record("sparrow", 6), cruise = record("sparrow", 10),
                    fast = record("sparrow", 13);
  std::printf("sparrow at 6 / 10 / 13 m/s: glide %.2f / %.2f / %.2f, bound %.2f / %.2f / %.2f\n",
              style_share(slow, "glide"), style_share(cruise, "glide"), style_share(fast, "glide"),
              style_share(slow, "bound"), style_share(cruise, "bound"), style_share(fast, "bound"));
  EXPECT_GT(style_share(slow, "glide"), 0.2);
  EXPECT_EQ(style_share(slow, "bound"), 0);
  EXPECT_EQ(style_share(cruise, "glide"), 0);
  EXPECT_GT(style_share(fast, "bound"), style_share(cruise, "bound"));
  EXPECT_GT(style_share(record("albatross", 15), "soar"), 0.9);
  EXPECT_EQ(style_share(record("pigeon", 12), "flap"), 1.0);
}

// Beats follow the power required (docs/motion-beyond.md, "Power"): a pigeon
// (auto = flap) beats faster and deeper at 0.6 × cruise than at cruise, and
// faster and deeper in a 10° climb than level (P/P_c = 2.74 there: beats
// × 2.74^(1/9) = 1.118, amplitude × 2.74^(2/9), the square of it); with
// flight_style = "flap" it keeps the cruise beat everywhere.
TEST(Power, BeatsAreFasterAndDeeperWhenSlowAndDeeperInAClimb) {
  const fs::path dir = test_case_dir("motion_styles");
  const std::string climb = "[[0, 20, 0], [20, 23.5, 0], [40, 27, 0], [60, 30.6, 0]]";
  const auto record = [&](const std::string& name, const std::string& route, double speed,
                          const std::string& style) {
    return motion_record(scene_of(dir, name, "pigeon", 60, "route", route, {style},
                                  "speed = " + std::to_string(speed) + "\n"),
                         dir);
  };
  const RecordTable cruise = record("pigeon_cruise", kLevel60, 12, ""),
                    slow = record("pigeon_slow", kLevel60, 7.2, ""),
                    climbing = record("pigeon_climb", climb, 12, ""),
                    fixed = record("pigeon_fixed", climb, 7.2, "flap");
  const std::size_t mid = 120;  // 2 s in: past the smoothing of the start
  // The climb's beats over its middle 3 s (the route's 5 s, 60 fps): clear
  // of the smoothing at its ends.
  const double climb_rate = beat_rate(climbing, 60, 240), level_rate = beat_rate(cruise, 60, 240);
  const double amp_ratio = climbing.num(mid, "amplitude") / cruise.num(mid, "amplitude");
  std::printf(
      "pigeon beats/s cruise %.3f slow %.3f, 10 deg climb %.3f (x %.4f) level %.3f; amplitude "
      "cruise %.4f slow %.4f climb %.4f (x %.4f) fixed %.4f\n",
      beat_rate(cruise), beat_rate(slow), climb_rate, climb_rate / level_rate, level_rate,
      cruise.num(mid, "amplitude"), slow.num(mid, "amplitude"), climbing.num(mid, "amplitude"),
      amp_ratio, fixed.num(mid, "amplitude"));
  EXPECT_NEAR(climb_rate / level_rate, 1.118, 0.005);
  EXPECT_NEAR(std::pow(climb_rate / level_rate, 2), amp_ratio, 0.005);
  EXPECT_NEAR(beat_rate(cruise), 7.0, 0.01);
  EXPECT_GT(beat_rate(slow), beat_rate(cruise) * 1.02);
  EXPECT_GT(slow.num(mid, "amplitude"), cruise.num(mid, "amplitude") * 1.05);
  EXPECT_GT(climbing.num(mid, "amplitude"), cruise.num(mid, "amplitude") * 1.1);
  EXPECT_NEAR(beat_rate(fixed), 7.0, 0.01);
  for (std::size_t i = 0; i < fixed.rows.size(); ++i)
    ASSERT_EQ(fixed.num(i, "amplitude"), 1.25) << "row " << i;
}

// The phase integrates the varying frequency (docs/motion-beyond.md,
// "Power"): on a route that climbs at 10° between two level stretches the
// beat quickens by about 1.118 in the climb and slows again, each frame's
// phase advance within 2 % of the last one's (no jump), and every switch of
// a bout (glide, bound) still comes at the top of the stroke: in the first
// row of a new style the phase has advanced no more than that frame's step
// past 0, after the climb too. The gull takes off first (its clock runs
// faster at rest); the last gull takes off on a level route, where the
// phase keeps its closed form.
TEST(Power, TheBeatQuickensInAClimbWithoutAJumpAndBoutsSwitchAtTheTop) {
  const fs::path dir = test_case_dir("motion_styles");
  const std::string climb =
      "[[0, 20, 0], [10, 20, 0], [20, 20, 0], [30, 20, 0], [40, 21.77, 0], [50, 23.53, 0],"
      " [60, 25.3, 0], [80, 25.3, 0], [100, 25.3, 0], [120, 25.3, 0]]";
  const std::string level = "[[0, 20, 0], [40, 20, 0], [80, 20, 0], [120, 20, 0]]";
  struct Case {
    const char* species;
    std::string route, extra;
    int fps;
  };
  for (const Case& c :
       {Case{"sparrow", climb, "", 240}, Case{"gull", climb, "takeoff = true\n", 60},
        Case{"gull", level, "takeoff = true\n", 60}}) {
    const std::string name = std::string(c.species) + "_quickens_" + std::to_string(c.fps) +
                             (c.route == level ? "_level" : "");
    const RecordTable rec =
        motion_record(scene_of(dir, name, c.species, c.fps, "route", c.route, {""}, c.extra), dir);
    ASSERT_GT(rec.rows.size(), 500u) << name;
    double climb_turns = 0, climb_s = 0, level_turns = 0, level_s = 0, worst_jump = 0;
    int switches = 0, off_top = 0;
    for (std::size_t i = 2; i < rec.rows.size(); ++i) {
      const double x = rec.num(i, "x"), step = phase_step(rec, i), dt = 1.0 / c.fps;
      if (x > 35 && x < 55) climb_turns += step / 360, climb_s += dt;
      if (x > 80 && x < 115) level_turns += step / 360, level_s += dt;
      if (rec.text(i, "style") != "takeoff")
        worst_jump = std::max(worst_jump, std::abs(step / phase_step(rec, i - 1) - 1));
      const std::string now = rec.text(i, "style"), before = rec.text(i - 1, "style");
      if (now == before || before == "takeoff") continue;
      ++switches;
      off_top += rec.num(i, "phase_deg") > step + 1e-6;  // the top at row i − 1 or after
    }
    const double quicker = (climb_turns / climb_s) / (level_turns / level_s);
    std::printf(
        "%s at %d fps: beats/s climb %.3f level %.3f (x %.4f); largest change of the phase "
        "step %.2f %%; %d switches, %d off the top of the stroke\n",
        name.c_str(), c.fps, climb_turns / climb_s, level_turns / level_s, quicker,
        100 * worst_jump, switches, off_top);
    EXPECT_NEAR(quicker, c.route == level ? 1.0 : 1.118, 0.01) << name;
    EXPECT_LT(worst_jump, 0.02) << name;
    EXPECT_GE(switches, 4) << name;
    EXPECT_EQ(off_top, 0) << name;
  }
}

// A gull (max climb 40°) on a route that climbs at 50° for a stretch: the
// body climbs at 40° there, one warning names the bird, the segment and the
// times, and `limited` = 1 in exactly those frames.
TEST(Limits, AClimbTooSteepIsFlownClampedWarnedOnceAndMarked) {
  const fs::path dir = test_case_dir("motion_styles");
  const fs::path scene =
      scene_of(dir, "steep", "gull", 60, "route",
               "[[0, 10, 0], [10, 10, 0], [20, 10, 0], [30, 10, 0], [34, 14.77, 0],"
               " [38, 19.53, 0], [42, 24.3, 0], [52, 24.3, 0], [62, 24.3, 0],"
               " [72, 24.3, 0]]",
               {""});
  const fs::path csv = dir / "steep.csv";
  const CommandRun r = run_wingbeat("motion " + scene.string() + " --csv " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  double from = 0, to = 0;
  ASSERT_TRUE(warned_once(r.output, "bird \"b0\": its route in route segment 2 of 3 climbs at 50°",
                          from, to));
  const RecordTable rec = parse_record(read_text(csv));
  const int marked = expect_limited_exactly(rec, from, to);
  double steepest = 0;
  for (std::size_t i = 0; i < rec.rows.size(); ++i)
    steepest = std::max(steepest, rec.num(i, "climb_deg"));
  std::printf("climb limited from %.2f s to %.2f s: %d of %zu frames, steepest %.3f deg\n", from,
              to, marked, rec.rows.size(), steepest);
  EXPECT_GT(marked, 20);
  EXPECT_NEAR(steepest, 40.0, 1e-6);
}

// The same limit on a [flock] (offset copies of the steep route): one line
// for the flock, as its bank warning is, with how many birds climb too
// steeply and the steepest; none per bird.
TEST(Limits, AFlockClimbingTooSteeplyIsWarnedInOneLine) {
  const fs::path dir = test_case_dir("motion_styles");
  const fs::path scene = dir / "steep_flock.toml";
  write_text(scene,
             "[clip]\nfps = 30\n[flock]\ncount = 3\nspecies = \"gull\"\nbehaviour = \"offset\"\n"
             "spread = [2, 0, 2]\nseed = 2\nroute = [[0, 10, 0], [10, 10, 0], [20, 10, 0], "
             "[30, 10, 0], [34, 14.77, 0], [38, 19.53, 0], [42, 24.3, 0], [52, 24.3, 0], "
             "[62, 24.3, 0], [72, 24.3, 0]]\n");
  const CommandRun r = run_wingbeat("motion " + scene.string() + " --frames 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string needle =
      "steep_flock.toml:3:1: warning: flock \"flock0\" to \"flock2\": 3 of the flock's 3 birds "
      "climb more steeply than their species can; the steepest, \"flock";
  const std::size_t at = r.output.find(needle);
  std::printf("%s\n", r.output.c_str());
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find(needle, at + 1), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("50° at ", at), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("in route segment 2 of 3 (its limit 40°", at), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("climbs at"), std::string::npos) << "a line per bird: " << r.output;
}
