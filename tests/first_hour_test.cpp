// What a new user tripped over in their first hour (issue 19), through the
// real command: warnings for a flight that is not what was meant, bad frames
// and output paths refused before any work, like-for-like comparisons,
// captions that stay in their panel, GIF timing and "did you mean".
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <string>

#include "figure/panel_grid.h"
#include "frames/frame_reader.h"
#include "frames/gif_delays.h"
#include "test_support.h"

using namespace wingbeat;
using namespace wingbeat::testing;
namespace fs = std::filesystem;

namespace {

int count_of(const std::string& text, const std::string& part) {
  int n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// The run succeeded and warned once, with `warning` (the whole line or a part).
void expect_one_warning(const CommandRun& r, const std::string& warning) {
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(count_of(r.output, "warning:"), 1) << r.output;
  EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;
}

bool empty_folder(const fs::path& dir) {
  return !fs::exists(dir) || fs::directory_iterator(dir) == fs::directory_iterator();
}

// Bird pixels (ID > 0) of one panel of a still: their bounding box width.
int mask_width(const image::FrameImage& img, const image::PanelRect& r) {
  int x0 = r.x + r.width, x1 = -1;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x)
      if (img.id[size_t(y) * img.width + x] > 0) x0 = std::min(x0, x), x1 = std::max(x1, x);
  return x1 >= x0 ? x1 - x0 + 1 : 0;
}

}  // namespace

// Point 2: the natural bird of a 5 s clip reaches the end of its 35 m route at
// 3.5 s; one warning names it, the time and how far it flies on.
TEST(FirstHour, ABirdThatLeavesItsRouteEarlyIsWarnedOnce) {
  const fs::path dir = test_case_dir("first_hour");
  write_text(dir / "s.toml",
             "[clip]\nduration = 5\n"
             "[[bird]]\nname = \"natural\"\nspeed = 10\n"
             "route = [[0, 5, 0], [10, 5, 0], [20, 5, 0], [35, 5, 0]]\n");
  const CommandRun r =
      run_wingbeat("motion " + (dir / "s.toml").string() + " --csv " + (dir / "m.csv").string());
  expect_one_warning(r,
                     "s.toml:3:1: warning: bird \"natural\": reaches the end of its route at "
                     "3.50 s and flies straight on for 1.46 s (14.6 m past the end)");
}

// Point 8: a 6 m circle at 12 m/s needs atan(12² / (9.81 · 6)) = 68° of bank,
// more than the pigeon's 60°; a route 6.5 m below the ground. One warning
// each, naming the bird, the segment, the time and the amount.
TEST(FirstHour, TooMuchBankAndFlyingUndergroundAreWarned) {
  const fs::path dir = test_case_dir("first_hour");
  write_text(dir / "s.toml",
             "[clip]\nduration = 3\n"
             "[[bird]]\nname = \"pigeon\"\nspecies = \"pigeon\"\nspeed = 12\n"
             "waypoints = [[6, 5, 0], [4.243, 5, 4.243], [0, 5, 6], [-4.243, 5, 4.243], [-6, 5, "
             "0], [-4.243, 5, -4.243], [0, 5, -6], [4.243, 5, -4.243], [6, 5, 0], [4.243, 5, "
             "4.243], [0, 5, 6], [-4.243, 5, 4.243], [-6, 5, 0], [-4.243, 5, -4.243], [0, 5, -6], "
             "[4.243, 5, -4.243], [6, 5, 0]]\n"
             "[[bird]]\nname = \"mole\"\nspeed = 10\n"
             "route = [[0, -6.5, 0], [10, -6.5, 0], [20, -6.5, 0], [30, -6.5, 0]]\n");
  const CommandRun r = run_wingbeat("motion " + (dir / "s.toml").string() + " --frames 1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(count_of(r.output, "warning: bird \"pigeon\": its turn in route segment "), 1)
      << r.output;
  EXPECT_NE(r.output.find("more than the pigeon's limit of 60°"), std::string::npos) << r.output;
  // The bank needed: 68° give or take 3° (the waypoints, 45° apart, make a
  // Catmull–Rom spline that is nearly the circle).
  const auto at = r.output.find("needs a ");
  ASSERT_NE(at, std::string::npos) << r.output;
  const int needed = std::stoi(r.output.substr(at + 8, 2));
  EXPECT_GE(needed, 65);
  EXPECT_LE(needed, 71);
  EXPECT_EQ(count_of(r.output,
                     "s.toml:8:1: warning: bird \"mole\": flies under the ground "
                     "(y = 0.00) from 0.00 s to 2.96 s, 6.50 m deep"),
            1)
      << r.output;
}

// Point 3: `still --frame` outside the clip is refused as `render --frames`
// is: exit 2, the clip's range, nothing written.
TEST(FirstHour, StillRefusesAFrameOutsideTheClip) {
  const fs::path dir = test_case_dir("first_hour");
  const std::string scene = source_path("scenes/fig5_3_natural.toml");
  for (const std::string frame : {"9999", "0", "-3"}) {
    const CommandRun r =
        run_wingbeat("still " + scene + " " + source_path("scenes/fig5_3_paper.toml") +
                     " --layout compare --frame " + frame + " -o " + (dir / "out/c.png").string());
    EXPECT_EQ(r.exit_code, 2) << frame << ": " << r.output;
    EXPECT_NE(r.output.find("--frame: frame " + frame + " is outside the clip's frames 1-"),
              std::string::npos)
        << r.output;
    EXPECT_TRUE(empty_folder(dir / "out")) << frame;
  }
}

// Point 4: an output path that cannot be written is bad input, found before
// any work: exit 2, no frame rendered (the preview failed after the last one).
TEST(FirstHour, UnwritableOutputPathsExitTwoBeforeWork) {
  const fs::path dir = test_case_dir("first_hour");
  const std::string scene = source_path("scenes/fig5_1_natural.toml");
  const CommandRun preview =
      run_wingbeat("render " + scene + " --frames 1-2 --resolution 32x18 --spp 1 --out " +
                   (dir / "f/frame.####.png").string() + " --preview /proc/self/p.gif");
  EXPECT_EQ(preview.exit_code, 2) << preview.output;
  EXPECT_NE(preview.output.find("output folder '/proc/self'"), std::string::npos) << preview.output;
  EXPECT_TRUE(empty_folder(dir / "f"));
  const CommandRun csv = run_wingbeat("motion " + scene + " --csv /proc/self/m.csv");
  EXPECT_EQ(csv.exit_code, 2) << csv.output;
  EXPECT_NE(csv.output.find("output folder '/proc/self'"), std::string::npos) << csv.output;
}

// Point 9: one rule for frame patterns: `--out f.png` is refused as
// `output.pattern = "f.png"` is, before any frame.
TEST(FirstHour, OutWithoutHashesIsRefusedAsInAScene) {
  const fs::path dir = test_case_dir("first_hour");
  const CommandRun r =
      run_wingbeat("render " + source_path("scenes/fig5_1_natural.toml") +
                   " --frames 1 --resolution 32x18 --spp 1 --out " + (dir / "f.png").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--out: needs a run of '#' for the frame number"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "f.png"));
  EXPECT_FALSE(fs::exists(dir / "f.0001.png"));
}

// Point 9: a 24 fps preview plays at 24 fps: its delays alternate 4 and 5 cs
// and 24 frames last exactly one second (4 cs each made 0.96 s, 25 fps).
TEST(FirstHour, GifPreviewOfA24FpsClipLastsOneSecondPer24Frames) {
  const fs::path dir = test_case_dir("first_hour");
  const CommandRun r =
      run_wingbeat("render " + source_path("scenes/turntable_gull.toml") +
                   " --frames 1-24 --resolution 32x18 --spp 1 --quiet --out " +
                   (dir / "f/frame.####.png").string() + " --preview " + (dir / "p.gif").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<int> delays = image::read_gif_delays((dir / "p.gif").string());
  ASSERT_EQ(delays.size(), 24u);
  EXPECT_EQ(std::accumulate(delays.begin(), delays.end(), 0), 100);
  for (int d : delays) EXPECT_TRUE(d == 4 || d == 5) << d;
}

// Point 9: a mistyped flag gets a suggestion, as a mistyped scene key does.
TEST(FirstHour, MistypedFlagsGetASuggestion) {
  const CommandRun r = run_wingbeat("compare a.png b.png --fial 3");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("did you mean '--fail'?"), std::string::npos) << r.output;
  const CommandRun still = run_wingbeat("still s.toml -o s.png --layuot sheet");
  EXPECT_NE(still.output.find("did you mean '--layout'?"), std::string::npos) << still.output;
}

// Point 7: `--title ""` means no title: where the strobe's title box was
// drawn (dark, 0.02) the sky shows.
TEST(FirstHour, AnEmptyTitleDrawsNone) {
  const fs::path dir = test_case_dir("first_hour");
  const CommandRun r = run_wingbeat(
      "still " + source_path("scenes/fig5_1_natural.toml") + " -o " + (dir / "s.exr").string() +
      " --layout strobe --count 2 --resolution 320x180 --spp 1 --title ''");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const image::FrameImage img = image::read_frame((dir / "s.exr").string());
  double sum = 0;
  int n = 0;
  for (int y = 14; y < 30; ++y)
    for (int x = 14; x < 120; ++x, ++n) sum += img.rgba[4 * (size_t(y) * img.width + x) + 2];
  EXPECT_GT(sum / n, 0.2);  // blue sky, not the title's dark box
}

// Point 2: compare panels share one framing by default. Two albatrosses fly
// the same way, one 5 m and one 20 m in the clip: framed each on its own, the
// short flight's panel is zoomed in 2.7x; shared, both are one size.
TEST(FirstHour, ComparePanelsShareOneFramingByDefault) {
  const fs::path dir = test_case_dir("first_hour");
  write_text(dir / "s.toml",
             "[clip]\nduration = 2\n"
             "[[bird]]\nname = \"near\"\nspecies = \"albatross\"\nspeed = 2.5\n"
             "route = [[0, 4, 0], [2, 4, 0], [3, 4, 0], [5, 4, 0]]\n"
             "[[bird]]\nname = \"far\"\nspecies = \"albatross\"\nspeed = 10\n"
             "route = [[0, 4, 0], [7, 4, 0], [13, 4, 0], [20, 4, 0]]\n"
             "[camera]\nmode = \"fixed\"\n[render]\nspp = 1\n");
  const auto widths = [&](const std::string& flags) {
    const std::string out = (dir / "c.exr").string();
    const CommandRun r = run_wingbeat("still " + (dir / "s.toml").string() + " -o " + out +
                                      " --layout compare " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const image::FrameImage img = image::read_frame(out);
    // Panels are half the scene's 960x540.
    const image::GridLayout g = image::grid_layout(2, 480, 270, 2, 0, true);
    return std::pair{mask_width(img, g.panels[0]), mask_width(img, g.panels[1])};
  };
  const auto [near_shared, far_shared] = widths("");
  ASSERT_GT(far_shared, 0);
  EXPECT_NEAR(double(near_shared) / far_shared, 1.0, 0.15);
  const auto [near_each, far_each] = widths("--framing each");
  ASSERT_GT(far_each, 0);
  EXPECT_GT(double(near_each) / far_each, 2.0);
}

// Point 7: a caption longer than its panel is cut with an ellipsis at the
// panel's edge: not one pixel of ink in the margin between two panels (it
// ran on into the next panel: "t = 1.29 ssparrow..."), and the cut label
// still ends near the edge, its last 12 px inked.
TEST(FirstHour, CaptionsStayInsideTheirPanel) {
  image::FrameImage black;
  black.width = 192, black.height = 108;
  black.rgba.assign(black.pixel_count() * 4, 0.0f);
  const std::string long_label = "sparrow, natural model, 50 birds,  t = 1.29 s";
  const std::vector<image::Panel> panels = {{black, {"sparrows", long_label}},
                                            {black, {"sparrows", long_label}}};
  const image::FrameImage still = image::compose_grid(panels, 2, "compare");
  const image::GridLayout g = image::grid_layout(2, 192, 108, 2, 2, true);
  const image::PanelRect& box = g.label_boxes[0];
  const auto ink = [&](int x, int y) {
    return still.rgba[4 * (size_t(y) * still.width + x)] > 0.1f;
  };
  int margin_ink = 0, edge_ink = 0;
  for (int y = box.y; y < box.y + box.height; ++y) {
    for (int x = box.x + box.width; x < g.label_boxes[1].x; ++x) margin_ink += ink(x, y);
    for (int x = box.x + box.width - 12; x < box.x + box.width; ++x) edge_ink += ink(x, y);
  }
  EXPECT_EQ(margin_ink, 0);
  EXPECT_GT(edge_ink, 0);
}

// A flock's speeds are jittered on purpose, so most of its birds leave their
// routes early: one line for the flock (how many, the farthest), not twelve.
TEST(FirstHour, AFlockIsWarnedInOneLine) {
  // Twelve gulls on offset copies of one route, ±10 % speed: every bird
  // reaches its route's end before the 3 s clip does.
  const fs::path dir = test_case_dir("first_hour");
  write_text(dir / "f.toml",
             "[clip]\nduration = 3.0\n"
             "[flock]\ncount = 12\nspecies = \"gull\"\nbehaviour = \"offset\"\n"
             "route = [[0, 6, 0], [10, 8, 0], [20, 8, -4], [30, 6, -8]]\n"
             "spread = [4, 2, 5]\nseed = 7\nspeed_jitter = 0.1\n");
  const CommandRun r = run_wingbeat("motion " + (dir / "f.toml").string() + " --frames 1");
  expect_one_warning(r,
                     "f.toml:3:1: warning: flock \"flock0\" to \"flock11\": 12 of the "
                     "flock's 12 birds reach the end of their routes");
}
