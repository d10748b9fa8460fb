// Take-off, landing, head and tail beyond the paper (issue 14,
// docs/motion-beyond.md), checked on the motion record and the pose.
#include "motion/takeoff_landing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "geometry/bird_mesh.h"
#include "motion/flight.h"
#include "motion/world_attitude.h"
#include "motion_checks.h"
#include "record_table.h"
#include "scene/scene.h"

using namespace wingbeat;
using namespace wingbeat::testing;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

// A pigeon (cruise 12 m/s) rising off the ground, flying a level stretch and
// coming down to a perch 1.5 m up, 60 m on, at 60 fps; `ends` the extra keys.
fs::path pigeon_scene(const fs::path& dir, const std::string& name, const std::string& ends,
                      int fps = 60) {
  const fs::path scene = dir / (name + ".toml");
  write_text(scene, "[clip]\nfps = " + std::to_string(fps) +
                        "\n[[bird]]\nname = \"p\"\nspecies = \"pigeon\"\n" + ends +
                        "\nroute = [[0, 0, 0], [20, 4, 0], [40, 4, 0], [60, 1.5, 0]]\n");
  return scene;
}

// The record of a scene written as `name`.toml from `text` (60 fps, one bird).
RecordTable record_of(const std::string& name, const std::string& bird) {
  const fs::path dir = test_case_dir("takeoff_landing");
  const fs::path scene = dir / (name + ".toml");
  write_text(scene, "[clip]\nfps = 60\n[[bird]]\n" + bird);
  return motion_record(scene, dir);
}

// The body's pitch (nose above the horizon) at each frame of a scene's clip,
// from the posed body.
std::vector<double> body_pitch_deg(const fs::path& scene) {
  const scene::SceneDesc s = scene::load_scene(scene.string());
  const motion::Flight f = motion::plan(s.birds.at(0), s.clip);
  std::vector<double> out;
  for (int k = 1; k <= s.clip.frame_count; ++k) {
    const motion::Pose p = motion::pose(f, s.clip.time_of_frame(k));
    out.push_back(
        motion::world_attitude(p.part_to_world[motion::index(motion::Part::Body)].rotation).pitch /
        kDeg);
  }
  return out;
}

}  // namespace

// Take-off: at rest on the route's first point at the first frame, style
// takeoff while slower than cruise, cruise (12 m/s) reached by 1.5 s.
TEST(Takeoff, StartsAtRestAndReachesCruiseByOneAndAHalfSeconds) {
  const fs::path dir = test_case_dir("takeoff_landing");
  const RecordTable rec = motion_record(pigeon_scene(dir, "takeoff", "takeoff = true"), dir);
  ASSERT_GT(rec.rows.size(), 200u);
  EXPECT_LT(rec.num(0, "speed"), 1.0);
  EXPECT_NEAR(rec.num(0, "x"), 0, 1e-9);
  EXPECT_EQ(rec.text(0, "style"), "takeoff");
  double cruise_at = -1;
  for (std::size_t i = 0; i < rec.rows.size() && cruise_at < 0; ++i)
    if (rec.num(i, "speed") >= 12 - 1e-9) cruise_at = rec.num(i, "time_s");
  std::printf("speed %.3f m/s at the first frame, cruise reached at %.3f s\n", rec.num(0, "speed"),
              cruise_at);
  ASSERT_GE(cruise_at, 0);
  EXPECT_LE(cruise_at, 1.5);
  // Faster and harder beats while slow: the phase advances more per frame,
  // the amplitude column is above the species' own.
  const double cruise_amplitude = rec.num(rec.rows.size() / 2, "amplitude");
  EXPECT_GT(rec.num(0, "amplitude"), 1.15 * cruise_amplitude);
  auto phase_step = [&](std::size_t i) {
    const double d = rec.num(i + 1, "phase_deg") - rec.num(i, "phase_deg");
    return d < 0 ? d + 360 : d;
  };
  EXPECT_GT(phase_step(0), 1.25 * phase_step(rec.rows.size() / 2));
  // Nose up at rest: 30° above the route's climb.
  const std::vector<double> pitch = body_pitch_deg(pigeon_scene(dir, "takeoff", "takeoff = true"));
  EXPECT_NEAR(pitch[0] - rec.num(0, "climb_deg"), 30, 0.5);
}

// Landing: at rest on the last point at the last frame, body pitched ≥ 30°
// in the flare (its last half), wings spread forward, tail lowered and fanned.
TEST(Landing, ComesToRestOnTheLastPointWithAFlare) {
  const fs::path dir = test_case_dir("takeoff_landing");
  const fs::path scene = pigeon_scene(dir, "landing", "landing = true");
  const RecordTable rec = motion_record(scene, dir);
  const std::size_t last = rec.rows.size() - 1;
  const double end_time = rec.num(last, "time_s");
  std::printf("last frame: speed %.3f m/s at (%.3f, %.3f, %.3f), style %s\n",
              rec.num(last, "speed"), rec.num(last, "x"), rec.num(last, "y"), rec.num(last, "z"),
              rec.text(last, "style").c_str());
  EXPECT_LT(rec.num(last, "speed"), 0.5);
  EXPECT_NEAR(rec.num(last, "x"), 60, 0.05);
  EXPECT_NEAR(rec.num(last, "y"), 1.5, 0.05);
  EXPECT_EQ(rec.text(last, "style"), "landing");
  const std::vector<double> pitch = body_pitch_deg(scene);
  double least = 1e9;
  for (std::size_t i = 0; i <= last; ++i)
    if (rec.num(i, "time_s") >= end_time - motion::kFlareSeconds / 2)
      least = std::min(least, pitch[i]);
  std::printf(
      "body pitch in the flare >= %.1f deg; last frame arm1 sweep %.1f, tail pitch %.1f, "
      "spread %.1f deg\n",
      least, rec.num(last, "arm1_sweep_deg"), rec.num(last, "tail_pitch_deg"),
      rec.num(last, "tail_spread_deg"));
  EXPECT_GE(least, 30);
  EXPECT_GE(rec.num(last, "arm1_sweep_deg"), 20);   // spread forward
  EXPECT_GE(rec.num(last, "arm1_flap_deg"), 0);     // and high (before the stroke offset)
  EXPECT_LE(rec.num(last, "tail_pitch_deg"), -20);  // lowered
  EXPECT_GE(rec.num(last, "tail_spread_deg"), 40);  // fanned
}

// The derived clip includes both ends: each costs a third of its 1.2 s more
// than flying it at cruise, and the landed bird sits kSettleSeconds.
TEST(TakeoffLanding, TheDerivedClipIncludesBothEnds) {
  const fs::path dir = test_case_dir("takeoff_landing");
  const scene::SceneDesc plain = scene::load_scene(pigeon_scene(dir, "plain", "").string());
  const scene::SceneDesc both =
      scene::load_scene(pigeon_scene(dir, "both", "takeoff = true\nlanding = true").string());
  const double extra = both.clip.duration() - plain.clip.duration();
  std::printf("clip %.3f s plain, %.3f s with take-off and landing\n", plain.clip.duration(),
              both.clip.duration());
  EXPECT_NEAR(extra, 2 * motion::kEndsSeconds / 3 + motion::kSettleSeconds, 1.5 / 60);
}

namespace {

// Take-off → cruise → landing at `fps`: no arm joint turns further between
// frames than it does in steady cruise flapping, scaled by how much faster
// (phase advance) and harder (amplitude) it beats in that frame, nor in the
// flare unscaled; the head's and tail's columns change by at most 180°/s.
void expect_no_joint_jumps(int fps) {
  const fs::path dir = test_case_dir("takeoff_landing");
  const std::string at = std::to_string(fps);
  // flight_style = "flap": the beats do not follow the power required
  // (power.h), whose amplitude rises and falls with this route's climbs and
  // has its own no-jump test (motion_styles_test); here only the ends blend.
  const std::string flap = "flight_style = \"flap\"\n";
  const RecordTable rec = motion_record(
      pigeon_scene(dir, "steps" + at, flap + "takeoff = true\nlanding = true", fps), dir);
  const RecordTable steady = motion_record(pigeon_scene(dir, "steady" + at, flap, fps), dir);
  auto change = [](const RecordTable& r, std::size_t i, int joint) {
    const std::string f = joint == 1 ? "arm1_flap_deg" : "arm2_flap_deg";
    const std::string s = joint == 1 ? "arm1_sweep_deg" : "arm2_sweep_deg";
    const double f0 = r.num(i - 1, f) * kDeg, s0 = r.num(i - 1, s) * kDeg;
    const double f1 = r.num(i, f) * kDeg, s1 = r.num(i, s) * kDeg;
    // Each joint's span direction (cos f cos s, sin f, cos f sin s), spec §3.
    const double dot = std::cos(f0) * std::cos(s0) * std::cos(f1) * std::cos(s1) +
                       std::sin(f0) * std::sin(f1) +
                       std::cos(f0) * std::sin(s0) * std::cos(f1) * std::sin(s1);
    return std::acos(std::clamp(dot, -1.0, 1.0)) / kDeg;
  };
  auto phase_step = [](const RecordTable& r, std::size_t i) {
    const double d = r.num(i, "phase_deg") - r.num(i - 1, "phase_deg");
    return d < 0 ? d + 360 : d;
  };
  const double steady_phase = phase_step(steady, 1), steady_amp = steady.num(0, "amplitude");
  for (int joint : {1, 2}) {
    double most_steady = 0, worst = 0;
    for (std::size_t i = 1; i < steady.rows.size(); ++i)
      most_steady = std::max(most_steady, change(steady, i, joint));
    for (std::size_t i = 1; i < rec.rows.size(); ++i) {
      const double faster =
          std::max(phase_step(rec, i), i > 1 ? phase_step(rec, i - 1) : 0.0) / steady_phase;
      const double harder =
          std::max(rec.num(i, "amplitude"), rec.num(i - 1, "amplitude")) / steady_amp;
      worst = std::max(worst, change(rec, i, joint) / (std::max(1.0, faster * harder)));
    }
    // The flare blends the beat out: there the steps stay within steady
    // flapping's without any scaling (an instant switch would not).
    const double rest = rec.num(rec.rows.size() - 1, "time_s") - motion::kSettleSeconds;
    double flare = 0;
    for (std::size_t i = 1; i < rec.rows.size(); ++i)
      if (rec.num(i, "time_s") >= rest - motion::kFlareSeconds)
        flare = std::max(flare, change(rec, i, joint));
    std::printf(
        "arm%d: largest scaled step %.2f deg, in the flare %.2f deg, steady flapping "
        "%.2f deg\n",
        joint, worst, flare, most_steady);
    EXPECT_LE(worst, most_steady + 1e-6) << "arm" << joint;
    EXPECT_LE(flare, most_steady) << "arm" << joint;
  }
  double tail = 0;
  for (std::size_t i = 1; i < rec.rows.size(); ++i)
    for (const char* c : {"tail_pitch_deg", "tail_spread_deg", "head_pitch_deg", "head_roll_deg"})
      tail = std::max(tail, std::abs(rec.num(i, c) - rec.num(i - 1, c)));
  std::printf("largest head/tail column step %.2f deg at %d fps\n", tail, fps);
  EXPECT_LE(tail, 180.0 / fps);
}

}  // namespace

// At 60 fps (the rate), and at 240 fps, where a pigeon's steady beat
// turns its joints 4× less a frame and so leaves less room to hide a jump.
TEST(TakeoffLanding, NoJointJumpsAtSixtyFps) {
  expect_no_joint_jumps(60);
}
TEST(TakeoffLanding, NoJointJumpsAtTwoHundredFortyFps) {
  expect_no_joint_jumps(240);
}

// Gaze: on a banked circle the head's world roll stays within 20 % of the
// bank wherever |bank| > 10°, and the head looks a few degrees into the turn.
TEST(Head, StabilisesTheGazeInATurn) {
  const RecordTable rec = record_of(
      "circle",
      "species = \"pigeon\"\nspeed = 8\n"
      "waypoints = [[6, 5, 0], [0, 5, 6], [-6, 5, 0], [0, 5, -6], [6, 5, 0], [0, 5, 6]]\n");
  int banked = 0, into = 0;
  double worst = 0;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) {
    const double bank = rec.num(i, "bank_deg");
    if (std::abs(bank) <= 10) continue;
    ++banked;
    worst = std::max(worst, std::abs(rec.num(i, "head_roll_deg")) / std::abs(bank));
    // Into the turn: a right bank (> 0) turns the heading down.
    double look = rec.num(i, "head_yaw_deg") - rec.num(i, "heading_deg");
    look = std::remainder(look, 360.0);
    if (look * bank < 0 && std::abs(look) >= 1 && std::abs(look) <= 6 + 1e-6) ++into;
  }
  std::printf("%d banked frames: head roll <= %.3f of the bank; looking into the turn in %d\n",
              banked, worst, into);
  ASSERT_GT(banked, 100);
  EXPECT_LE(worst, 0.2);
  EXPECT_EQ(into, banked);
}

// The tail fans at low speed: a pigeon at 6 m/s (half its cruise) spreads it
// more than at cruise, and lowers it in a climb.
TEST(Tail, FansAtLowSpeedAndLowersInAClimb) {
  const std::string route = "route = [[0, 2, 0], [10, 5, 0], [20, 8, 0], [30, 11, 0]]\n";
  const RecordTable s = record_of("slow", "species = \"pigeon\"\nspeed = 6\n" + route);
  const RecordTable c = record_of("cruise", "species = \"pigeon\"\n" + route);
  const std::size_t i = s.rows.size() / 2, j = c.rows.size() / 2;
  std::printf(
      "tail spread %.1f deg at 6 m/s, %.1f deg at 12 m/s; pitch %.1f deg in a %.1f deg "
      "climb\n",
      s.num(i, "tail_spread_deg"), c.num(j, "tail_spread_deg"), c.num(j, "tail_pitch_deg"),
      c.num(j, "climb_deg"));
  EXPECT_GT(s.num(i, "tail_spread_deg"), c.num(j, "tail_spread_deg") + 10);
  EXPECT_LT(c.num(j, "tail_pitch_deg"), -1);
}

// The tail mesh fans: the outer feathers turn out by the spread about the
// root's centre (0.06 body lengths ahead of the rump pivot, body_mesh.cpp),
// measured on the back half of the tail, vertex for vertex.
TEST(Tail, TheMeshFansByTheSpread) {
  const motion::Species& pigeon = *motion::find_species("pigeon");
  const geometry::BirdModel m = geometry::build_bird(pigeon);
  ASSERT_EQ(m.tail_fans.size(), static_cast<std::size_t>(geometry::kTailFanLevels));
  const geometry::Mesh& closed = m.parts[motion::index(motion::Part::Tail)];
  const geometry::Mesh& fanned = m.tail_fans.back();
  ASSERT_EQ(closed.positions.size(), fanned.positions.size());
  const double zc = 0.06 * pigeon.rig.body_length;
  double reach = 0;
  for (const glm::vec3& p : closed.positions) reach = std::max(reach, zc - p.z);
  auto angle = [zc](const glm::vec3& p) { return std::atan2(std::abs(p.x), zc - p.z) / kDeg; };
  double most_closed = 0, most_fanned = 0;
  for (std::size_t i = 0; i < closed.positions.size(); ++i) {
    if (zc - closed.positions[i].z < 0.5 * reach) continue;
    most_closed = std::max(most_closed, angle(closed.positions[i]));
    most_fanned = std::max(most_fanned, angle(fanned.positions[i]));
  }
  const double spread =
      static_cast<double>(m.tail_fan_step) * static_cast<double>(m.tail_fans.size()) / kDeg;
  std::printf("outer feathers at %.1f deg closed, %.1f deg fanned by %.1f deg\n", most_closed,
              most_fanned, spread);
  EXPECT_NEAR(most_fanned - most_closed, spread, 0.05 * spread);
  EXPECT_EQ(geometry::tail_fan_index(m, 0), -1);
  EXPECT_EQ(geometry::tail_fan_index(m, spread * kDeg), static_cast<int>(m.tail_fans.size()) - 1);
}

// A flap-gliding gull (its own style) beats through its take-off and its
// landing up to the flare: no run of ≥ 6 frames there holds the hand wing in
// line (the glide pose's arm2 flap 0), while cruise still has its glides.
TEST(TakeoffLanding, AGullGlidesOnlyInCruise) {
  const RecordTable rec =
      record_of("gull_ends",
                "species = \"gull\"\ntakeoff = true\nlanding = true\n"
                "route = [[0, 20, 0], [30, 20, 0], [60, 20, 0], [90, 20, 0]]\n");
  const double rest = rec.num(rec.rows.size() - 1, "time_s") - motion::kSettleSeconds;
  int run = 0, longest = 0, glides = 0;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) {
    glides += rec.text(i, "style") == "glide";
    const bool end = rec.text(i, "style") != "glide" && rec.text(i, "style") != "flap" &&
                     rec.num(i, "time_s") < rest - motion::kFlareSeconds;
    run = end && std::abs(rec.num(i, "arm2_flap_deg")) < 0.5 ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  std::printf("%d glide rows in cruise; longest held hand in the ends %d frames\n", glides,
              longest);
  EXPECT_GT(glides, 0);
  EXPECT_LT(longest, 6);
}

// `takeoff` and `landing` on a [flock]: every bird starts at rest on its own
// route's first point and comes to rest on its own last point before the
// derived clip ends, whether its route is an offset copy (then start and
// end share the bird's offset from the template) or simulated with the
// flock (then every bird lands at the same time, its route as long as it
// flies in the simulated seconds).
TEST(TakeoffLanding, EachFlockBirdTakesOffAndLandsAtItsOwnRoutesEnds) {
  const fs::path dir = test_case_dir("takeoff_landing");
  for (const std::string behaviour : {"offset", "flock"}) {
    const fs::path scene = dir / ("flock_" + behaviour + ".toml");
    write_text(scene, "[clip]\nfps = 30\n[flock]\ncount = 4\nspecies = \"pigeon\"\nbehaviour = \"" +
                          behaviour +
                          "\"\nspread = [4, 1, 4]\nseed = 5\ntakeoff = true\nlanding = true\n"
                          "route = [[0, 0, 0], [20, 4, 0], [40, 4, 0], [60, 1.5, 0]]\n");
    const RecordTable rec = motion_record(scene, dir);
    std::vector<glm::dvec3> starts;
    double slowest_start = 0, slowest_end = 0, rest_moved = 0, offset_error = 0, landed_last = 0;
    for (int b = 0; b < 4; ++b) {
      const auto rows = rows_of(rec, "flock" + std::to_string(b));
      ASSERT_GT(rows.size(), 100u) << behaviour;
      const auto at = [&](std::size_t i) {
        return glm::dvec3(rec.num(i, "x"), rec.num(i, "y"), rec.num(i, "z"));
      };
      const std::size_t first = rows.front(), last = rows.back();
      EXPECT_EQ(rec.text(first, "style"), "takeoff") << behaviour << b;
      EXPECT_EQ(rec.text(last, "style"), "landing") << behaviour << b;
      slowest_start = std::max(slowest_start, rec.num(first, "speed"));
      slowest_end = std::max(slowest_end, rec.num(last, "speed"));
      // At rest on the perch for the last 0.1 s.
      for (std::size_t k = rows.size() - 3; k < rows.size(); ++k)
        rest_moved = std::max(rest_moved, glm::length(at(rows[k]) - at(last)));
      for (std::size_t k = 0; k < rows.size(); ++k)
        if (rec.num(rows[k], "speed") > 0)
          landed_last = std::max(landed_last, rec.num(rows[k], "time_s"));
      if (behaviour == "offset")  // the same offset from the template's start and end
        offset_error = std::max(offset_error, glm::length((at(first) - glm::dvec3(0, 0, 0)) -
                                                          (at(last) - glm::dvec3(60, 1.5, 0))));
      starts.push_back(at(first));
    }
    double closest = 1e30;
    for (std::size_t a = 0; a < starts.size(); ++a)
      for (std::size_t b = a + 1; b < starts.size(); ++b)
        closest = std::min(closest, glm::length(starts[a] - starts[b]));
    const double end = rec.num(rec.rows.size() - 1, "time_s");
    std::printf(
        "%s flock: speed at most %.3f m/s at the first frame, %.3f at the last; at rest from "
        "%.2f s (clip ends %.2f s), moved %.2g m there; starts at least %.2f m apart; offset "
        "error %.2g m\n",
        behaviour.c_str(), slowest_start, slowest_end, landed_last, end, rest_moved, closest,
        offset_error);
    EXPECT_LT(slowest_start, 1.0) << behaviour;
    EXPECT_LT(slowest_end, 0.5) << behaviour;
    EXPECT_LT(rest_moved, 1e-9) << behaviour;
    EXPECT_LE(landed_last, end - 0.1) << behaviour;
    EXPECT_GT(closest, 0.5) << behaviour;
    EXPECT_LT(offset_error, 1e-6) << behaviour;
  }
}
