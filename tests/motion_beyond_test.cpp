// The natural model beyond the paper (issue 14, docs/motion-beyond.md),
// checked on the motion record the way a biologist would check a film.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "motion_checks.h"

using namespace wingbeat::testing;
namespace fs = std::filesystem;

namespace {

constexpr const char* kPresets[] = {"sparrow", "pigeon", "gull", "albatross", "buzzard"};

// A level straight route of 80 m flown at the species' cruise speed.
fs::path level_scene(const fs::path& dir, const std::string& species) {
  const fs::path scene = dir / (species + "_level.toml");
  write_text(scene, "[clip]\nfps = 240\n[[bird]]\nname = \"b\"\nspecies = \"" + species +
                        "\"\nmodel = \"natural\"\nflight_style = \"flap\"\n"
                        "route = [[0, 20, 0], [30, 20, 0], [60, 20, 0], [90, 20, 0]]\n");
  return scene;
}

// St = f·A/U (Taylor, Nudds & Thomas 2003): f from the phase column's
// advance, A the left wingtip's peak-to-peak height, U the speed column,
// over whole beats after the first second.
double cruise_strouhal(const RecordTable& rec) {
  double lo = 1e9, hi = -1e9, speed = 0, turns = 0, t0 = 0, t1 = 0;
  int n = 0;
  for (std::size_t i = 1; i < rec.rows.size(); ++i) {
    const double t = rec.num(i, "time_s");
    if (t < 1.0) continue;
    if (n == 0) t0 = rec.num(i - 1, "time_s");
    t1 = t;
    double step = rec.num(i, "phase_deg") - rec.num(i - 1, "phase_deg");
    if (step < 0) step += 360;
    turns += step / 360;
    lo = std::min(lo, rec.num(i, "tip_l_y"));
    hi = std::max(hi, rec.num(i, "tip_l_y"));
    speed += rec.num(i, "speed");
    ++n;
  }
  const double f = turns / (t1 - t0);
  return n > 0 ? f * (hi - lo) / (speed / n) : 0;
}

}  // namespace

TEST(Strouhal, EveryPresetCruisesBetweenPointTwoAndPointThree) {
  const fs::path dir = test_case_dir("motion_beyond");
  for (const char* name : kPresets) {
    const RecordTable rec = motion_record(level_scene(dir, name), dir);
    ASSERT_GT(rec.rows.size(), 200u) << name;
    const double st = cruise_strouhal(rec);
    std::printf("%s St = %.3f (amplitude %s)\n", name, st, rec.text(0, "amplitude").c_str());
    EXPECT_GE(st, 0.2) << name;
    EXPECT_LE(st, 0.3) << name;
  }
}

namespace {

// The figure scenes, and their records as main made them before the
// Strouhal correction (tests/records).
constexpr const char* kFigureScenes[] = {
    "fig4_3",         "fig5_1_natural", "fig5_1_paper",     "fig5_2_natural",       "fig5_2_paper",
    "fig5_3_natural", "fig5_3_paper",   "paper_vs_natural", "keyframe_vs_generated"};

// The amplitude scales the inner wing's stroke (docs/motion-beyond.md).
bool is_flap_column(const std::string& c) {
  return c == "arm1_flap_deg";
}
bool is_wing_column(const std::string& c) {
  return c.rfind("arm", 0) == 0 || c.rfind("tip_", 0) == 0;
}

// One row against its committed copy: every column the same, but the flap
// angle of the inner wing times the row's amplitude (the hand wing's and the
// sweeps unscaled) and the wingtips that
// follow from them; where a blend runs (the flaps scaled before the
// quaternion blend), every wing column follows from them.
void expect_only_amplitude_differs(const RecordTable& now, const RecordTable& then, std::size_t i,
                                   const std::string& scene) {
  const double amplitude = now.num(i, "amplitude");
  const bool blending = !now.text(i, "from_mode").empty();
  for (const std::string& c : then.header) {
    const std::string where = scene + " row " + std::to_string(i + 1) + " " + c;
    const bool free = amplitude != 1 && (blending ? is_wing_column(c) : c.rfind("tip_", 0) == 0);
    if (free) continue;
    if (is_flap_column(c)) {
      EXPECT_NEAR(now.num(i, c), then.num(i, c) * amplitude, 1e-6) << where;
    } else if (char* end = nullptr; std::strtod(then.text(i, c).c_str(), &end),
                                    *end == '\0' && !then.text(i, c).empty()) {
      // Numbers within 1e-8 (or 1e-9 of themselves): the route's arc-length
      // inverse is searched exactly since session 7, which moves the tenth
      // digit; a change of motion moves far more.
      const double v = then.num(i, c);
      EXPECT_NEAR(now.num(i, c), v, std::max(1e-8, 1e-9 * std::abs(v))) << where;
    } else {
      EXPECT_EQ(now.text(i, c), then.text(i, c)) << where;
    }
  }
}

}  // namespace

TEST(FigureRecords, DifferFromTheCommittedOnesOnlyInTheFlapAmplitude) {
  const fs::path dir = test_case_dir("motion_beyond");
  for (const char* scene : kFigureScenes) {
    const RecordTable now =
        motion_record(source_path("scenes/" + std::string(scene) + ".toml"), dir);
    const RecordTable then =
        parse_record(read_text(source_path("tests/records/" + std::string(scene) + ".csv")));
    ASSERT_EQ(now.rows.size(), then.rows.size()) << scene;
    ASSERT_GT(then.rows.size(), 10u) << scene;
    int scaled = 0;
    for (std::size_t i = 0; i < now.rows.size(); ++i) {
      expect_only_amplitude_differs(now, then, i, scene);
      if (now.text(i, "model") != "natural") {
        EXPECT_EQ(now.num(i, "amplitude"), 1.0) << scene;
      }
      scaled += now.num(i, "amplitude") != 1;
    }
    std::printf("%s: %zu rows, %d with amplitude != 1\n", scene, now.rows.size(), scaled);
  }
}

// A gull (max bank 50°) at 12 m/s on a 90° turn of 5 m radius needs
// atan(12²/(5·9.81)) = 71°: flown clamped, one warning naming the bird, the
// segment and the times, and the record's `limited` set at those times only.
TEST(Limits, ATurnTooTightIsFlownClampedWarnedOnceAndMarked) {
  const fs::path dir = test_case_dir("motion_beyond");
  const fs::path scene = dir / "tight.toml";
  write_text(scene,
             "[clip]\nfps = 60\n[[bird]]\nname = \"tight\"\nspecies = \"gull\"\n"
             "route = [[0, 10, 0], [10, 10, 0], [20, 10, 0], [25, 10, 0], [27.76, 10, 0],"
             " [30, 10, 2.24], [30, 10, 5], [30, 10, 15], [30, 10, 25], [30, 10, 35]]\n");
  const fs::path csv = dir / "tight.csv";
  const CommandRun r = run_wingbeat("motion " + scene.string() + " --csv " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  double from = 0, to = 0;
  ASSERT_TRUE(warned_once(r.output, "bird \"tight\": its turn in route segment 2 of 3", from, to));
  const RecordTable rec = parse_record(read_text(csv));
  const int marked = expect_limited_exactly(rec, from, to);
  for (std::size_t i = 0; i < rec.rows.size(); ++i)
    EXPECT_LE(std::abs(rec.num(i, "bank_deg")), 50.0 + 1e-9) << "row " << i;
  std::printf("limited from %.2f s to %.2f s: %d of %zu frames\n", from, to, marked,
              rec.rows.size());
  EXPECT_GT(marked, 5);
}

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A gull (flight_style auto = flap-glide) on a route of three straight
// 20 m legs rising by `rise` metres each, at 60 fps; `seed_birds` more
// gulls on the same route, each its own [[bird]] (index = seed).
fs::path gull_scene(const fs::path& dir, const std::string& name, double rise, int birds = 1) {
  const fs::path scene = dir / (name + ".toml");
  std::string text = "[clip]\nfps = 60\n";
  for (int b = 0; b < birds; ++b) {
    const std::string y0 = std::to_string(20), y1 = std::to_string(20 + rise),
                      y2 = std::to_string(20 + 2 * rise), y3 = std::to_string(20 + 3 * rise);
    text += "[[bird]]\nname = \"g" + std::to_string(b) + "\"\nspecies = \"gull\"\n" +
            "route = [[0, " + y0 + ", 0], [20, " + y1 + ", 0], [40, " + y2 + ", 0], [60, " + y3 +
            ", 0]]\n";
  }
  write_text(scene, text);
  return scene;
}

// The glide pose (docs/motion-beyond.md) at a row's phase: the inner wing
// 5° above the horizontal (the gull's stroke offset 27.5° taken off), the
// hand in line, the sweeps of eqs. 4.4–4.5.
bool in_glide_pose(const RecordTable& rec, std::size_t i) {
  const double phi = rec.num(i, "phase_deg") * kDeg;
  const double arm1_sweep = std::sin(phi);  // eq. 4.4, degrees
  const double arm2_sweep = (phi < 3.14159265358979323846 ? -5.0 : -2.0) * std::sin(phi);  // 4.5
  return std::abs(rec.num(i, "arm1_flap_deg") - (5.0 - 27.5)) <= 1.0 &&
         std::abs(rec.num(i, "arm2_flap_deg")) <= 1.0 &&
         std::abs(rec.num(i, "arm1_sweep_deg") - arm1_sweep) <= 1.0 &&
         std::abs(rec.num(i, "arm2_sweep_deg") - arm2_sweep) <= 1.0;
}

}  // namespace

// A gull on a 60 m level route glides ≥ 30 % of the time, in ≥ 2 glides of
// ≥ 0.5 s each with every wing angle within 1° of the glide pose, and the
// record's style column says glide there.
TEST(FlapGlide, AGullOnALevelRouteGlidesAThirdOfTheTimeInSeveralGlides) {
  const fs::path dir = test_case_dir("motion_beyond");
  const RecordTable rec = motion_record(gull_scene(dir, "gull_glide_level", 0), dir);
  ASSERT_GT(rec.rows.size(), 250u);
  std::vector<double> glides;  // seconds held in the glide pose, per glide
  int held = 0;
  bool in = false;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) {
    // Held: the record says glide and every angle is the glide pose's (the
    // blend back's first frames are within 1° too, but flapping again).
    const bool now = rec.text(i, "style") == "glide" && in_glide_pose(rec, i);
    if (now) {
      ++held;
      if (!in) glides.push_back(0);
      glides.back() += 1.0 / 60.0;
    }
    in = now;
  }
  const double share = double(held) / double(rec.rows.size());
  const long long long_glides =
      std::count_if(glides.begin(), glides.end(), [](double s) { return s >= 0.5; });
  std::printf("gliding %.1f %% of %zu frames, %zu glides, %lld of >= 0.5 s\n", 100 * share,
              rec.rows.size(), glides.size(), long_glides);
  EXPECT_GE(share, 0.30);
  EXPECT_GE(long_glides, 2);
}

// Glides only where the route is level or descending: a steady 3 m per
// 20 m climb (8.5°) is flapped all the way.
TEST(FlapGlide, NoGlideInAClimb) {
  const fs::path dir = test_case_dir("motion_beyond");
  const RecordTable rec = motion_record(gull_scene(dir, "gull_glide_climb", 3), dir);
  ASSERT_GT(rec.rows.size(), 250u);
  int gliding = 0;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) gliding += rec.text(i, "style") != "flap";
  EXPECT_EQ(gliding, 0);
}

// The switches blend (spec §7): at 60 fps no joint's frame-to-frame turn
// exceeds the largest it makes while flapping steadily (the same gull with
// flight_style = "flap"), so nothing jumps.
TEST(FlapGlide, SwitchingMovesNoJointFasterThanFlapping) {
  const fs::path dir = test_case_dir("motion_beyond");
  const fs::path glide = gull_scene(dir, "gull_glide_steps", 0);
  const fs::path flap = dir / "gull_flap_steps.toml";
  std::string text = read_text(glide);
  text.insert(text.find("route"), "flight_style = \"flap\"\n");
  write_text(flap, text);
  const RecordTable gliding = motion_record(glide, dir), flapping = motion_record(flap, dir);
  for (int joint : {1, 2}) {
    const double g = largest_joint_step(gliding, joint), f = largest_joint_step(flapping, joint);
    std::printf("arm%d: largest step %.2f deg flap-gliding, %.2f deg flapping\n", joint, g, f);
    EXPECT_LE(g, f) << "arm" << joint;
  }
}

// Two gulls on the same route with different seeds (bird indices) do not
// glide in step: their style columns disagree in ≥ 20 % of the frames.
TEST(FlapGlide, TwoBirdsDoNotGlideInStep) {
  const fs::path dir = test_case_dir("motion_beyond");
  const RecordTable rec = motion_record(gull_scene(dir, "gull_glide_pair", 0, 2), dir);
  const auto a = rows_of(rec, "g0"), b = rows_of(rec, "g1");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 250u);
  int differ = 0, glide_a = 0, glide_b = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    differ += rec.text(a[k], "style") != rec.text(b[k], "style");
    glide_a += rec.text(a[k], "style") == "glide";
    glide_b += rec.text(b[k], "style") == "glide";
  }
  std::printf("styles differ in %d of %zu frames (glide %d and %d)\n", differ, a.size(), glide_a,
              glide_b);
  EXPECT_GT(glide_a, 0);
  EXPECT_GT(glide_b, 0);
  EXPECT_GE(double(differ) / double(a.size()), 0.20);
}
