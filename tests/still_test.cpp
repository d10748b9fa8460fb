// Stills and clips of issue 4: strobes show K separate birds, sheets K
// labelled panels, flocks beat out of step, turntables loop, bad requests
// are refused with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <numeric>
#include <set>

#include "figure/panel_grid.h"
#include "frames/frame_reader.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace wingbeat;
using namespace wingbeat::testing;
namespace fs = std::filesystem;

namespace {

// 4-connected components of non-zero ID pixels with at least `min_size` pixels.
int silhouettes(const image::FrameImage& img, int min_size) {
  std::vector<int> seen(img.pixel_count(), 0);
  int count = 0;
  std::vector<size_t> stack;
  for (size_t start = 0; start < img.pixel_count(); ++start) {
    if (img.id[start] == 0 || seen[start]) continue;
    int size = 0;
    stack = {start};
    seen[start] = 1;
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      ++size;
      const int x = int(i % img.width), y = int(i / img.width);
      const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
      for (int k = 0; k < 4; ++k) {
        if (nx[k] < 0 || ny[k] < 0 || nx[k] >= img.width || ny[k] >= img.height) continue;
        const size_t j = size_t(ny[k]) * img.width + nx[k];
        if (img.id[j] != 0 && !seen[j]) seen[j] = 1, stack.push_back(j);
      }
    }
    count += size >= min_size;
  }
  return count;
}

double mean_abs_diff(const image::FrameImage& a, const image::FrameImage& b) {
  double sum = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) sum += std::abs(a.rgba[i] - b.rgba[i]);
  return sum / double(a.rgba.size());
}

// `wingbeat still scenes/SCENE -o OUT FLAGS`, OUT in a fresh folder: the image it wrote.
image::FrameImage still_of(const std::string& scene, const std::string& out,
                           const std::string& flags) {
  const std::string path = (temp_dir(fs::path(out).stem().string()) / out).string();
  const CommandRun r =
      run_wingbeat("still " + source_path("scenes/" + scene) + " -o " + path + " " + flags);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return image::read_frame(path);
}

}  // namespace

TEST(Strobe, ShowsKSeparateBirdSilhouettes) {
  const image::FrameImage img = still_of("fig5_1_natural.toml", "strobe.exr",
                                         "--layout strobe --count 5 --resolution 480x270 --spp 2");
  EXPECT_EQ(silhouettes(img, 4), 5);
}

TEST(Sheet, HasKPanelsEachWithItsLabels) {
  const image::FrameImage img = still_of("fig5_2_natural.toml", "sheet.png",
                                         "--layout sheet --count 6 --resolution 160x90 --spp 2");
  const image::GridLayout g = image::grid_layout(6, 160, 90, 2, 0, true);
  ASSERT_EQ(img.width, g.width);
  ASSERT_EQ(img.height, g.height);
  ASSERT_EQ(g.panels.size(), 6u);
  for (size_t p = 0; p < g.panels.size(); ++p) {
    // Label text: white ink on the dark background.
    int ink = 0;
    const image::PanelRect& b = g.label_boxes[p];
    for (int y = b.y; y < b.y + b.height; ++y)
      for (int x = b.x; x < b.x + b.width; ++x)
        ink += img.rgba[4 * (size_t(y) * img.width + x)] > 0.5f;
    EXPECT_GT(ink, 60) << "panel " << p;
    // The panel holds a render, not the background.
    const image::PanelRect& q = g.panels[p];
    const size_t centre = size_t(q.y + q.height / 2) * img.width + q.x + q.width / 2;
    EXPECT_GT(img.rgba[4 * centre + 1], 0.03f) << "panel " << p;
  }
}

TEST(Flock, BirdsBeatInDifferentPhases) {
  const fs::path dir = temp_dir("flock");
  const CommandRun r = run_wingbeat("motion " + source_path("scenes/flock.toml") +
                                    " --frames 1 --csv " + (dir / "f.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::stringstream in(read_text(dir / "f.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<double> phases;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string c;
    for (int i = 0; i <= 7; ++i) std::getline(cells, c, ',');
    phases.push_back(std::stod(c));
  }
  ASSERT_EQ(phases.size(), 12u);
  std::sort(phases.begin(), phases.end());
  // Every bird has its own phase, and together they are far from in step:
  // the mean resultant length of the phases is 1 for a flock beating in step
  // and about 1/sqrt(12) = 0.29 for random phases.
  for (size_t i = 1; i < phases.size(); ++i) EXPECT_GT(phases[i] - phases[i - 1], 0.05);
  double c = 0, s = 0;
  for (double p : phases) c += std::cos(p * M_PI / 180), s += std::sin(p * M_PI / 180);
  EXPECT_LT(std::hypot(c, s) / 12, 0.6);
}

TEST(Turntable, FirstAndLastFramesMatchUpToOneOrbitStep) {
  const fs::path dir = temp_dir("turntable");
  const std::string pattern = (dir / "t.####.exr").string();
  const CommandRun r =
      run_wingbeat("render " + source_path("scenes/turntable_gull.toml") +
                   " --frames 1,2,24,48 --resolution 160x90 --spp 4 --quiet --out " + pattern);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto frame = [&](int k) {
    return image::read_frame(
        (dir / ("t." + std::string(k < 10 ? "000" : "00") + std::to_string(k) + ".exr")).string());
  };
  const image::FrameImage f1 = frame(1), f2 = frame(2), f24 = frame(24), f48 = frame(48);
  const double step = mean_abs_diff(f1, f2), loop = mean_abs_diff(f48, f1);
  EXPECT_LT(loop, 1.5 * step) << "one step " << step << ", last vs first " << loop;
  EXPECT_GT(mean_abs_diff(f1, f24), 0.5 * step);  // the metric does see a different view
  // The orbit itself: the last frame's camera is one orbit step before the
  // first one's, and half-way round it is across the circle.
  const scene::SceneDesc sc = scene::load_scene(source_path("scenes/turntable_gull.toml"));
  const render::Renderer renderer(sc);
  const auto eye = [&](int k) { return renderer.camera_for_frame(k).position; };
  const double one_step = glm::length(eye(2) - eye(1));
  EXPECT_NEAR(glm::length(eye(48) - eye(1)), one_step, 1e-6 * one_step + 1e-9);
  EXPECT_NEAR(glm::length(eye(25) - eye(1)), 2 * sc.camera.orbit_radius, 1e-6);
}

TEST(Still, BadRequestsExitTwoAndWriteNothing) {
  const fs::path dir = temp_dir("still_bad");
  const std::string scene = source_path("scenes/fig5_1_natural.toml");
  const std::string out = (dir / "x.png").string();
  struct Case {
    std::string args, fragment;
  };
  const std::vector<Case> cases = {
      {"--layout strobe --count 0", "--count: expected 1 or more, got 0"},
      {"--layout mosaic", "--layout"},
      {"--layout sheet --count 400 --resolution 960x540", "the panels do not fit"},
      {"--layout compare", "needs two or more scenes"},
  };
  for (const Case& c : cases) {
    const CommandRun r = run_wingbeat("still " + scene + " -o " + out + " " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.fragment), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_EQ(count_files(dir), 0u);
}
