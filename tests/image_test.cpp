// src/image: frame files, frame naming and selection, plots, progress.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <thread>

#include "app/progress.h"
#include "figure/plot.h"
#include "figure/plot_axis.h"
#include "figure/text.h"
#include "frames/atomic_file.h"
#include "frames/frame_pattern.h"
#include "frames/frame_reader.h"
#include "frames/frame_writer.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace wingbeat::image;

namespace {

fs::path test_dir() {
  return wingbeat::testing::test_case_dir("image");
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

FrameImage solid(int w, int h, float r, float g, float b, float a = 1) {
  FrameImage image;
  image.width = w;
  image.height = h;
  image.rgba.resize(image.pixel_count() * 4);
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    image.rgba[4 * i] = r;
    image.rgba[4 * i + 1] = g;
    image.rgba[4 * i + 2] = b;
    image.rgba[4 * i + 3] = a;
  }
  return image;
}

// Pixel values as stored in the file, without any decoding.
std::vector<unsigned char> raw_bytes(const std::string& path, int& channels) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // OIIO would premultiply otherwise
  auto in = OIIO::ImageInput::open(path, &config);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  channels = spec.nchannels;
  std::vector<unsigned char> px(spec.image_pixels() * std::size_t(spec.nchannels));
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, px.data()));
  return px;
}

// A frame whose pixels do not compress away, so the file has some size.
FrameImage noisy(int w, int h) {
  FrameImage image = solid(w, h, 0, 0, 0);
  std::uint32_t state = 12345;
  for (std::size_t i = 0; i < image.rgba.size(); ++i) {
    state = state * 1664525u + 1013904223u;
    if (i % 4 != 3) image.rgba[i] = float(state >> 8) / float(1u << 24);
  }
  return image;
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

void truncate_to_half(const fs::path& from, const fs::path& to) {
  std::ifstream in(from, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write_bytes(to, bytes.substr(0, bytes.size() / 2));
}

}  // namespace

// ---------------------------------------------------------------- patterns

TEST(FramePattern, HashRunIsZeroPadded) {
  EXPECT_EQ(expand_pattern("frame.####.exr", 7), "frame.0007.exr");
  EXPECT_EQ(expand_pattern("out/gull/frame.####.png", 120), "out/gull/frame.0120.png");
  EXPECT_EQ(expand_pattern("f#.png", 3), "f3.png");
}

TEST(FramePattern, FrameWiderThanPaddingKeepsAllDigits) {
  EXPECT_EQ(expand_pattern("frame.##.exr", 12345), "frame.12345.exr");
}

TEST(FramePattern, PrintfPlaceholders) {
  EXPECT_EQ(expand_pattern("frame.%04d.exr", 7), "frame.0007.exr");
  EXPECT_EQ(expand_pattern("frame.%d.exr", 7), "frame.7.exr");
  EXPECT_EQ(expand_pattern("frame.%02d.exr", 123), "frame.123.exr");
}

TEST(FramePattern, EveryRunIsExpanded) {
  EXPECT_EQ(expand_pattern("shot_##/frame.####.exr", 5), "shot_05/frame.0005.exr");
}

TEST(FramePattern, PatternWithoutPlaceholderGetsOneBeforeTheExtension) {
  EXPECT_EQ(with_frame_placeholder("out/gull.exr"), "out/gull.####.exr");
  EXPECT_EQ(expand_pattern("out/gull.exr", 7), "out/gull.0007.exr");
  EXPECT_EQ(expand_pattern("out.v2/gull", 7), "out.v2/gull.0007");
  EXPECT_EQ(with_frame_placeholder("a.%04d.png"), "a.%04d.png");
}

TEST(FramePattern, NegativeFramesKeepTheirSign) {
  EXPECT_EQ(expand_pattern("f.####.exr", -3), "f.-0003.exr");
}

TEST(OutputFormat, ByExtension) {
  EXPECT_EQ(output_format("a/b.exr"), "exr");
  EXPECT_EQ(output_format("b.PNG"), "png");
  EXPECT_EQ(output_format("b.tif"), "tif");
  EXPECT_EQ(output_format("b.tiff"), "tif");
  EXPECT_EQ(output_format("b.jpg"), "jpg");
  EXPECT_EQ(output_format("b.JPEG"), "jpg");
  EXPECT_EQ(output_format("b.gif"), std::nullopt);
  EXPECT_EQ(output_format("exr"), std::nullopt);
}

// ---------------------------------------------------------------- frame specs

TEST(FrameSpec, SingleRange) {
  const std::vector<int> frames = parse_frame_spec("1-120", 1, 120);
  ASSERT_EQ(frames.size(), 120u);
  EXPECT_EQ(frames.front(), 1);
  EXPECT_EQ(frames.back(), 120);
}

TEST(FrameSpec, RangeWithStep) {
  const std::vector<int> frames = parse_frame_spec("1-120x4", 1, 120);
  ASSERT_EQ(frames.size(), 30u);
  EXPECT_EQ(frames[0], 1);
  EXPECT_EQ(frames[1], 5);
  EXPECT_EQ(frames.back(), 117);
}

TEST(FrameSpec, ListOfItemsIsSortedAndUnique) {
  EXPECT_EQ(parse_frame_spec("1,5,10-20", 1, 120),
            (std::vector<int>{1, 5, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20}));
  EXPECT_EQ(parse_frame_spec("7", 1, 120), std::vector<int>{7});
  EXPECT_EQ(parse_frame_spec("9, 3-5 ,4,9", 1, 120), (std::vector<int>{3, 4, 5, 9}));
  EXPECT_EQ(parse_frame_spec("1-3,2-4", 1, 120), (std::vector<int>{1, 2, 3, 4}));
}

TEST(FrameSpec, ClipEndsAreInside) {
  EXPECT_EQ(parse_frame_spec("1,120", 1, 120), (std::vector<int>{1, 120}));
}

std::string spec_error(const std::string& spec, int first = 1, int last = 120) {
  try {
    parse_frame_spec(spec, first, last);
  } catch (const FrameSpecError& e) {
    return e.what();
  }
  return "";
}

TEST(FrameSpec, FrameOutsideTheClipIsNamed) {
  EXPECT_NE(spec_error("130").find("frame 130 is outside the clip's frames 1-120"),
            std::string::npos)
      << spec_error("130");
  EXPECT_NE(spec_error("100-130").find("frame 130 is outside"), std::string::npos);
  EXPECT_NE(spec_error("0-10").find("frame 0 is outside"), std::string::npos);
}

TEST(FrameSpec, ReversedRangeIsRejected) {
  EXPECT_NE(spec_error("20-10").find("backwards"), std::string::npos) << spec_error("20-10");
}

TEST(FrameSpec, StepZeroIsRejected) {
  EXPECT_NE(spec_error("1-10x0").find("step"), std::string::npos) << spec_error("1-10x0");
  EXPECT_NE(spec_error("7x2").find("range"), std::string::npos) << spec_error("7x2");
}

TEST(FrameSpec, OverflowIsRejected) {
  EXPECT_NE(spec_error("99999999999").find("too large"), std::string::npos)
      << spec_error("99999999999");
  EXPECT_NE(spec_error("1-10x99999999999").find("too large"), std::string::npos);
}

TEST(FrameSpec, HugeStepDoesNotWrap) {
  const int big = std::numeric_limits<int>::max();
  EXPECT_EQ(parse_frame_spec("1-" + std::to_string(big) + "x" + std::to_string(big), 1, big),
            (std::vector<int>{1}));
}

TEST(FrameSpec, GarbageIsRejectedAndQuoted) {
  for (const char* bad : {"", "   ", "abc", "1-", "-", "1,,2", ",1", "1,", "1-10x", "1-2-3", "1.5",
                          "1 2", "1-10x2x3", "x4"}) {
    const std::string message = spec_error(bad);
    EXPECT_FALSE(message.empty()) << "accepted \"" << bad << "\"";
    EXPECT_NE(message.find("frame spec \"" + std::string(bad) + "\""), std::string::npos)
        << message;
  }
}

// ---------------------------------------------------------------- writing

TEST(WriteFrame, PngIsSrgbEncoded) {
  const fs::path dir = test_dir();
  FrameImage image = solid(2, 1, 0.5f, 0.5f, 0.5f);
  image.rgba[4] = image.rgba[5] = image.rgba[6] = 0.2140f;
  const std::string path = (dir / "srgb.png").string();
  write_frame(path, image, {});
  int channels = 0;
  const std::vector<unsigned char> px = raw_bytes(path, channels);
  ASSERT_EQ(channels, 4);
  EXPECT_EQ(px[0], 188);  // sRGB curve; gamma 2.2 would give 186
  EXPECT_NEAR(px[4], 128, 1);
  EXPECT_EQ(px[3], 255);
}

TEST(WriteFrame, PngWithoutAlphaIsRgb) {
  const fs::path dir = test_dir();
  const std::string path = (dir / "rgb.png").string();
  write_frame(path, solid(3, 2, 0.5f, 0.5f, 0.5f), {}, WriteOptions{.alpha = false});
  int channels = 0;
  const std::vector<unsigned char> px = raw_bytes(path, channels);
  EXPECT_EQ(channels, 3);
  EXPECT_EQ(px[0], 188);
}

TEST(WriteFrame, PngAlphaIsUnpremultiplied) {
  const fs::path dir = test_dir();
  const std::string path = (dir / "alpha.png").string();
  // Premultiplied 0.25 at alpha 0.5 is colour 0.5.
  write_frame(path, solid(1, 1, 0.25f, 0.25f, 0.25f, 0.5f), {});
  int channels = 0;
  const std::vector<unsigned char> px = raw_bytes(path, channels);
  ASSERT_EQ(channels, 4);
  EXPECT_EQ(px[0], 188);
  EXPECT_EQ(px[3], 128);
  // And reading it back premultiplies again.
  const FrameImage back = read_frame(path);
  EXPECT_NEAR(back.rgba[0], 0.25f, 0.004f);
  EXPECT_NEAR(back.rgba[3], 0.5f, 0.003f);
}

TEST(WriteFrame, TiffIs16BitSrgbAndJpegHasNoAlpha) {
  const fs::path dir = test_dir();
  const std::string tif = (dir / "f.tif").string(), jpg = (dir / "f.jpg").string();
  write_frame(tif, solid(4, 4, 0.5f, 0.5f, 0.5f), {});
  write_frame(jpg, solid(16, 16, 0.5f, 0.5f, 0.5f), {});
  auto in = OIIO::ImageInput::open(tif);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT16);
  std::vector<std::uint16_t> px(16 * std::size_t(in->spec().nchannels));
  ASSERT_TRUE(in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::UINT16, px.data()));
  EXPECT_NEAR(px[0], std::lround(65535 * 0.735357), 2);
  int channels = 0;
  const std::vector<unsigned char> j = raw_bytes(jpg, channels);
  EXPECT_EQ(channels, 3);
  EXPECT_NEAR(j[0], 188, 1);
}

FrameImage frame_with_aovs() {
  FrameImage image = solid(3, 2, 0.1f, 0.2f, 0.3f, 0.75f);
  image.depth = {1.5f, 2.25f, 1000.125f, std::numeric_limits<float>::infinity(), 3, 4};
  image.normal = {{0, 1, 0}, {0.6f, 0.8f, 0}, {0, 0, -1}, {0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  image.id = {1, 9, 17, 0, 8, 23};
  return image;
}

TEST(WriteFrame, ExrChannelsAreNamedTypedAndZipped) {
  const fs::path dir = test_dir();
  const std::string path = (dir / "aov.exr").string();
  write_frame(path, frame_with_aovs(), {});
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  for (const char* name : {"R", "G", "B", "A", "Z", "Normal.X", "Normal.Y", "Normal.Z", "id"})
    EXPECT_GE(spec.channelindex(name), 0) << name;
  EXPECT_EQ(spec.nchannels, 9);
  EXPECT_EQ(spec.channelformat(spec.channelindex("R")), OIIO::TypeDesc::HALF);
  EXPECT_EQ(spec.channelformat(spec.channelindex("Normal.Y")), OIIO::TypeDesc::HALF);
  EXPECT_EQ(spec.channelformat(spec.channelindex("Z")), OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(spec.channelformat(spec.channelindex("id")), OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(spec.get_string_attribute("compression"), "zip");
}

TEST(WriteFrame, ExrRoundTripsByChannelName) {
  const fs::path dir = test_dir();
  const std::string path = (dir / "aov.exr").string();
  const FrameImage image = frame_with_aovs();
  write_frame(path, image, {});
  const FrameImage back = read_frame(path);
  ASSERT_EQ(back.width, 3);
  ASSERT_EQ(back.height, 2);
  ASSERT_EQ(back.depth.size(), 6u);
  ASSERT_EQ(back.normal.size(), 6u);
  ASSERT_EQ(back.id.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(back.depth[i], image.depth[i]) << i;  // float: exact, +inf kept
    EXPECT_EQ(back.id[i], image.id[i]) << i;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.normal[i][c], image.normal[i][c], 1e-3) << i;
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(back.rgba[4 * i + c], image.rgba[4 * i + c], 1e-3);
  }
}

TEST(WriteFrame, ExrWithoutAovsHasOnlyRgba) {
  const fs::path dir = test_dir();
  const std::string path = (dir / "beauty.exr").string();
  write_frame(path, solid(2, 2, 1, 0, 0), {});
  const FrameImage back = read_frame(path);
  EXPECT_TRUE(back.depth.empty());
  EXPECT_TRUE(back.normal.empty());
  EXPECT_TRUE(back.id.empty());
  EXPECT_NEAR(back.rgba[0], 1.0f, 1e-3);
}

TEST(WriteFrame, MetadataIsRecorded) {
  const fs::path dir = test_dir();
  FrameMetadata m;
  m.scene = "scenes/gull.toml";
  m.frame = 12;
  m.spp = 64;
  m.seed = 18446744073709551557ull;  // needs all 64 bits
  m.embree_version = "3.13.5";
  m.embree_isa = "avx2";
  for (const char* name : {"m.exr", "m.png", "m.tif", "m.jpg"}) {
    const std::string path = (dir / name).string();
    write_frame(path, solid(2, 2, 0.5f, 0.5f, 0.5f), m);
    const FrameMetadata back = read_frame_metadata(path);
    EXPECT_EQ(back.scene, m.scene) << name;
    EXPECT_EQ(back.frame, m.frame) << name;
    EXPECT_EQ(back.spp, m.spp) << name;
    EXPECT_EQ(back.seed, m.seed) << name;
    EXPECT_EQ(back.embree_version, m.embree_version) << name;
    EXPECT_EQ(back.embree_isa, m.embree_isa) << name;
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().get_string_attribute("Software"), "wingbeat " WINGBEAT_VERSION) << name;
  }
}

TEST(WriteFrame, ParentFoldersAreCreated) {
  const fs::path dir = test_dir();
  const fs::path path = dir / "out" / "clip" / "frame.0001.png";
  write_frame(path.string(), solid(1, 1, 0, 0, 0), {});
  EXPECT_TRUE(fs::is_regular_file(path));
}

TEST(WriteFrame, AtomicWriteLeavesNoTempAndReplacesAnOldFrame) {
  const fs::path dir = test_dir();
  const std::string path = (dir / "frame.0001.png").string();
  write_frame(path, solid(2, 2, 1, 0, 0), {});
  write_frame(path, solid(2, 2, 0, 0, 1), {});
  EXPECT_EQ(listing(dir), std::vector<std::string>{"frame.0001.png"});
  int channels = 0;
  const std::vector<unsigned char> px = raw_bytes(path, channels);
  EXPECT_EQ(px[0], 0);
  EXPECT_EQ(px[2], 255);
}

TEST(WriteFrame, TempFileIsHiddenNextToTheFrameWithItsExtensionLast) {
  EXPECT_EQ(temp_path_for("out/clip/frame.0001.png", 4242, 0, "node7"),
            "out/clip/.frame.0001.tmp4242@node7.png");
  EXPECT_EQ(temp_path_for("frame.exr", 7, 2, "n"), ".frame.tmp7-2@n.exr");
  // By default the name carries this machine's host name, cut at its first dot.
  EXPECT_EQ(temp_path_for("frame.exr", 7), ".frame.tmp7@" + host_tag() + ".exr");
  EXPECT_EQ(host_tag().find('.'), std::string::npos);
  EXPECT_FALSE(host_tag().empty());
}

TEST(WriteFrame, UnwritableLocationThrowsAndLeavesNothing) {
  const fs::path dir = test_dir();
  write_bytes(dir / "not-a-folder", "x");
  const std::string path = (dir / "not-a-folder" / "clip" / "frame.0001.png").string();
  try {
    write_frame(path, solid(2, 2, 1, 0, 0), {});
    FAIL() << "no WriteError";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_EQ(listing(dir), std::vector<std::string>{"not-a-folder"});
}

TEST(WriteFrame, FailedRenameRemovesTheTempFile) {
  const fs::path dir = test_dir();
  // A folder where the frame should go: everything succeeds up to the rename.
  fs::create_directory(dir / "frame.0001.png");
  EXPECT_THROW(write_frame((dir / "frame.0001.png").string(), solid(2, 2, 1, 0, 0), {}),
               WriteError);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"frame.0001.png"});
}

// A full disk, as far as this process can tell: RLIMIT_FSIZE makes write()
// fail with EFBIG past the limit, as ENOSPC would.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &old_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = old_;
    limit.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }

 private:
  rlimit old_{};
  void (*old_handler_)(int);
};

TEST(WriteFrame, FullDiskIsAnErrorNotATruncatedFrame) {
  const fs::path dir = test_dir();
  for (const char* name : {"full.png", "full.exr", "full.tif", "full.jpg"}) {
    const std::string path = (dir / name).string();
    std::string message;
    {
      FileSizeLimit limit(4096);
      try {
        write_frame(path, noisy(128, 128), {});
      } catch (const WriteError& e) {
        message = e.what();
      }
    }
    EXPECT_NE(message.find(path), std::string::npos) << name << ": " << message;
    EXPECT_TRUE(listing(dir).empty()) << name << " left " << listing(dir).front();
  }
}

TEST(WriteFrame, UnknownExtensionAndBadSizesThrow) {
  const fs::path dir = test_dir();
  EXPECT_THROW(write_frame((dir / "f.gif").string(), solid(1, 1, 0, 0, 0), {}), WriteError);
  FrameImage bad = solid(2, 2, 0, 0, 0);
  bad.depth = {1, 2, 3};
  EXPECT_THROW(write_frame((dir / "f.exr").string(), bad, {}), WriteError);
  EXPECT_TRUE(listing(dir).empty());
}

// ---------------------------------------------------------------- reading

TEST(FrameIsComplete, GoodFramesAreComplete) {
  const fs::path dir = test_dir();
  for (const char* name : {"a.png", "a.exr", "a.tif", "a.jpg"}) {
    const std::string path = (dir / name).string();
    write_frame(path, noisy(64, 64), {});
    EXPECT_TRUE(frame_is_complete(path)) << name;
  }
}

TEST(FrameIsComplete, MissingEmptyAndGarbageAreNot) {
  const fs::path dir = test_dir();
  EXPECT_FALSE(frame_is_complete((dir / "missing.png").string()));
  write_bytes(dir / "empty.png", "");
  EXPECT_FALSE(frame_is_complete((dir / "empty.png").string()));
  write_bytes(dir / "garbage.exr", "this is not an image, it is a note about one");
  EXPECT_FALSE(frame_is_complete((dir / "garbage.exr").string()));
  write_bytes(dir / "garbage.png", std::string("\x89PNG\r\n\x1a\n", 8) + "rubbish");
  EXPECT_FALSE(frame_is_complete((dir / "garbage.png").string()));
  fs::create_directory(dir / "folder.png");
  EXPECT_FALSE(frame_is_complete((dir / "folder.png").string()));
}

TEST(FrameIsComplete, TruncatedFramesAreNot) {
  const fs::path dir = test_dir();
  for (const char* name : {"t.png", "t.exr", "t.tif", "t.jpg"}) {
    const fs::path good = dir / name;
    write_frame(good.string(), noisy(64, 64), {});
    const fs::path cut = dir / ("cut-" + std::string(name));
    truncate_to_half(good, cut);
    EXPECT_FALSE(frame_is_complete(cut.string())) << name;
  }
}

TEST(ReadFrame, MissingFileThrowsReadError) {
  const fs::path dir = test_dir();
  EXPECT_THROW(read_frame((dir / "missing.exr").string()), ReadError);
}

// ---------------------------------------------------------------- plot axes

TEST(PlotAxis, DegreeTicksUseRoundSteps) {
  const AxisTicks t = nice_ticks(-66, 36, 220, 34, StepLadder::Degrees);
  EXPECT_EQ(t.step, 30);
  EXPECT_EQ(t.values, (std::vector<double>{-60, -30, 0, 30}));
  EXPECT_EQ(nice_ticks(-66, 36, 300, 34, StepLadder::Degrees).step, 15);
  EXPECT_EQ(nice_ticks(-66, 36, 400, 34, StepLadder::Degrees).step, 10);
  EXPECT_EQ(nice_ticks(-1.2, 1.2, 220, 34, StepLadder::Degrees).step, 0.5);
}

TEST(PlotAxis, TimeTicksUseOneTwoFive) {
  const AxisTicks t = nice_ticks(0, 4, 1400, 70, StepLadder::Decimal);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  EXPECT_EQ(t.decimals, 1);
  EXPECT_EQ(t.values.size(), 21u);
  EXPECT_EQ(nice_ticks(0, 4, 1400, 150, StepLadder::Decimal).step, 0.5);
}

TEST(PlotAxis, LabelsUseATrueMinusAndNoNegativeZero) {
  EXPECT_EQ(tick_label(-30, 0), "\u221230");
  EXPECT_EQ(tick_label(0.5, 1), "0.5");
  EXPECT_EQ(tick_label(-1e-12, 1), "0.0");
}

// ---------------------------------------------------------------- plot

namespace {

constexpr double kPi = std::numbers::pi;

// Motion spec §3, eqs. 4.1-4.5 (degrees out).
double level_arm1_flap(double p) {
  if (p < kPi / 2) return 0;
  if (p < kPi) return -(2.0 / 3) * p + kPi / 3;
  if (p < 3 * kPi / 2) return -kPi / 3;
  return (2.0 / 3) * p - (4.0 / 3) * kPi;
}
double g(double p) {
  return p < kPi ? -(kPi / 3) * std::sin(p) : -(kPi / 6) * std::sin(p);
}
double h(double p) {
  return p < kPi ? -(4 * kPi / 9) * std::sin(p) : -(5 * kPi / 18) * std::sin(p);
}
double descent_arm2_sweep(double p) {
  return p < kPi ? -(kPi / 36) * std::sin(p) : -(kPi / 90) * std::sin(p);
}

struct Angles {
  double arm1_flap = 0, arm1_sweep = 0, arm2_flap = 0, arm2_sweep = 0;
};
Angles angles(const std::string& mode, double p) {
  if (mode == "level") return {level_arm1_flap(p), 0, g(p), 0};
  if (mode == "ascent") return {g(p), 0, h(p), 0};
  return {0, (kPi / 180) * std::sin(p), 0, descent_arm2_sweep(p)};
}

double smoothstep(double a, double b, double t) {
  const double x = std::clamp((t - a) / (b - a), 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// A 4 s clip at 3 Hz: level, blend to ascent, ascent, blend to descent,
// descent, with a turn to the left in the middle.
PlotData synthetic_plot() {
  PlotData data;
  data.title = "gull \u2014 natural model, 3.0 Hz, 4.0 s";
  data.modes = {{0.0, 1.2, "level"},
                {1.2, 1.7, "level\u2192ascent"},
                {1.7, 2.5, "ascent"},
                {2.5, 2.9, "ascent\u2192descent"},
                {2.9, 4.0, "descent"}};
  PlotPanel arm1{"arm1 (inner wing)", "degrees", {}}, arm2{"arm2 (hand wing)", "degrees", {}},
      body{"body attitude", "degrees", {}};
  const std::array<float, 3> blue = {0.12f, 0.38f, 0.72f}, orange = {0.89f, 0.40f, 0.05f},
                             purple = {0.55f, 0.22f, 0.62f}, teal = {0.05f, 0.55f, 0.45f};
  arm1.series = {{"flap", blue, {}}, {"sweep", orange, {}}};
  arm2.series = {{"flap", blue, {}}, {"sweep", orange, {}}};
  body.series = {{"bank", purple, {}}, {"climb", teal, {}}};
  const double deg = 180 / kPi;
  for (int i = 0; i <= 960; ++i) {
    const double t = i / 240.0;
    const double phase = std::fmod(2 * kPi * 3.0 * t, 2 * kPi);
    Angles a;
    auto mix = [&](const Angles& x, const Angles& y, double w) {
      return Angles{x.arm1_flap + (y.arm1_flap - x.arm1_flap) * w,
                    x.arm1_sweep + (y.arm1_sweep - x.arm1_sweep) * w,
                    x.arm2_flap + (y.arm2_flap - x.arm2_flap) * w,
                    x.arm2_sweep + (y.arm2_sweep - x.arm2_sweep) * w};
    };
    if (t < 1.2)
      a = angles("level", phase);
    else if (t < 1.7)
      a = mix(angles("level", phase), angles("ascent", phase), (t - 1.2) / 0.5);
    else if (t < 2.5)
      a = angles("ascent", phase);
    else if (t < 2.9)
      a = mix(angles("ascent", phase), angles("descent", phase), (t - 2.5) / 0.4);
    else
      a = angles("descent", phase);
    data.time_s.push_back(t);
    arm1.series[0].values.push_back(a.arm1_flap * deg);
    arm1.series[1].values.push_back(a.arm1_sweep * deg);
    arm2.series[0].values.push_back(a.arm2_flap * deg);
    arm2.series[1].values.push_back(a.arm2_sweep * deg);
    body.series[0].values.push_back(-22 * smoothstep(0.6, 1.6, t) * (1 - smoothstep(2.4, 3.4, t)));
    body.series[1].values.push_back(18 * smoothstep(1.2, 1.9, t) - 30 * smoothstep(2.4, 3.1, t));
  }
  data.panels = {arm1, arm2, body};
  return data;
}

struct Decoded {
  int width = 0, height = 0, channels = 0;
  std::vector<float> px;  // sRGB-encoded, as stored
  const float* at(int x, int y) const { return &px[(std::size_t(y) * width + x) * channels]; }
};

Decoded decode(const std::string& path) {
  Decoded d;
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in);
  if (!in) return d;
  d.width = in->spec().width;
  d.height = in->spec().height;
  d.channels = in->spec().nchannels;
  d.px.resize(std::size_t(d.width) * d.height * d.channels);
  in->read_image(0, 0, 0, d.channels, OIIO::TypeDesc::FLOAT, d.px.data());
  return d;
}

// Pixels in rows [y0, y1) close to `color`.
int count_near(const Decoded& d, int x0, int y0, int x1, int y1, const std::array<float, 3>& color,
               float tolerance) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const float* p = d.at(x, y);
      if (std::fabs(p[0] - color[0]) < tolerance && std::fabs(p[1] - color[1]) < tolerance &&
          std::fabs(p[2] - color[2]) < tolerance)
        ++n;
    }
  return n;
}

}  // namespace

TEST(Plot, WritesAPngOfTheRequestedSizeWithCurvesInEveryPanel) {
  const fs::path dir = test_dir();
  const std::string path = (dir / "motion.png").string();
  const PlotData data = synthetic_plot();
  write_plot(path, data, {1600, 1000});
  const Decoded d = decode(path);
  ASSERT_EQ(d.width, 1600);
  ASSERT_EQ(d.height, 1000);
  EXPECT_EQ(d.channels, 3);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"motion.png"});

  // Panels share the rows between the title and the time axis about equally;
  // each third must hold its own first curve's colour.
  const int top = 70, bottom = 1000 - 74;
  for (int i = 0; i < 3; ++i) {
    const int y0 = top + (bottom - top) * i / 3, y1 = top + (bottom - top) * (i + 1) / 3;
    const auto& color = data.panels[std::size_t(i)].series[0].color;
    EXPECT_GT(count_near(d, 0, y0, d.width, y1, color, 0.05f), 500) << "panel " << i;
  }
}

TEST(Plot, DrawsTextForTitleTicksAndAxisLabels) {
  const fs::path dir = test_dir();
  const std::string path = (dir / "motion.png").string();
  write_plot(path, synthetic_plot());
  const Decoded d = decode(path);
  const std::array<float, 3> ink = {0.2f, 0.2f, 0.22f};
  EXPECT_GT(count_near(d, 0, 0, d.width, 60, ink, 0.15f), 100) << "title";
  EXPECT_GT(count_near(d, 0, d.height - 74, d.width, d.height, ink, 0.15f), 100) << "time axis";
  EXPECT_GT(count_near(d, 0, 70, 90, d.height - 74, ink, 0.15f), 100) << "value axis";
}

TEST(Plot, SizeIsHonoured) {
  const fs::path dir = test_dir();
  const std::string path = (dir / "small.png").string();
  write_plot(path, synthetic_plot(), {1200, 800});
  const Decoded d = decode(path);
  EXPECT_EQ(d.width, 1200);
  EXPECT_EQ(d.height, 800);
}

TEST(Plot, MissingFontIsAClearError) {
  const fs::path dir = test_dir();
  ::setenv("WINGBEAT_FONT", "/nonexistent/NoSuchFont.ttf", 1);
  try {
    write_plot((dir / "p.png").string(), synthetic_plot());
    ::unsetenv("WINGBEAT_FONT");
    FAIL() << "no FontError";
  } catch (const FontError& e) {
    ::unsetenv("WINGBEAT_FONT");
    EXPECT_NE(std::string(e.what()).find("/nonexistent/NoSuchFont.ttf"), std::string::npos);
  }
  EXPECT_TRUE(listing(dir).empty());
}

TEST(Plot, InconsistentDataIsRejected) {
  PlotData data = synthetic_plot();
  data.panels[1].series[0].values.pop_back();
  EXPECT_THROW(draw_plot(data), PlotError);
  EXPECT_THROW(draw_plot(synthetic_plot(), {1600, 200}), PlotError);
}

// ---------------------------------------------------------------- progress

std::string captured(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += char(c);
  return text;
}

TEST(Progress, LogGetsOneLinePerFrame) {
  std::FILE* f = std::tmpfile();
  {
    Progress progress(120, false, f, false);
    progress.frame_done(1, 3.514, 11.2e6, "out/gull.0001.exr");
    progress.frame_done(2, 2.0, 0);
    progress.finish();
  }
  EXPECT_EQ(captured(f),
            "frame 1 (1/120) out/gull.0001.exr 3.51 s 3.2 Mrays/s\n"
            "frame 2 (2/120) 2.00 s\n");
  std::fclose(f);
}

TEST(Progress, FrameSelectionsShowTheFrameNumber) {
  std::FILE* f = std::tmpfile();
  Progress progress(30, false, f, false);
  progress.frame_done(37, 1.0, 1e6);
  EXPECT_EQ(captured(f), "frame 37 (1/30) 1.00 s 1.0 Mrays/s\n");
  std::fclose(f);
}

// Issue 19: a run over frames 1, 2 and 31 printed "frame 1/3", "frame 2/3"
// and then "frame 31 (3/3)"; every line now has one form.
TEST(Progress, EveryLineHasTheSameForm) {
  std::FILE* f = std::tmpfile();
  {
    Progress progress(3, false, f, false);
    progress.frame_done(1, 1.0, 0);
    progress.frame_skipped(2);
    progress.frame_done(31, 1.0, 0);
  }
  EXPECT_EQ(captured(f),
            "frame 1 (1/3) 1.00 s\n"
            "frame 2 (2/3) complete on disk, skipped\n"
            "frame 31 (3/3) 1.00 s\n");
  std::fclose(f);
}

TEST(Progress, TilesInsideAFrameReachALogOncePerInterval) {
  std::FILE* f = std::tmpfile();
  {
    Progress progress(4, false, f, false);
    progress.frame_done(1, 1.0, 0);
    // The default interval is a minute: 500 quick tiles print nothing.
    for (int t = 1; t <= 500; ++t) progress.tiles_done(2, t, 1000);
    EXPECT_EQ(captured(f), "frame 1 (1/4) 1.00 s\n");
    progress.set_log_interval(0);
    progress.tiles_done(2, 501, 1000);
  }
  const std::string text = captured(f);
  // The frame being rendered (the 2nd of 4), the tiles, and an ETA.
  EXPECT_NE(text.find("\nframe 2 (2/4) tiles 501/1000 elapsed 0:00 ETA "), std::string::npos)
      << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2);
  std::fclose(f);
}

TEST(Progress, TerminalShowsTilesOnTheBarsLine) {
  std::FILE* f = std::tmpfile();
  {
    Progress progress(2, false, f, true);
    progress.tiles_done(1, 10, 40);  // the first call after 0.25 s
  }
  const std::string text = captured(f);
  // Sooner than 0.25 s after the start: nothing, then the line ended.
  EXPECT_EQ(text.find("tiles"), std::string::npos) << text;
  std::fclose(f);
  std::FILE* g = std::tmpfile();
  {
    Progress progress(2, false, g, true);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    progress.tiles_done(1, 10, 40);
  }
  const std::string shown = captured(g);
  EXPECT_NE(shown.find("\rframe 1 (1/2) tiles 10/40  elapsed 0:00  ETA 0:0"), std::string::npos)
      << shown;
  EXPECT_EQ(std::count(shown.begin(), shown.end(), '\n'), 1);
  std::fclose(g);
}

TEST(Progress, TerminalGetsOneUpdatingBar) {
  std::FILE* f = std::tmpfile();
  {
    Progress progress(4, false, f, true);
    progress.frame_done(1, 1.0, 2e6);
    progress.frame_done(2, 1.0, 2e6);
  }  // the destructor ends the line
  const std::string text = captured(f);
  EXPECT_NE(
      text.find(
          "\r[###############...............] frame 2 (2/4)  elapsed 0:00  ETA 0:00  2.0 Mrays/s"),
      std::string::npos)
      << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  std::fclose(f);
}

TEST(Progress, SkippedFramesAreCountedButNotTimed) {
  std::FILE* f = std::tmpfile();
  {
    Progress progress(3, false, f, false);
    progress.frame_skipped(1, "out/gull.0001.exr");
    progress.frame_done(2, 1.5, 3e6, "out/gull.0002.exr");
  }
  EXPECT_EQ(captured(f),
            "frame 1 (1/3) out/gull.0001.exr complete on disk, skipped\n"
            "frame 2 (2/3) out/gull.0002.exr 1.50 s 2.0 Mrays/s\n");
  std::fclose(f);
  std::FILE* g = std::tmpfile();
  {
    Progress progress(3, false, g, true);
    progress.frame_skipped(1);
  }
  // Nothing rendered yet: no ETA to give.
  EXPECT_EQ(captured(g).find("ETA"), std::string::npos) << captured(g);
  std::fclose(g);
}

TEST(Progress, QuietPrintsNothing) {
  std::FILE* f = std::tmpfile();
  {
    Progress progress(2, true, f, true);
    progress.frame_done(1, 1.0, 1e6);
    progress.finish();
  }
  EXPECT_EQ(captured(f), "");
  std::fclose(f);
}

TEST(Progress, DurationsReadAsClockTimes) {
  EXPECT_EQ(Progress::format_duration(42), "0:42");
  EXPECT_EQ(Progress::format_duration(378), "6:18");
  EXPECT_EQ(Progress::format_duration(3723), "1:02:03");
}
