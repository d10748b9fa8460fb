// The natural model beyond the paper (issue 14, docs/motion-beyond.md),
// checked on the motion record the way a biologist would check a film.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "record_table.h"

using namespace wingbeat::testing;
namespace fs = std::filesystem;

namespace {

constexpr const char* kPresets[] = {"sparrow", "pigeon", "gull", "albatross", "buzzard"};

// A level straight route of 80 m flown at the species' cruise speed.
fs::path level_scene(const fs::path& dir, const std::string& species) {
  const fs::path scene = dir / (species + "_level.toml");
  write_text(scene, "[clip]\nfps = 240\n[[bird]]\nname = \"b\"\nspecies = \"" + species +
                        "\"\nmodel = \"natural\"\n"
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
  const std::string needle = "bird \"tight\": its turn in route segment 2 of 3";
  const std::size_t at = r.output.find(needle);
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find(needle, at + 1), std::string::npos) << "warned twice: " << r.output;
  double from = 0, to = 0;
  ASSERT_EQ(std::sscanf(r.output.c_str() + r.output.find(" from ", at), " from %lf s to %lf s",
                        &from, &to),
            2)
      << r.output;
  const RecordTable rec = parse_record(read_text(csv));
  int marked = 0;
  for (std::size_t i = 0; i < rec.rows.size(); ++i) {
    const double t = rec.num(i, "time_s");
    const bool inside = t >= from - 0.005 && t <= to + 0.005;  // the warning's 2 decimals
    EXPECT_EQ(rec.num(i, "limited") == 1, inside) << "t = " << t;
    EXPECT_LE(std::abs(rec.num(i, "bank_deg")), 50.0 + 1e-9) << "t = " << t;
    marked += rec.num(i, "limited") == 1;
  }
  std::printf("limited from %.2f s to %.2f s: %d of %zu frames\n", from, to, marked,
              rec.rows.size());
  EXPECT_GT(marked, 5);
}
