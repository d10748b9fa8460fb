// `wingbeat compare`: exit codes, output, --diff, --json, --report, and
// agreement with OpenImageIO's idiff where their rules are the same.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

#include "test_support.h"

namespace fs = std::filesystem;
using wingbeat::testing::read_text;
using wingbeat::testing::run_wingbeat;
using wingbeat::testing::temp_dir;

namespace {

// An 8-bit PNG whose channel c of pixel (x, y) is value(x, y, c).
void write_png(const fs::path& path, int w, int h, int channels,
               const std::function<int(int, int, int)>& value) {
  fs::create_directories(path.parent_path());
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(w, h, channels, OIIO::TypeDesc::UINT8);
  ASSERT_TRUE(out->open(path.string(), spec));
  std::vector<std::uint8_t> pixels;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) pixels.push_back(std::uint8_t(value(x, y, c)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
  out->close();
}

int gradient(int x, int y, int c) {
  return (x * 7 + y * 3 + c * 50) % 256;
}

// The gradient with one pixel changed by `delta` steps.
std::function<int(int, int, int)> with_pixel(int px, int py, int delta) {
  return [=](int x, int y, int c) {
    const int v = gradient(x, y, c);
    return x == px && y == py && c == 0 ? (v + delta) % 256 : v;
  };
}

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

}  // namespace

TEST(CompareCommand, ExitCodesAreIdiffs) {
  const fs::path dir = temp_dir("compare_exit_codes");
  write_png(dir / "a.png", 32, 16, 3, gradient);
  write_png(dir / "same.png", 32, 16, 3, gradient);
  write_png(dir / "one.png", 32, 16, 3, with_pixel(5, 5, 20));  // 20/255 = 0.078
  write_png(dir / "wide.png", 33, 16, 3, gradient);
  write_png(dir / "rgba.png", 32, 16, 4, gradient);
  std::ofstream(dir / "broken.png") << "not a png";
  const std::string a = q(dir / "a.png") + " ";
  EXPECT_EQ(run_wingbeat("compare " + a + q(dir / "same.png")).exit_code, 0);
  EXPECT_EQ(run_wingbeat("compare " + a + q(dir / "one.png")).exit_code, 2);
  EXPECT_EQ(run_wingbeat("compare " + a + q(dir / "one.png") + " --fail 0.1").exit_code, 1);
  EXPECT_EQ(run_wingbeat("compare " + a + q(dir / "one.png") + " --fail 0.1 --warn 0.1").exit_code,
            0);
  EXPECT_EQ(run_wingbeat("compare " + a + q(dir / "one.png") + " --failpercent 1 --warnpercent 1")
                .exit_code,
            0);
  EXPECT_EQ(run_wingbeat("compare " + a + q(dir / "one.png") +
                         " --failpercent 1 --warnpercent 1 --hardfail 0.05")
                .exit_code,
            2);
  EXPECT_EQ(
      run_wingbeat("compare " + a + q(dir / "one.png") + " --allowfailures 1 --warn 0.1").exit_code,
      0);
  EXPECT_EQ(run_wingbeat("compare " + a + q(dir / "wide.png")).exit_code, 3);
  EXPECT_EQ(run_wingbeat("compare " + a + q(dir / "rgba.png")).exit_code, 3);
  EXPECT_EQ(run_wingbeat("compare " + a + q(dir / "broken.png")).exit_code, 4);
  EXPECT_EQ(run_wingbeat("compare " + a + q(dir / "missing.png")).exit_code, 4);
}

TEST(CompareCommand, BadArgumentsAreExitTwoWithAMessage) {
  const fs::path dir = temp_dir("compare_bad_args");
  write_png(dir / "a.png", 4, 4, 3, gradient);
  const std::string a = q(dir / "a.png") + " ";
  for (const std::string& args :
       {std::string("compare ") + a, "compare " + a + a + "--fail -1",
        "compare " + a + a + "--failpercent 101", "compare " + a + a + "--fail x",
        "compare " + a + a + "--bogus", "compare " + a + a + "--diff-style loud",
        "compare " + a + a + "--diff " + q(dir / "d.gif")}) {
    const auto r = run_wingbeat(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_FALSE(r.output.empty()) << args;
  }
}

TEST(CompareCommand, PrintsTheNumbersAndWhere) {
  const fs::path dir = temp_dir("compare_prints");
  write_png(dir / "a.png", 32, 16, 3, gradient);
  write_png(dir / "b.png", 32, 16, 3, with_pixel(9, 4, 51));
  const auto r =
      run_wingbeat("compare " + q(dir / "a.png") + " " + q(dir / "b.png") + " --hardfail 0.1");
  EXPECT_EQ(r.exit_code, 2);
  for (const char* text :
       {"Mean error = ", "RMS error = ", "Peak SNR = ", "Max error  = 0.2 @ (9, 4, R)",
        "1 pixels (0.195%) over 1e-06 (--fail)", "over 0.1 (--hardfail)", "FAILURE"})
    EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
}

TEST(CompareCommand, DiffImageOnlyWhenSomethingDiffers) {
  const fs::path dir = temp_dir("compare_diff");
  write_png(dir / "a.png", 32, 16, 3, gradient);
  write_png(dir / "same.png", 32, 16, 3, gradient);
  write_png(dir / "b.png", 32, 16, 3, with_pixel(3, 3, 30));
  EXPECT_EQ(run_wingbeat("compare " + q(dir / "a.png") + " " + q(dir / "same.png") + " --diff " +
                         q(dir / "d1.png"))
                .exit_code,
            0);
  EXPECT_FALSE(fs::exists(dir / "d1.png"));
  for (const char* style : {"heat", "abs"}) {
    const fs::path d = dir / (std::string("d-") + style + ".png");
    run_wingbeat("compare " + q(dir / "a.png") + " " + q(dir / "b.png") + " --diff " + q(d) +
                 " --diff-style " + style);
    auto in = OIIO::ImageInput::open(d.string());
    ASSERT_TRUE(in) << style;
    EXPECT_EQ(in->spec().width, 32);
    EXPECT_EQ(in->spec().height, 16);
  }
}

TEST(CompareCommand, SequencesGetALinePerFrameAndASummary) {
  const fs::path dir = temp_dir("compare_sequence");
  for (int f = 1; f <= 3; ++f)
    write_png(dir / "ref" / ("f." + std::to_string(f) + ".png"), 8, 8, 3, gradient);
  write_png(dir / "new/g.0001.png", 8, 8, 3, gradient);
  write_png(dir / "new/g.0002.png", 8, 8, 3, with_pixel(1, 1, 40));
  write_png(dir / "new/g.0004.png", 8, 8, 3, gradient);
  const auto r = run_wingbeat("compare " + q(dir / "ref") + " " + q(dir / "new/g.####.png") +
                              " --json " + q(dir / "r.json") + " --report " + q(dir / "report"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const char* text :
       {": 4 frames", "     1  PASS", "     2  FAIL", "     3  MISSING", "only in A (reference)",
        "     4  MISSING", "only in B (result)",
        "Summary: 4 frames: 1 pass, 3 failing; only in A: 3; only in B: 4", "report: ", "FAILURE"})
    EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
  const std::string json = read_text(dir / "r.json");
  EXPECT_NE(json.find("\"exit_code\": 2"), std::string::npos);
  EXPECT_NE(json.find("\"only_in_result\": [4]"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "report/index.html"));
  EXPECT_TRUE(fs::exists(dir / "report/frames/0002-difference.png"));

  // `--json -`: stdout is the JSON alone.
  const std::string cmd = std::string(WINGBEAT_BINARY) + " compare " + q(dir / "ref") + " " +
                          q(dir / "new/g.####.png") + " --json - 2>/dev/null";
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    pclose(p);
  }
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front(), '{');
  EXPECT_EQ(out.substr(out.size() - 2), "}\n");
  EXPECT_EQ(out.find("Summary"), std::string::npos);
}

// Where the two tools' rules agree, the verdicts and numbers do: run both on
// the same files with the same thresholds.
TEST(CompareCommand, AgreesWithIdiff) {
  if (std::system("command -v idiff >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "idiff (openimageio-tools) is not installed";
  const fs::path dir = temp_dir("compare_idiff");
  write_png(dir / "a.png", 40, 20, 3, gradient);
  write_png(dir / "b.png", 40, 20, 3, [](int x, int y, int c) {
    const int v = gradient(x, y, c);
    return (x + y) % 37 == 0 ? (v + 9) % 256 : (x * y) % 53 == 1 ? (v + 2) % 256 : v;
  });
  const std::string files = q(dir / "a.png") + " " + q(dir / "b.png");
  for (const char* t : {"", "fail 0.01", "fail 0.01 failpercent 5 warn 0.005",
                        "fail 0.01 failpercent 5 warn 0.01 warnpercent 5",
                        "fail 0.005 failpercent 10 hardfail 0.02",
                        "fail 0.02 allowfailures 30 warn 1", "fail 0.02 allowfailures 10"}) {
    std::string ours, theirs;
    std::istringstream words(t);
    for (std::string w; words >> w;) {
      const bool flag = !w.empty() && std::isalpha(static_cast<unsigned char>(w[0]));
      ours += flag ? " --" + w : " " + w;
      theirs += flag ? " -" + w : " " + w;
    }
    const auto mine = run_wingbeat("compare " + files + ours);
    const std::string cmd = "idiff -v" + theirs + " " + files + " > " + q(dir / "idiff.txt");
    const int status = std::system(cmd.c_str());
    const int idiff_rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    EXPECT_EQ(mine.exit_code, idiff_rc) << t << "\n" << mine.output;
    const std::string idiff_out = read_text(dir / "idiff.txt");
    for (const char* key : {"Mean error = ", "RMS error = ", "Peak SNR = "}) {
      const auto line = [&](const std::string& text) {
        const auto at = text.find(key);
        return at == std::string::npos ? "(none)" : text.substr(at, text.find('\n', at) - at);
      };
      EXPECT_EQ(line(mine.output), line(idiff_out)) << t;
    }
  }
}
