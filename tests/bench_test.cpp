// `wingbeat bench` runs end to end on a tiny case and reports every number
// finite and positive. Not a timed test: the targets are for the full run
// (docs/performance.md), on a machine of its own.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.h"

using namespace wingbeat::testing;

namespace {

// The number after "key": in a JSON text (the first such key), NaN if the
// key is missing or not followed by a number. (Not std::regex: GCC 12 warns
// inside it under the sanitizers.)
double json_number(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\": ";
  const size_t at = json.find(quoted);
  if (at == std::string::npos) return std::nan("");
  const char* start = json.c_str() + at + quoted.size();
  char* end = nullptr;
  const double v = std::strtod(start, &end);
  return end == start ? std::nan("") : v;
}

// The text of a JSON object value, "key": {...}, without nested objects.
std::string json_object(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\": {";
  const size_t at = json.find(quoted);
  if (at == std::string::npos) return "";
  const size_t close = json.find('}', at);
  return close == std::string::npos
             ? ""
             : json.substr(at + quoted.size() - 1, close - at - quoted.size() + 2);
}

std::string tiny_bench(const std::string& json_path, const std::string& extra) {
  return "bench " + source_path("scenes/fig5_1_natural.toml") +
         " --resolution 64x36 --spp 1 --flock " + source_path("scenes/flock.toml") +
         " --flock-sizes 1,10 --repeat 1 --method-seconds 0.01 --motion-seconds 0.05" +
         " --clip-frames 3 --quiet --scale-flock " + source_path("scenes/flock.toml") +
         " --scale-sizes 1,10 --json " + json_path + " " + extra;
}

}  // namespace

TEST(Bench, RunsOnATinyCaseWithFinitePositiveNumbers) {
  const auto dir = temp_dir("bench_tiny");
  const std::string json_path = (dir / "bench.json").string();
  const CommandRun r = run_wingbeat(tiny_bench(json_path, "--no-rss"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* row : {"Embree alone", "render efficiency", "render efficiency, Embree on AVX2",
                          "clip of 3 frames on disk", "update, flock of 1 / 10 birds",
                          "motion, one core", "thread scaling"})
    EXPECT_NE(r.output.find(row), std::string::npos) << row << " missing from\n" << r.output;

  const std::string json = read_text(json_path);
  for (const char* key :
       {"embree_limit_mrays", "render_mrays", "render_efficiency", "motion_bird_frames_per_s",
        "motion_scalar_bird_frames_per_s", "thread_scaling", "frame_ms", "render_efficiency_avx2",
        "clip_frame_ratio"}) {
    const double v = json_number(json, key);
    EXPECT_TRUE(std::isfinite(v) && v > 0) << key << " = " << v << " in\n" << json;
  }
  const std::string update = json_object(json, "update_ms");
  ASSERT_FALSE(update.empty()) << json;
  for (const char* key : {"scene", "frame_share", "1", "10"}) {
    const double v = json_number(update, key);
    EXPECT_TRUE(std::isfinite(v) && v > 0) << "update_ms." << key << " = " << v;
  }
  // The large flock's planning, setup per bird and updates (issues 15, 18).
  for (const char* key : {"flock_plan_s", "flock_setup_us_per_bird", "flock_update_growth"}) {
    const double v = json_number(json, key);
    EXPECT_TRUE(std::isfinite(v) && v > 0) << key << " = " << v << " in\n" << json;
  }
  const std::string scale = json_object(json, "flock_update_ms");
  for (const char* key : {"1", "10"}) {
    const double v = json_number(scale, key);
    EXPECT_TRUE(std::isfinite(v) && v > 0) << "flock_update_ms." << key << " = " << v;
  }
  // Each way of calling Embree was timed, for each kind of ray.
  for (const char* method : {"rtcIntersect1", "rtcIntersect8", "rtcIntersect16", "rtcIntersect1M",
                             "rtcOccluded1", "rtcOccluded8", "rtcOccluded1M"}) {
    const double v = json_number(json, method);
    EXPECT_TRUE(std::isfinite(v) && v > 0) << method << " = " << v;
  }
  EXPECT_NE(json.find("\"peak_rss_mb\": null"), std::string::npos) << "--no-rss measures no memory";
}

TEST(Bench, MeasuresPeakMemoryInAChildProcess) {
  const auto dir = temp_dir("bench_rss");
  const std::string json_path = (dir / "bench.json").string();
  const CommandRun r = run_wingbeat(tiny_bench(json_path, "--rss-resolution 32x18"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double rss = json_number(read_text(json_path), "peak_rss_mb");
  EXPECT_TRUE(std::isfinite(rss) && rss > 1 && rss < 1 << 20) << rss;
}

TEST(Bench, RefusesBadCountsBeforeMeasuring) {
  for (const char* sizes : {"0", "1,x", "5000"}) {
    const CommandRun r = run_wingbeat("bench " + source_path("scenes/fig5_1_natural.toml") +
                                      " --flock " + source_path("scenes/flock.toml") +
                                      " --flock-sizes " + sizes + " --no-rss --quiet");
    EXPECT_EQ(r.exit_code, 2) << sizes << ": " << r.output;
    EXPECT_NE(r.output.find("--flock-sizes"), std::string::npos) << r.output;
  }
}

// --cpu-time: the frame and Embree alone on the thread's CPU clock, which
// sees only that thread's work, so one thread or a usage error.
TEST(Bench, CpuTimeNeedsOneThreadAndSaysItsClock) {
  const auto dir = temp_dir("bench_cpu");
  const std::string json_path = (dir / "bench.json").string();
  const CommandRun refused = run_wingbeat(tiny_bench(json_path, "--no-rss --cpu-time --threads 2"));
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--cpu-time"), std::string::npos) << refused.output;
  const CommandRun r = run_wingbeat(tiny_bench(json_path, "--no-rss --cpu-time --threads 1"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string json = read_text(json_path);
  EXPECT_NE(json.find("\"clock\": \"thread_cpu\""), std::string::npos) << json;
  for (const char* key : {"embree_limit_mrays", "render_mrays", "render_efficiency"}) {
    const double v = json_number(json, key);
    EXPECT_TRUE(std::isfinite(v) && v > 0) << key << " = " << v << " in\n" << json;
  }
}

TEST(Bench, RefusesAJsonPathItCannotWriteBeforeMeasuring) {
  const auto dir = temp_dir("bench_json");
  const std::string blocker = (dir / "plain_file").string();
  { std::ofstream(blocker) << "x"; }
  for (const std::string& json : {dir.string() + "/", blocker + "/bench.json"}) {
    const CommandRun r = run_wingbeat("bench " + source_path("scenes/fig5_1_natural.toml") +
                                      " --flock " + source_path("scenes/flock.toml") +
                                      " --flock-sizes 1 --no-rss --quiet --json " + json);
    EXPECT_EQ(r.exit_code, 2) << json << ": " << r.output;
    EXPECT_NE(r.output.find("--json"), std::string::npos) << r.output;
    // Refused before any measuring: no table was printed.
    EXPECT_EQ(r.output.find("render efficiency"), std::string::npos) << r.output;
  }
  size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u) << "only the planted file is there";
}
