// What `wingbeat bench` measured, and how it is shown: the table on stdout
// and the JSON object of --json (docs/performance.md explains each number).
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/bench_flock.h"
#include "render/bench_rays.h"

namespace wingbeat::app {

struct BenchMachine {
  std::string cpu;                         // /proc/cpuinfo's model name
  int cores = 0;                           // hardware threads
  double load_before = 0, load_after = 0;  // 1-minute load average around the run
  std::string embree, isa, compiler;
};

struct BenchResult {
  BenchMachine machine;
  std::string scene;
  int frame = 0, width = 0, height = 0, spp = 0, threads = 0;  // threads actually used
  bool cpu_time = false;  // frame and Embree alone timed by the thread's CPU clock

  render::EmbreeLimit limit;
  double render_rays = 0;     // every ray of the frame
  double frame_seconds = 0;   // best frame: update + integrate, all threads
  double update_seconds = 0;  // the scene's own per-frame update
  double integrate_seconds = 0;
  double write_seconds = 0;    // the frame written in the scene's output format
  double frame_seconds_1 = 0;  // the same frame on one thread

  std::vector<std::pair<int, double>> flock_update_seconds;  // birds, seconds per frame
  std::string flock_scene;
  double motion_poses_per_second = 0;         // one core, motion::pose_batch
  double motion_scalar_poses_per_second = 0;  // one core, motion::pose
  std::string motion_simd;                    // pose_batch's SIMD target here
  std::optional<double> peak_rss_mb;          // the flock rendered by a child process
  std::string rss_command, rss_resolution;
  int rss_birds = 0;
  std::optional<FlockScale> flock_scale;  // --scale-flock

  // Issue 15 (app/bench_perf.h): the efficiency with Embree pinned to AVX2
  // (nullopt on a CPU without it), and the clip written while it renders.
  std::optional<double> limit_avx2_mrays, render_avx2_mrays;
  int clip_frames = 0;
  double clip_wall_seconds = 0, clip_render_seconds = 0;
  std::optional<double> efficiency_avx2() const {
    if (!limit_avx2_mrays || !render_avx2_mrays || *limit_avx2_mrays <= 0) return std::nullopt;
    return *render_avx2_mrays / *limit_avx2_mrays;
  }
  double clip_frame_ratio() const {
    return clip_render_seconds > 0 ? clip_wall_seconds / clip_render_seconds : 0;
  }

  double render_mrays() const { return frame_seconds > 0 ? render_rays / frame_seconds * 1e-6 : 0; }
  double efficiency() const { return limit.mrays > 0 ? render_mrays() / limit.mrays : 0; }
  double update_share() const { return frame_seconds > 0 ? update_seconds / frame_seconds : 0; }
  double thread_scaling() const { return frame_seconds > 0 ? frame_seconds_1 / frame_seconds : 0; }
};

void print_bench_table(const BenchResult& r, std::FILE* out);
std::string bench_json(const BenchResult& r);

}  // namespace wingbeat::app
