// src/image/compare*: idiff's thresholds and verdicts, the checks idiff
// leaves out, sequences paired by frame number, difference images, the report.
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "frames/frame_reader.h"
#include "regress/compare.h"
#include "regress/compare_diff.h"
#include "regress/compare_image.h"
#include "regress/compare_json.h"
#include "regress/compare_run.h"
#include "regress/compare_sequence.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace wingbeat::image;

namespace {

fs::path test_dir() {
  return wingbeat::testing::test_case_dir("compare");
}

StoredImage image(int w, int h, std::vector<std::string> channels, float value = 0.5f) {
  OIIO::ImageSpec spec(w, h, int(channels.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = channels;
  StoredImage s;
  s.path = "memory";
  s.pixels.reset(spec);
  const std::vector<float> fill(channels.size(), value);
  OIIO::ImageBufAlgo::fill(s.pixels, fill);
  s.channels = channels;
  s.linear = true;
  return s;
}

StoredImage rgb(int w, int h, float value = 0.5f) {
  return image(w, h, {"R", "G", "B"}, value);
}

void set(StoredImage& s, int x, int y, int c, float v) {
  std::vector<float> p(s.channels.size());
  s.pixels.getpixel(x, y, p.data(), int(p.size()));
  p[std::size_t(c)] = v;
  s.pixels.setpixel(x, y, p.data(), int(p.size()));
}

void write_png(const fs::path& path, int w, int h, std::uint8_t value) {
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
  ASSERT_TRUE(out->open(path.string(), spec));
  std::vector<std::uint8_t> pixels(std::size_t(w * h * 3), value);
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
  out->close();
}

Verdict verdict(const StoredImage& a, const StoredImage& b, const CompareThresholds& t = {}) {
  return compare_images(a, b, t).verdict;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(Compare, IdenticalImagesPassWithInfinitePsnr) {
  const Comparison c = compare_images(rgb(4, 4), rgb(4, 4), {});
  EXPECT_EQ(c.verdict, Verdict::Pass);
  ASSERT_TRUE(c.stats);
  EXPECT_EQ(c.stats->max_error, 0);
  EXPECT_EQ(c.stats->over_fail, 0u);
  EXPECT_TRUE(std::isinf(c.stats->psnr));
}

TEST(Compare, DefaultsFailAnyDifferenceAsIdiffDoes) {
  StoredImage b = rgb(4, 4);
  set(b, 1, 2, 1, 0.5f + 1e-5f);
  const Comparison c = compare_images(rgb(4, 4), b, {});
  EXPECT_EQ(c.verdict, Verdict::Failure);
  EXPECT_EQ(c.stats->over_fail, 1u);
  EXPECT_EQ(c.stats->max_x, 1);
  EXPECT_EQ(c.stats->max_y, 2);
  EXPECT_EQ(c.stats->max_channel, "G");
  EXPECT_NE(c.reason.find("--fail"), std::string::npos);
}

TEST(Compare, FailPercentAllowsThatShareOfPixels) {
  StoredImage b = rgb(10, 10);
  set(b, 0, 0, 0, 0.6f);  // 1 of 100 pixels = 1%
  CompareThresholds t;
  t.fail = 0.01f;
  t.fail_percent = 1;
  t.warn_percent = 1;
  EXPECT_EQ(verdict(rgb(10, 10), b, t), Verdict::Pass);
  t.fail_percent = 0.5f;
  EXPECT_EQ(verdict(rgb(10, 10), b, t), Verdict::Failure);
}

TEST(Compare, HardFailCatchesOnePixelWithinFailPercent) {
  StoredImage b = rgb(10, 10);
  set(b, 3, 3, 2, 0.95f);
  CompareThresholds t;
  t.fail = 0.01f;
  t.fail_percent = 5;
  t.warn_percent = 5;
  EXPECT_EQ(verdict(rgb(10, 10), b, t), Verdict::Pass);
  t.hard_fail = 0.4f;
  const Comparison c = compare_images(rgb(10, 10), b, t);
  EXPECT_EQ(c.verdict, Verdict::Failure);
  EXPECT_EQ(c.stats->over_hard_fail, 1u);
  EXPECT_NE(c.reason.find("--hardfail"), std::string::npos);
}

TEST(Compare, AllowFailuresLetsThatManyPixelsBeOffByAnyAmount) {
  StoredImage b = rgb(10, 10);
  set(b, 0, 0, 0, 1.0f);
  set(b, 9, 9, 0, 0.0f);
  CompareThresholds t;
  t.hard_fail = 0.1f;
  t.allow_failures = 2;
  // Allowed, but not unnoticed: the pixels are still over --warn.
  EXPECT_EQ(verdict(rgb(10, 10), b, t), Verdict::Warning);
  t.allow_failures = 1;
  EXPECT_EQ(verdict(rgb(10, 10), b, t), Verdict::Failure);
}

TEST(Compare, WarnsWhenNothingFails) {
  // idiff 2.4 passes this (it skips the warning test when no pixel fails).
  StoredImage b = rgb(4, 4);
  set(b, 0, 0, 0, 0.51f);
  CompareThresholds t;
  t.fail = 0.1f;
  t.warn = 0.001f;
  EXPECT_EQ(verdict(rgb(4, 4), b, t), Verdict::Warning);
  t.warn = 0.1f;
  EXPECT_EQ(verdict(rgb(4, 4), b, t), Verdict::Pass);
  t.hard_warn = 0.005f;
  EXPECT_EQ(verdict(rgb(4, 4), b, t), Verdict::Warning);
}

TEST(Compare, RelativeThresholdMustAlsoBeExceeded) {
  StoredImage a = rgb(4, 4, 10.0f), b = rgb(4, 4, 10.0f);
  set(b, 0, 0, 0, 10.05f);  // 0.05 absolute, 0.5% relative
  CompareThresholds t;
  t.fail = 0.01f;
  t.warn = 0.01f;
  EXPECT_EQ(verdict(a, b, t), Verdict::Failure);
  t.fail_relative = 0.01f;
  t.warn_relative = 0.01f;
  EXPECT_EQ(verdict(a, b, t), Verdict::Pass);
}

TEST(Compare, DifferentSizeIsAMismatchAlways) {
  CompareThresholds lax;
  lax.fail = lax.warn = lax.hard_fail = lax.hard_warn = CompareThresholds::kInf;
  const Comparison c = compare_images(rgb(4, 4), rgb(5, 4), lax);
  EXPECT_EQ(c.verdict, Verdict::Mismatch);
  EXPECT_FALSE(c.stats);
  EXPECT_NE(c.reason.find("4x4 vs 5x4"), std::string::npos);
}

TEST(Compare, DifferentChannelSetsAreAMismatch) {
  EXPECT_EQ(verdict(rgb(4, 4), image(4, 4, {"R", "G", "B", "A"})), Verdict::Mismatch);
  EXPECT_EQ(verdict(rgb(4, 4), image(4, 4, {"R", "G", "Z"})), Verdict::Mismatch);
}

TEST(Compare, ChannelsArePairedByNameNotPosition) {
  StoredImage a = image(2, 2, {"R", "G", "B", "Z"});
  set(a, 0, 0, 3, 7.0f);  // Z
  StoredImage b = image(2, 2, {"Z", "R", "G", "B"});
  set(b, 0, 0, 0, 7.0f);  // the same Z, stored first
  EXPECT_EQ(verdict(a, b), Verdict::Pass);
  set(b, 0, 0, 1, 0.9f);  // R differs
  const Comparison c = compare_images(a, b, {});
  EXPECT_EQ(c.verdict, Verdict::Failure);
  EXPECT_EQ(c.stats->max_channel, "R");
}

TEST(Compare, NanInOneImageOnlyFailsWhateverTheThresholds) {
  StoredImage b = rgb(4, 4);
  set(b, 2, 2, 0, std::numeric_limits<float>::quiet_NaN());
  CompareThresholds lax;
  lax.fail_percent = 100;
  lax.warn_percent = 100;
  lax.allow_failures = 100;
  const Comparison c = compare_images(rgb(4, 4), b, lax);
  EXPECT_EQ(c.verdict, Verdict::Failure);
  EXPECT_EQ(c.stats->nonfinite, 1u);
  StoredImage a = rgb(4, 4);
  set(a, 2, 2, 0, std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(verdict(a, b), Verdict::Pass);  // NaN matches NaN
}

TEST(CompareImage, ReadsTheFileValuesAndChannelNames) {
  const fs::path dir = test_dir();
  write_png(dir / "a.png", 3, 2, 51);
  const StoredImage s = read_stored_image((dir / "a.png").string());
  EXPECT_EQ(s.width(), 3);
  EXPECT_EQ(s.height(), 2);
  EXPECT_EQ(s.channels, (std::vector<std::string>{"R", "G", "B"}));
  EXPECT_FALSE(s.linear);
  float p[3];
  s.pixels.getpixel(1, 1, p, 3);
  EXPECT_FLOAT_EQ(p[0], 51.0f / 255.0f);  // encoded, as stored: idiff's numbers
}

// (A truncated PNG is reference.can_fail.unreadable's case: OIIO 2.4.7 leaks
// a string on that path, which tests/lsan.supp can only match in the
// wingbeat binary.)
TEST(CompareImage, MissingEmptyAndNonImageFilesAreReadErrors) {
  const fs::path dir = test_dir();
  EXPECT_THROW(read_stored_image((dir / "none.png").string()), ReadError);
  std::ofstream(dir / "empty.exr").close();
  EXPECT_THROW(read_stored_image((dir / "empty.exr").string()), ReadError);
  std::ofstream(dir / "text.png") << "not an image";
  EXPECT_THROW(read_stored_image((dir / "text.png").string()), ReadError);
  EXPECT_THROW(read_stored_image(dir.string()), ReadError);
}

TEST(CompareSequence, PatternTakesExactlyTheNamesItExpandsTo) {
  const fs::path dir = test_dir();
  for (const char* name : {"f.0001.png", "f.0002.png", "f.3.png", "f.0004.exr", "g.0005.png"})
    std::ofstream(dir / name) << "x";
  const auto frames = list_sequence((dir / "f.####.png").string());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames.at(1), (dir / "f.0001.png").string());
  EXPECT_EQ(frames.at(2), (dir / "f.0002.png").string());
  EXPECT_EQ(list_sequence((dir / "f.%04d.png").string()).size(), 2u);
  EXPECT_TRUE(is_sequence((dir / "f.####.png").string()));
  EXPECT_FALSE(is_sequence((dir / "f.0001.png").string()));
}

TEST(CompareSequence, FolderNumbersFilesByTheirLastDigits) {
  const fs::path dir = test_dir();
  for (const char* name :
       {"shot2_0010.png", "shot2_0011.exr", ".hidden.0012.png", "notes.txt", "cover.png"})
    std::ofstream(dir / name) << "x";
  const auto frames = list_sequence(dir.string());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_TRUE(frames.count(10));
  EXPECT_TRUE(frames.count(11));
  std::ofstream(dir / "other_0010.png") << "x";
  EXPECT_THROW(list_sequence(dir.string()), CompareInputError);
}

TEST(CompareSequence, FramesOnOneSideOnlyArePairedWithNothing) {
  const fs::path dir = test_dir();
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  for (const char* name : {"a/x.0001.png", "a/x.0002.png", "b/y.0002.png", "b/y.0003.png"})
    std::ofstream(dir / name) << "x";
  const auto pairs = match_inputs((dir / "a").string(), (dir / "b/y.####.png").string());
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].frame, 1);
  EXPECT_TRUE(pairs[0].b.empty());
  EXPECT_FALSE(pairs[1].a.empty());
  EXPECT_FALSE(pairs[1].b.empty());
  EXPECT_TRUE(pairs[2].a.empty());
}

TEST(CompareSequence, ImageAgainstFolderTakesTheSameName) {
  const fs::path dir = test_dir();
  fs::create_directories(dir / "new");
  const auto pairs = match_inputs((dir / "x.png").string(), (dir / "new").string());
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].b, (dir / "new" / "x.png").string());
  EXPECT_FALSE(pairs[0].frame);
}

TEST(CompareSequence, SequenceAgainstOneImageOrNothingIsAnError) {
  const fs::path dir = test_dir();
  std::ofstream(dir / "f.0001.png") << "x";
  std::ofstream(dir / "one.png") << "x";
  EXPECT_THROW(match_inputs((dir / "f.####.png").string(), (dir / "one.png").string()),
               CompareInputError);
  EXPECT_THROW(match_inputs((dir / "f.####.png").string(), (dir / "g.####.png").string()),
               ReadError);
}

TEST(CompareDiff, HeatMapColoursOnlyThePixelsThatDiffer) {
  StoredImage a = rgb(40, 40, 0.8f), b = rgb(40, 40, 0.8f);
  set(b, 20, 20, 1, 0.2f);
  const Comparison c = compare_images(a, b, {});
  const auto canvas = difference_canvas(a, b, c, {});
  const Rgb hot = canvas->pixel(20, 20);
  EXPECT_NEAR(hot[0], heat_color(1)[0], 1e-6);  // the largest difference: red
  const Rgb calm = canvas->pixel(2, 2);
  EXPECT_FLOAT_EQ(calm[0], calm[1]);  // grey, dimmed
  EXPECT_LT(calm[0], 0.35f);
}

TEST(CompareDiff, AbsoluteDifferenceScalesTheLargestToWhite) {
  StoredImage a = rgb(4, 4, 0.5f), b = rgb(4, 4, 0.5f);
  set(b, 1, 1, 0, 0.6f);
  set(b, 2, 2, 0, 0.55f);
  const Comparison c = compare_images(a, b, {});
  DiffOptions abs;
  abs.style = DiffStyle::Abs;
  auto canvas = difference_canvas(a, b, c, abs);
  EXPECT_NEAR(canvas->pixel(1, 1)[0], 1.0f, 1e-4);
  EXPECT_NEAR(canvas->pixel(2, 2)[0], 0.5f, 1e-3);
  EXPECT_EQ(canvas->pixel(0, 0)[0], 0.0f);
  abs.scale = 2.0f;
  canvas = difference_canvas(a, b, c, abs);
  EXPECT_NEAR(canvas->pixel(1, 1)[0], 0.2f, 1e-4);
}

TEST(CompareRun, DiffAndReportOnlyForFramesThatDiffer) {
  const fs::path dir = test_dir();
  fs::create_directories(dir / "ref");
  fs::create_directories(dir / "new");
  write_png(dir / "ref/f.0001.png", 8, 8, 100);
  write_png(dir / "new/f.0001.png", 8, 8, 100);
  write_png(dir / "ref/f.0002.png", 8, 8, 100);
  write_png(dir / "new/f.0002.png", 8, 8, 140);
  write_png(dir / "ref/f.0003.png", 8, 8, 100);
  CompareRequest rq;
  rq.a = (dir / "ref").string();
  rq.b = (dir / "new/f.####.png").string();
  rq.pairs = match_inputs(rq.a, rq.b);
  rq.sequence = true;
  rq.diff = (dir / "diff/d.####.png").string();
  rq.report_dir = (dir / "report").string();
  const CompareRun run = run_comparison(rq);
  ASSERT_EQ(run.frames.size(), 3u);
  EXPECT_EQ(run.frames[0].comparison.verdict, Verdict::Pass);
  EXPECT_EQ(run.frames[1].comparison.verdict, Verdict::Failure);
  EXPECT_EQ(run.frames[2].comparison.verdict, Verdict::Failure);  // only in A
  EXPECT_EQ(run.verdict(), Verdict::Failure);
  EXPECT_FALSE(fs::exists(dir / "diff/d.0001.png"));
  EXPECT_TRUE(fs::exists(dir / "diff/d.0002.png"));
  EXPECT_FALSE(fs::exists(dir / "report/frames/0001-result.png"));
  for (const char* f :
       {"0002-reference.png", "0002-result.png", "0002-difference.png", "0003-reference.png"})
    EXPECT_TRUE(fs::exists(dir / "report/frames" / f)) << f;
  const std::string html = read_text(dir / "report/index.html");
  EXPECT_NE(html.find("id=\"f0002\""), std::string::npos);
  EXPECT_EQ(html.find("id=\"f0001\""), std::string::npos);
  EXPECT_NE(html.find("class=\"flip\""), std::string::npos);
  EXPECT_NE(html.find("only in A"), std::string::npos);

  const std::string json = comparison_json(run);
  EXPECT_NE(json.find("\"verdict\": \"FAILURE\""), std::string::npos);
  EXPECT_NE(json.find("\"only_in_reference\": [3]"), std::string::npos);
  EXPECT_NE(json.find("\"psnr\": null"), std::string::npos);  // frame 1: identical
}
