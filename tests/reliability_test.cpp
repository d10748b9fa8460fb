// What keeps a long render from dying late or losing work: the checks before
// the first frame, the command-line values, stale temporaries, and the fuzz
// cases that once crashed the scene parser. The end-to-end behaviour (kill,
// resume, full disk, every bad scene) is in tests/cli/*.sh.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include "app/cli_error.h"
#include "app/preflight.h"
#include "app/scene_options.h"
#include "app/stale_temps.h"
#include "frames/atomic_file.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace wingbeat;
using namespace wingbeat::app;
using wingbeat::testing::temp_dir;
namespace fs = std::filesystem;

namespace {

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_.empty())
      ::unsetenv(name_);
    else
      ::setenv(name_, old_.c_str(), 1);
  }

 private:
  const char* name_;
  std::string old_;
};

std::string usage_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

// A pid that belonged to a process which has exited.
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

void touch(const fs::path& p) {
  std::ofstream(p) << "partial";
}

constexpr const char* kScene =
    "[clip]\nframes = 12\n[[bird]]\nroute = [[0,2,0],[10,10,0],[20,10,0],[30,2,0]]\n";

}  // namespace

TEST(MemoryEstimate, GrowsWithPixelsAndFormat) {
  const MemoryEstimate small = estimate_memory({960, 540, 1, "png"});
  const MemoryEstimate big = estimate_memory({16384, 16384, 1, "png"});
  const MemoryEstimate exr = estimate_memory({16384, 16384, 1, "exr"});
  EXPECT_EQ(big.film, 16384ull * 16384 * 36);  // RGBA, depth, normal, id as floats
  EXPECT_GT(big.total(), 12ull << 30);
  EXPECT_LT(small.total(), 512ull << 20);
  EXPECT_GT(exr.encode, big.encode);
  EXPECT_EQ(small.scene, big.scene);
  EXPECT_GT(estimate_memory({960, 540, 10000, "png"}).scene, small.scene + (100ull << 20));
}

TEST(MemoryEstimate, PreviewIsCountedAndNamedOnlyWhenThereIsOne) {
  MemoryRequest r{1920, 1080, 1, "png"};
  EXPECT_EQ(estimate_memory(r).preview, 0u);
  EXPECT_EQ(estimate_memory(r).describe("png").find("preview"), std::string::npos);
  r.preview_frames = 10000;
  r.preview_width = 480;
  r.preview_height = 270;
  const MemoryEstimate e = estimate_memory(r);
  EXPECT_EQ(e.preview, 10000ull * 480 * 270 * 4);
  EXPECT_NE(e.describe("png").find("+ preview 4.8 GiB"), std::string::npos) << e.describe("png");
}

TEST(MemoryEstimate, AFrameHeldByTheWriterThreadIsAnotherFilm) {
  MemoryRequest r{1920, 1080, 1, "png"};
  const std::uint64_t one = estimate_memory(r).film;
  r.frames_in_writer = 1;  // render's writer thread: a frame encoding while the next renders
  // A PNG frame waiting for its writer holds its RGBA only (16 B a pixel);
  // an EXR one every pass it writes, a whole film.
  EXPECT_EQ(estimate_memory(r).film, one + 1920ull * 1080 * 16);
  EXPECT_EQ(one, 1920ull * 1080 * 36);
  MemoryRequest e{1920, 1080, 1, "exr"};
  const std::uint64_t one_exr = estimate_memory(e).film;
  e.frames_in_writer = 1;
  EXPECT_EQ(estimate_memory(e).film, 2 * one_exr);
}

TEST(CheckMemory, RefusesWithTheEstimateAndWhatIsAvailable) {
  const ScopedEnv limit("WINGBEAT_MEMORY_LIMIT_MB", "300");
  EXPECT_EQ(available_memory().bytes, 300ull << 20);
  EXPECT_EQ(available_memory().source, "WINGBEAT_MEMORY_LIMIT_MB");
  EXPECT_NO_THROW(check_memory({96, 54, 1, "png"}));
  const std::string message = usage_error_of([] { check_memory({16384, 16384, 3, "exr"}); });
  EXPECT_NE(message.find("not enough memory: rendering 16384x16384 frames needs about 25.2 GiB"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("film and AOVs 9.0 GiB + EXR encoding 16.0 GiB + scene"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("only 300 MiB is available (WINGBEAT_MEMORY_LIMIT_MB)"), std::string::npos)
      << message;
}

TEST(CheckMemory, ABadLimitIsAUsageError) {
  const ScopedEnv limit("WINGBEAT_MEMORY_LIMIT_MB", "12GB");
  EXPECT_NE(usage_error_of([] {
              available_memory();
            }).find("WINGBEAT_MEMORY_LIMIT_MB: expected a whole number of MiB, got '12GB'"),
            std::string::npos);
}

TEST(AvailableMemory, IsSomethingOnLinux) {
  ::unsetenv("WINGBEAT_MEMORY_LIMIT_MB");
  const AvailableMemory m = available_memory();
  EXPECT_GT(m.bytes, 16ull << 20);
  EXPECT_LT(m.bytes, ~0ull);
  EXPECT_NE(m.source, "unknown");
}

TEST(CheckOutputFolder, CreatesTheFolderAndLeavesNoProbe) {
  const fs::path dir = temp_dir("reliability-folder");
  check_output_folder((dir / "a" / "b" / "frame.0001.png").string());
  EXPECT_TRUE(fs::is_directory(dir / "a" / "b"));
  EXPECT_TRUE(fs::is_empty(dir / "a" / "b"));
}

TEST(CheckOutputFolder, AFileInTheWayIsRefused) {
  const fs::path dir = temp_dir("reliability-file-in-way");
  touch(dir / "file");
  const std::string message =
      usage_error_of([&] { check_output_folder((dir / "file" / "sub" / "f.png").string()); });
  EXPECT_NE(
      message.find("output folder '" + (dir / "file" / "sub").string() + "' cannot be created"),
      std::string::npos)
      << message;
}

TEST(Resolution, ParsesOnlyWidthXHeight) {
  EXPECT_EQ(parse_resolution("1920x1080"), (std::pair<long long, long long>{1920, 1080}));
  EXPECT_EQ(parse_resolution("8X6"), (std::pair<long long, long long>{8, 6}));
  EXPECT_EQ(parse_resolution("99999999999x1"), (std::pair<long long, long long>{99999999999, 1}));
  for (const char* bad : {"", "1920", "x1080", "1920x", "1920x1080x1", " 19x10", "19x10 ", "19*10",
                          "1e3x10", "99999999999999999999x1"})
    EXPECT_FALSE(parse_resolution(bad)) << bad;
}

TEST(Resolution, OutOfRangeIsAUsageError) {
  scene::SceneDesc sc = scene::parse_scene(kScene, "s.toml");
  for (const char* bad : {"0x10", "10x0", "16385x10", "-5x10", "99999999999x10"}) {
    QualityFlags q;
    q.resolution = bad;
    EXPECT_NE(usage_error_of([&] { q.apply(sc); }).find("each side must be 1-16384"),
              std::string::npos)
        << bad;
  }
  QualityFlags q;
  q.resolution = "16384x1";
  q.apply(sc);
  EXPECT_EQ(sc.render.width, 16384);
}

TEST(Frames, OutsideTheClipSaysWhereTheClipLengthIsSet) {
  const scene::SceneDesc sc = scene::parse_scene(kScene, "s.toml");
  EXPECT_EQ(frames_or_throw(sc, std::nullopt).size(), 12u);
  EXPECT_EQ(frames_or_throw(sc, std::string("2-4")), (std::vector<int>{2, 3, 4}));
  const std::string message = usage_error_of([&] { frames_or_throw(sc, std::string("0-500")); });
  EXPECT_EQ(message,
            "--frames: frame spec \"0-500\": frame 0 is outside the clip's frames 1-12 (the clip's "
            "length is set at s.toml:2:10)");
  const scene::SceneDesc derived =
      scene::parse_scene("[[bird]]\nroute = [[0,2,0],[10,10,0],[20,10,0],[30,2,0]]\n", "d.toml");
  EXPECT_NE(usage_error_of([&] {
              frames_or_throw(derived, std::string("1-100000"));
            }).find("the clip lasts as long as its slowest bird's flight; d.toml"),
            std::string::npos);
}

TEST(StaleTemps, OwnerReadsTheNamesTheAtomicWriterMakes) {
  const std::string frame = "out/clip/frame.0007.png";
  const auto name = [](const std::string& p) { return fs::path(p).filename().string(); };
  const auto owner = temp_owner(frame, name(image::temp_path_for(frame, 4242)));
  ASSERT_TRUE(owner);
  EXPECT_EQ(owner->pid, 4242);
  EXPECT_EQ(owner->host, image::host_tag());
  const auto retry = temp_owner(frame, name(image::temp_path_for(frame, 17, 3, "render-node-2")));
  ASSERT_TRUE(retry);
  EXPECT_EQ(retry->pid, 17);
  EXPECT_EQ(retry->host, "render-node-2");
  // The names of wingbeat before hosts were recorded: this host's.
  const auto old = temp_owner(frame, ".frame.0007.tmp99-1.png");
  ASSERT_TRUE(old);
  EXPECT_EQ(old->pid, 99);
  EXPECT_EQ(old->host, "");
  for (const char* other :
       {"frame.0007.png", ".frame.0008.tmp12.png", ".frame.0007.tmp.png", ".frame.0007.tmp12.exr",
        ".frame.0007.tmpx12.png", ".frame.0007.tmp12-.png", ".frame.0007.tmp12-a.png",
        ".frame.0007.tmp12@.png", ".frame.0007.tmp12@a b.png", ".frame.0007.tmp@h.png"})
    EXPECT_FALSE(temp_owner(frame, other)) << other;
}

TEST(StaleTemps, DeadWritersTemporariesGoLiveOnesStay) {
  const fs::path dir = temp_dir("reliability-stale");
  const std::string f7 = (dir / "frame.0007.png").string(), f8 = (dir / "frame.0008.png").string();
  const std::string dead = image::temp_path_for(f7, dead_pid());
  const std::string dead_retry = image::temp_path_for(f8, dead_pid(), 2);
  const std::string live = image::temp_path_for(f8, static_cast<long>(::getppid()));
  const std::string not_ours = (dir / ".frame.0009.tmp1.png").string();  // not a frame of this run
  // A dead pid on another host sharing the folder may be a live writer there.
  const std::string other_host = image::temp_path_for(f7, dead_pid(), 0, "other-host");
  for (const auto& p : {dead, dead_retry, live, not_ours, other_host, f7}) touch(p);
  std::vector<std::string> removed =
      remove_stale_temps({f7, f8, (dir / "none" / "f.png").string()});
  std::sort(removed.begin(), removed.end());
  std::vector<std::string> expected = {dead, dead_retry};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(removed, expected);
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(not_ours));
  EXPECT_TRUE(fs::exists(other_host));
  EXPECT_TRUE(fs::exists(f7));  // frames themselves are never touched
}

// Inputs that once crashed or hung the scene parser (tests/fuzz/run.sh keeps
// them); each must now load or fail with a SceneError, under the sanitizers.
TEST(FuzzRegressions, EveryKeptCrashParsesCleanly) {
  const fs::path dir = fs::path(WINGBEAT_SOURCE_DIR) / "tests" / "fuzz" / "crashes";
  if (!fs::exists(dir)) GTEST_SKIP() << "no regression cases kept";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      (void)scene::parse_scene(text, entry.path().filename().string());
    } catch (const scene::SceneError&) {
    }
    ++n;
  }
  RecordProperty("cases", n);
}
