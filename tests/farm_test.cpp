// Rendering on a farm without a farm: how frames are shared among tasks, the
// sbatch scripts `wingbeat farm` writes (run here by bash, task by task, as
// Slurm would), `wingbeat check`, and the scene hash that --resume and check
// use. tests/farm/slurm.sh runs the same on a real one-node Slurm.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "app/farm_script.h"
#include "app/frame_check.h"
#include "frames/frame_pattern.h"
#include "frames/frame_spec_format.h"
#include "render/cpu_isa.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace wingbeat::testing;
namespace app = wingbeat::app;
namespace image = wingbeat::image;
namespace fs = std::filesystem;

namespace {

const char* kScene = R"([clip]
frames = 12
[[bird]]
route = [[0, 2, 0], [10, 10, 0], [20, 10, 0], [30, 2, 0]]
[camera]
position = [3, 3.5, -7]
look_at = [3, 3, 0]
fov = 40
[render]
resolution = [160, 90]
spp = 2
)";

fs::path write_scene(const fs::path& dir, const std::string& text = kScene) {
  const fs::path p = dir / "clip.toml";
  write_text(p, text);
  return p;
}

// The test scene written in `dir`, its frames 1-3 rendered into dir/o: the
// render command, to run again with --resume.
std::string render_three_frames(const fs::path& dir) {
  const std::string render = "render " + write_scene(dir).string() + " --out " +
                             (dir / "o/f.####.png").string() + " --frames 1-3";
  EXPECT_EQ(run_wingbeat(render + " --quiet").exit_code, 0);
  return render;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int count_lines_with(const std::string& text, const std::string& part) {
  int n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += line.find(part) != std::string::npos;
  return n;
}

}  // namespace

TEST(FrameSpecFormat, RunsAtOneStepBecomeRangesAndReadBack) {
  EXPECT_EQ(image::format_frame_spec({1, 2, 3, 7, 9, 11, 13}), "1-3,7-13x2");
  EXPECT_EQ(image::format_frame_spec({4}), "4");
  EXPECT_EQ(image::format_frame_spec({2, 5}), "2,5");
  EXPECT_EQ(image::format_frame_spec({1, 5, 9, 13, 17, 21}), "1-21x4");
  EXPECT_EQ(image::format_frame_spec({}), "");
  for (const std::vector<int>& frames : std::vector<std::vector<int>>{
           {1, 2, 3, 7, 9, 11, 13}, {3, 4, 10, 20, 30, 31}, {1, 2}, {5, 6, 7, 8, 100}})
    EXPECT_EQ(image::parse_frame_spec(image::format_frame_spec(frames), 1, 1000), frames);
}

TEST(FarmShares, InterleavedSharesCoverEveryFrameOnceAndEachSpansTheClip) {
  std::vector<int> frames(24);
  for (int i = 0; i < 24; ++i) frames[std::size_t(i)] = i + 1;
  const auto shares = app::share_frames(frames, 4, false);
  ASSERT_EQ(shares.size(), 4u);
  std::vector<int> all;
  for (const auto& s : shares) {
    EXPECT_EQ(s.size(), 6u);
    // Interleaved: every share reaches from the clip's first 4 frames to its last 4.
    EXPECT_LE(s.front(), 4);
    EXPECT_GE(s.back(), 21);
    all.insert(all.end(), s.begin(), s.end());
  }
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, frames);
  EXPECT_EQ(image::format_frame_spec(shares[1]), "2-22x4");
}

TEST(FarmShares, ContiguousSharesAreBlocksAndNeverEmpty) {
  std::vector<int> frames(10);
  for (int i = 0; i < 10; ++i) frames[std::size_t(i)] = 2 * i + 1;  // 1-19x2
  const auto shares = app::share_frames(frames, 4, true);
  ASSERT_EQ(shares.size(), 4u);
  EXPECT_EQ(shares[0], (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(shares[3], (std::vector<int>{19}));
  // 9 frames in blocks of 3 need 3 tasks, not 4; more tasks than frames: one each.
  EXPECT_EQ(app::share_frames(std::vector<int>(frames.begin(), frames.begin() + 9), 4, true).size(),
            3u);
  EXPECT_EQ(app::share_frames({1, 2, 3}, 8, false).size(), 3u);
}

TEST(FarmScript, ShellQuotingSurvivesSpacesAndQuotes) {
  EXPECT_EQ(app::shell_quote("/a/b-c_d.png"), "/a/b-c_d.png");
  EXPECT_EQ(app::shell_quote("my clip's.toml"), "'my clip'\\''s.toml'");
  EXPECT_EQ(app::shell_quote(""), "''");
}

// The script's tasks, run by bash one after another with the variables Slurm
// sets, render exactly the frames a local render makes, byte for byte.
TEST(FarmCommand, ScriptTasksRenderTheLocalRendersBytes) {
  const fs::path dir = test_case_dir("farm");
  const fs::path scene = write_scene(dir);
  const std::string isa = wingbeat::render::cpu_isa();
  const CommandRun farm =
      run_wingbeat("farm " + scene.string() + " --out " + (dir / "farm/f.####.png").string() +
                   " --tasks 4 --max-running 2 --time 0:10:00 --mem 1G --spp 3 --preview " +
                   (dir / "farm/clip.gif").string());
  ASSERT_EQ(farm.exit_code, 0) << farm.output;
  const std::string script = read_text(dir / "farm/clip.sbatch");
  EXPECT_EQ(count_lines_with(script, "#SBATCH --array=1-4%2"), 1) << script;
  EXPECT_EQ(count_lines_with(script, "#SBATCH --cpus-per-task=1"), 1) << script;
  EXPECT_EQ(count_lines_with(script, "#SBATCH --time=0:10:00"), 1) << script;
  EXPECT_EQ(count_lines_with(script, "#SBATCH --mem=1G"), 1) << script;
  EXPECT_EQ(count_lines_with(script, "frames=2-10x4 ;;"), 1) << script;
  // Threads from Slurm, the ISA written out, the flags passed through.
  EXPECT_EQ(count_lines_with(script,
                             "--threads \"${SLURM_CPUS_PER_TASK:-1}\" --spp 3 "
                             "--resolution 160x90 --seed 0 --isa " +
                                 isa),
            1)
      << script;
  const std::string check = read_text(dir / "farm/clip.check.sbatch");
  EXPECT_EQ(count_lines_with(check, " check '" + (dir / "farm/f.####.png").string() + "'"), 1)
      << check;

  for (int task = 1; task <= 4; ++task) {
    const std::string cmd = "SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
                            " SLURM_CPUS_PER_TASK=2 bash " + (dir / "farm/clip.sbatch").string() +
                            " >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << "task " << task;
  }
  const CommandRun local =
      run_wingbeat("render " + scene.string() + " --out " + (dir / "local/f.####.png").string() +
                   " --quiet --threads 1 --spp 3 --isa " + isa);
  ASSERT_EQ(local.exit_code, 0) << local.output;
  for (int f = 1; f <= 12; ++f) {
    const std::string name = image::expand_pattern("f.####.png", f);
    EXPECT_EQ(bytes_of(dir / "farm" / name), bytes_of(dir / "local" / name)) << name;
  }
  // The check job's command line, as the script has it, passes.
  EXPECT_EQ(
      std::system(("bash " + (dir / "farm/clip.check.sbatch").string() + " >/dev/null").c_str()),
      0);
  EXPECT_NE(read_text(dir / "farm/clip.check.json").find("\"whole\": 12"), std::string::npos);
  // ... and writes the preview of the 12 frames.
  auto gif = OIIO::ImageInput::open((dir / "farm/clip.gif").string());
  ASSERT_TRUE(gif);
  int subimages = 0;
  while (gif->seek_subimage(subimages, 0)) ++subimages;
  EXPECT_EQ(subimages, 12);
}

TEST(FarmCommand, PrintChunksPrintsOneSpecPerTaskAndWritesNothing) {
  const fs::path dir = test_case_dir("farm");
  const fs::path scene = write_scene(dir);
  const std::string out = " --out " + (dir / "o/f.####.png").string();
  const CommandRun r = run_wingbeat("farm " + scene.string() + out + " --chunk 5 --print-chunks");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "1-10x3\n2-11x3\n3-12x3\n");
  const CommandRun c = run_wingbeat("farm " + scene.string() + out +
                                    " --tasks 3 --contiguous --frames 1-12x2 --print-chunks");
  EXPECT_EQ(c.output, "1,3\n5,7\n9,11\n");
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(FarmCommand, SubmitWithoutSbatchIsExitTwoAndWritesNothing) {
  const fs::path dir = test_case_dir("farm");
  const fs::path scene = write_scene(dir);
  // PATH without sbatch: run_wingbeat's shell finds the binary by its full path.
  const std::string cmd = "env PATH=/nonexistent " + std::string(WINGBEAT_BINARY) + " farm " +
                          scene.string() + " --out " + (dir / "o/f.####.png").string() +
                          " --tasks 2 --submit 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string text;
  char buf[512];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 2) << text;
  EXPECT_NE(text.find("sbatch is not on PATH"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(FarmCommand, BadFlagsAreExitTwo) {
  const fs::path dir = test_case_dir("farm");
  const std::string base =
      "farm " + write_scene(dir).string() + " --out " + (dir / "o/f.####.png").string();
  for (const char* bad :
       {" --tasks 0", " --chunk 0", " --tasks 2 --chunk 3", "", " --tasks 2 --wait",
        " --tasks 2 --threads 4", " --tasks 2 --cpus-per-task 0", " --tasks 2 --frames 9-40"}) {
    const CommandRun r = run_wingbeat(base + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "o"));
}

// ---------------------------------------------------------------- check

TEST(CheckCommand, NamesEachFrameThatIsNotWholeAndExitsOne) {
  const fs::path dir = test_case_dir("farm");
  const fs::path scene = write_scene(dir);
  const std::string pattern = (dir / "o/f.####.png").string();
  ASSERT_EQ(run_wingbeat("render " + scene.string() + " --out " + pattern + " --quiet").exit_code,
            0);
  const std::string check = "check " + pattern + " --scene " + scene.string();
  const CommandRun whole = run_wingbeat(check);
  EXPECT_EQ(whole.exit_code, 0) << whole.output;
  EXPECT_EQ(whole.output,
            "check: 12 frames: 12 whole, 0 missing, 0 truncated, 0 unreadable, 0 with other "
            "settings\n");

  fs::remove(dir / "o/f.0003.png");
  const std::string f5 = bytes_of(dir / "o/f.0005.png");
  write_text(dir / "o/f.0005.png", f5.substr(0, f5.size() / 2));    // cut short
  write_text(dir / "o/f.0007.png", "not a png at all, just text");  // unreadable
  const CommandRun r = run_wingbeat(check + " --json " + (dir / "check.json").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(count_lines_with(r.output, "frame 3: missing " + (dir / "o/f.0003.png").string()), 1)
      << r.output;
  EXPECT_EQ(count_lines_with(r.output, "frame 5: truncated "), 1) << r.output;
  EXPECT_EQ(count_lines_with(r.output, "frame 7: unreadable "), 1) << r.output;
  EXPECT_EQ(r.output.find("libpng error"), std::string::npos) << r.output;
  EXPECT_EQ(count_lines_with(r.output,
                             "check: 12 frames: 9 whole, 1 missing, 1 truncated, 1 "
                             "unreadable, 0 with other settings; to render again: "
                             "--frames 3-7x2"),
            1)
      << r.output;
  const std::string json = read_text(dir / "check.json");
  EXPECT_NE(json.find("\"whole\": 9"), std::string::npos) << json;
  EXPECT_NE(json.find("{\"frame\": 5, \"path\": \"" + (dir / "o/f.0005.png").string() +
                      "\", \"state\": \"truncated\""),
            std::string::npos)
      << json;

  // Other settings: a flag that changes pixels, and an edited scene.
  const CommandRun spp = run_wingbeat(check + " --frames 1-2 --spp 4");
  EXPECT_EQ(spp.exit_code, 1);
  EXPECT_EQ(
      count_lines_with(spp.output, "frame 1: other-settings " + (dir / "o/f.0001.png").string() +
                                       ": it was made with spp 2, not 4"),
      1)
      << spp.output;
  std::string edited = kScene;
  edited.replace(edited.find("fov = 40"), 8, "fov = 45");
  write_scene(dir, edited);
  const CommandRun fov = run_wingbeat(check + " --frames 1-2");
  EXPECT_EQ(fov.exit_code, 1);
  EXPECT_EQ(count_lines_with(fov.output, "it was made from another scene or other settings"), 2)
      << fov.output;
  // A frame another wingbeat version wrote (its Software attribute).
  write_scene(dir);
  {
    OIIO::ImageBuf frame((dir / "o/f.0002.png").string());
    frame.read(0, 0, true);
    frame.specmod().attribute("Software", "wingbeat 0.0.1");
    ASSERT_TRUE(frame.write((dir / "o/f.0002.png").string()));
  }
  const CommandRun version = run_wingbeat(check + " --frames 1-2");
  EXPECT_EQ(version.exit_code, 1);
  EXPECT_EQ(count_lines_with(version.output,
                             "frame 2: other-settings " + (dir / "o/f.0002.png").string() +
                                 ": it was made by wingbeat 0.0.1, this is wingbeat "),
            1)
      << version.output;
  EXPECT_EQ(run_wingbeat(check + " --json /proc/nope/x.json").exit_code, 2);
  EXPECT_EQ(run_wingbeat("check " + pattern + " --scene " + (dir / "none.toml").string()).exit_code,
            2);
}

// Issue 19, point 5: after changing fov, --resume kept every frame of the
// old scene. The frames now carry the scene's hash.
TEST(ResumeScene, FramesOfAnEditedSceneAreStaleAndRenderedAgain) {
  const fs::path dir = test_case_dir("farm");
  const std::string render = render_three_frames(dir);
  const std::string before = bytes_of(dir / "o/f.0002.png");
  // Comments, spacing and the thread count change no pixel: still whole.
  write_scene(dir, std::string("# a comment\n") + kScene + "threads = 1\n");
  const CommandRun same = run_wingbeat(render + " --resume");
  EXPECT_NE(same.output.find("0 frames rendered, 3 already complete"), std::string::npos)
      << same.output;

  std::string edited = kScene;
  edited.replace(edited.find("fov = 40"), 8, "fov = 45");
  write_scene(dir, edited);
  const CommandRun r = run_wingbeat(render + " --resume");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("wingbeat: resume: 3 frames rendered (3 of them stale: made from "
                          "another scene or with other settings), 0 already complete on disk"),
            std::string::npos)
      << r.output;
  EXPECT_NE(bytes_of(dir / "o/f.0002.png"), before);
}

// Issue 19, point 9: while --resume read a damaged PNG, libpng printed its
// own "libpng error: IDAT: ..." line; the reason is now wingbeat's one line.
TEST(ResumeScene, ADamagedPngIsReportedInOneLineOfOurOwn) {
  const fs::path dir = test_case_dir("farm");
  const std::string render = render_three_frames(dir);
  const std::string f2 = bytes_of(dir / "o/f.0002.png");
  write_text(dir / "o/f.0002.png", f2.substr(0, f2.size() * 2 / 3));
  const CommandRun r = run_wingbeat(render + " --resume");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("libpng error"), std::string::npos) << r.output;
  EXPECT_EQ(
      count_lines_with(r.output, "wingbeat: resume: rendering " + (dir / "o/f.0002.png").string() +
                                     " again: it does not read back whole: "),
      1)
      << r.output;
  EXPECT_EQ(count_lines_with(r.output, "IDAT"), 1) << r.output;  // the reason is kept
}

// Issue 16: a PNG's pixels went through a display transform, so another
// --view, --look or --ocio-config, or an edited LUT in the config, makes its
// frames stale for `check` and --resume; an EXR, scene-linear, stays whole.
TEST(ResumeScene, AnotherViewLookOrConfigMakesPngFramesStaleButNotExr) {
  const fs::path dir = test_case_dir("farm");
  std::string text = kScene;
  text += "view = \"standard\"\n";
  const fs::path scene = write_scene(dir, text);
  const std::string pattern = (dir / "o/f.####.png").string();
  const std::string render = "render " + scene.string() + " --out " + pattern + " --frames 1-2";
  const std::string check = "check " + pattern + " --scene " + scene.string() + " --frames 1-2";
  ASSERT_EQ(run_wingbeat(render + " --quiet").exit_code, 0);
  EXPECT_EQ(run_wingbeat(check).exit_code, 0);

  const CommandRun view = run_wingbeat(check + " --view filmic");
  EXPECT_EQ(view.exit_code, 1);
  EXPECT_EQ(count_lines_with(view.output, "other-settings " + (dir / "o/f.0001.png").string() +
                                              ": it was made with the view \"sRGB / standard\", "
                                              "not \"sRGB / filmic\""),
            1)
      << view.output;
  const CommandRun resumed = run_wingbeat(render + " --resume --view filmic");
  EXPECT_NE(resumed.output.find("2 frames rendered (2 of them stale"), std::string::npos)
      << resumed.output;
  EXPECT_EQ(run_wingbeat(check + " --view filmic").exit_code, 0);
  EXPECT_EQ(run_wingbeat(check).exit_code, 1);  // the scene's own view is standard
  EXPECT_EQ(run_wingbeat(check + " --view filmic --look 'plus one stop'").exit_code, 1);

  // The same config elsewhere is the same transform; its LUT edited is not.
  const fs::path config = dir / "studio/config.ocio";
  fs::create_directories(dir / "studio/luts");
  fs::copy_file(source_path("share/ocio/config.ocio"), config);
  const fs::path lut = dir / "studio/luts/filmic_shoulder.spi1d";
  fs::copy_file(source_path("share/ocio/luts/filmic_shoulder.spi1d"), lut);
  const std::string studio = " --ocio-config " + config.string() + " --view filmic";
  const CommandRun moved = run_wingbeat(check + studio);
  EXPECT_EQ(moved.exit_code, 0) << moved.output;
  std::string values = read_text(lut);
  const std::size_t last = values.rfind("1.0");  // the shoulder's top: a little less bright
  ASSERT_NE(last, std::string::npos);
  values.replace(last, 3, "0.9");
  write_text(lut, values);
  const CommandRun edited = run_wingbeat(check + studio);
  EXPECT_EQ(edited.exit_code, 1);
  EXPECT_EQ(count_lines_with(edited.output, "it was made from another scene or other settings"), 2)
      << edited.output;

  // An EXR never goes through the view: another view keeps it.
  const std::string exr = (dir / "o/f.####.exr").string();
  ASSERT_EQ(
      run_wingbeat("render " + scene.string() + " --out " + exr + " --frames 1 --quiet").exit_code,
      0);
  const CommandRun linear = run_wingbeat("check " + exr + " --scene " + scene.string() +
                                         " --frames 1 --view filmic --look 'plus one stop'");
  EXPECT_EQ(linear.exit_code, 0) << linear.output;
}

TEST(SceneHash, PixelHashFollowsEveryFlagThatChangesPixelsAndNoOther) {
  auto sc = wingbeat::scene::parse_scene(kScene, "a.toml");
  const std::string h = app::pixel_hash(sc);
  EXPECT_EQ(h.size(), 16u);
  auto moved = sc;
  moved.path = "elsewhere/b.toml";
  moved.render.threads = 7;
  moved.output.pattern = "x/y.####.exr";
  EXPECT_EQ(app::pixel_hash(moved), h);
  for (int change = 0; change < 4; ++change) {
    auto other = sc;
    if (change == 0) other.render.spp = 3;
    if (change == 1) other.render.width = 161;
    if (change == 2) other.render.seed = 1;
    if (change == 3) other.output.alpha = false;
    EXPECT_NE(app::pixel_hash(other), h) << change;
  }
  std::string lit = kScene;
  lit += "[sun]\nelevation = 30\n";
  EXPECT_NE(app::pixel_hash(wingbeat::scene::parse_scene(lit, "a.toml")), h);
}

// The integrator's tile hook (progress inside a long frame): one call per
// tile, counts rising by one to the total, and not one pixel changed.
TEST(TileProgress, EveryTileIsReportedOnceInOrderAndPixelsStayTheSame) {
  auto sc = wingbeat::scene::parse_scene(kScene, "a.toml");
  sc.render.threads = 2;
  wingbeat::render::Renderer renderer(sc);
  wingbeat::render::FrameTiming timing;
  std::vector<std::pair<int, int>> calls;
  const wingbeat::render::TileDone hook = [&](int done, int total) {
    calls.emplace_back(done, total);
  };
  const image::FrameImage with = renderer.render_frame(5, timing, nullptr, &hook);
  const image::FrameImage without = renderer.render_frame(5, timing);
  const int tiles = ((160 + 15) / 16) * ((90 + 15) / 16);  // 16-pixel tiles
  ASSERT_EQ(calls.size(), std::size_t(tiles));
  for (int i = 0; i < tiles; ++i) {
    EXPECT_EQ(calls[std::size_t(i)].first, i + 1);
    EXPECT_EQ(calls[std::size_t(i)].second, tiles);
  }
  EXPECT_EQ(with.rgba, without.rgba);
}
