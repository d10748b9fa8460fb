// The `wingbeat` command end to end: the motion record, the plot, exit codes
// and messages for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "test_support.h"

using namespace wingbeat::testing;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, sep)) out.push_back(cell);
  if (!line.empty() && line.back() == sep) out.push_back("");
  return out;
}

}  // namespace

TEST(MotionCommand, CsvHasEveryColumnInOrderAndParses) {
  const fs::path dir = temp_dir("csv");
  const fs::path csv = dir / "fig5_2.csv";
  const CommandRun r = run_wingbeat("motion " + source_path("scenes/fig5_2_natural.toml") + " --csv " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::stringstream in(read_text(csv));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> expected = {"frame",
                                             "time_s",
                                             "bird",
                                             "model",
                                             "mode",
                                             "from_mode",
                                             "alpha",
                                             "phase_deg",
                                             "x",
                                             "y",
                                             "z",
                                             "speed",
                                             "heading_deg",
                                             "climb_deg",
                                             "bank_deg",
                                             "arm1_flap_deg",
                                             "arm2_flap_deg",
                                             "arm1_sweep_deg",
                                             "arm2_sweep_deg",
                                             "tip_l_x",
                                             "tip_l_y",
                                             "tip_l_z",
                                             "tip_r_x",
                                             "tip_r_y",
                                             "tip_r_z",
                                             "species",
                                             "span_m",
                                             "style",
                                             "head_yaw_deg",
                                             "head_pitch_deg",
                                             "head_roll_deg",
                                             "tail_pitch_deg",
                                             "tail_spread_deg",
                                             "limited",
                                             "amplitude"};
  EXPECT_EQ(split(line, ','), expected);
  int rows = 0, last_frame = 0;
  while (std::getline(in, line)) {
    const auto cells = split(line, ',');
    ASSERT_EQ(cells.size(), expected.size()) << line;
    const int frame = std::stoi(cells[0]);
    EXPECT_EQ(frame, last_frame + 1);
    last_frame = frame;
    EXPECT_EQ(cells[3], "natural");
    EXPECT_TRUE(cells[4] == "level" || cells[4] == "ascent" || cells[4] == "descent") << cells[4];
    EXPECT_TRUE(cells[5].empty() || cells[5] == "level" || cells[5] == "ascent" || cells[5] == "descent");
    for (size_t c : {1,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15, 16, 17, 18,
                     19, 20, 21, 22, 23, 24, 26, 28, 29, 30, 31, 32, 33, 34}) {
      size_t used = 0;
      const double v = std::stod(cells[c], &used);
      EXPECT_EQ(used, cells[c].size()) << expected[c] << " = " << cells[c];
      EXPECT_TRUE(std::isfinite(v));
    }
    EXPECT_NEAR(std::stod(cells[11]), 12.0, 1e-6);  // speed column: natural keeps 12 m/s
    ++rows;
  }
  // The clip lasts as long as the bird takes to fly the 32.9 m hump at 12 m/s.
  EXPECT_EQ(rows, last_frame);
  EXPECT_NEAR(rows / 24.0, 32.95 / 12.0, 0.05);
}

TEST(MotionCommand, PlotIsAPngOfTheCurves) {
  const fs::path dir = temp_dir("plot");
  const CommandRun r = run_wingbeat("motion " + source_path("scenes/fig5_2_paper.toml") + " --plot " +
                             (dir / "curves.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(fs::file_size(dir / "curves.png"), 20000u);
}

TEST(MotionCommand, BadRouteNamesFileLineColumnAndKeyAndWritesNothing) {
  const fs::path dir = temp_dir("badroute");
  write_text(dir / "x.toml",
             "[clip]\nfps = 24\n\n[[bird]]\nspecies = \"gull\"\nroute = [[0,0,0],[1,0,0],[2,0,0],[3,0,0],[4,0,0]]\n");
  const CommandRun r = run_wingbeat("motion " + (dir / "x.toml").string() + " --csv " + (dir / "o.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("x.toml:6:9: error: bird[0].route: needs 4 or 3n+1 points, got 5"), std::string::npos)
      << r.output;
  EXPECT_EQ(count_files(dir), 1u);  // only the scene itself
}

TEST(MotionCommand, NegativeSpeedAndFpsAreRejected) {
  const fs::path dir = temp_dir("badnumbers");
  write_text(dir / "speed.toml", "[[bird]]\nspeed = -3\nroute = [[0,0,0],[1,0,0],[2,0,0],[3,0,0]]\n");
  write_text(dir / "fps.toml", "[clip]\nfps = -24\n[[bird]]\nroute = [[0,0,0],[1,0,0],[2,0,0],[3,0,0]]\n");
  for (const char* f : {"speed.toml", "fps.toml"}) {
    const CommandRun r = run_wingbeat("motion " + (dir / f).string() + " --csv " + (dir / "o.csv").string());
    EXPECT_EQ(r.exit_code, 2) << f;
    EXPECT_NE(r.output.find(std::string(f) + ":"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "o.csv"));
  }
}

TEST(MotionCommand, UnknownSubcommandOrFlagIsExitTwo) {
  EXPECT_EQ(run_wingbeat("fly").exit_code, 2);
  EXPECT_EQ(run_wingbeat("motion " + source_path("scenes/fig5_1_natural.toml") + " --bogus").exit_code, 2);
}
