#include "app/bench_probes.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>
#include <thread>

#include "app/bench_clock.h"
#include "app/cli_error.h"
#include "motion/flight.h"
#include "motion/pose_batch.h"
#include "motion/pose_rate.h"
#include "render/renderer.h"

namespace wingbeat::app {

std::optional<std::vector<int>> parse_bird_counts(const std::string& text) {
  std::vector<int> counts;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    int n = 0;
    const auto r = std::from_chars(p, end, n);
    if (r.ec != std::errc() || n < 1 || (r.ptr != end && *r.ptr != ',')) return std::nullopt;
    counts.push_back(n);
    p = r.ptr + (r.ptr != end);
  }
  return counts;
}

namespace {

// The first n birds of a flock scene: a [flock] of n (the expansion adds and
// removes birds at the end without changing the others).
scene::SceneDesc first_birds(const scene::SceneDesc& sc, int n) {
  scene::SceneDesc out = sc;
  const size_t keep = std::min<size_t>(static_cast<size_t>(n), sc.birds.size());
  out.birds.resize(keep);
  out.bird_names.resize(std::min(keep, out.bird_names.size()));
  out.bird_pos.resize(std::min(keep, out.bird_pos.size()));
  if (out.camera.follow_bird >= static_cast<int>(keep)) out.camera.follow_bird = 0;
  return out;
}

}  // namespace

double load_average() {
  double load[1] = {0};
  return getloadavg(load, 1) == 1 ? load[0] : 0.0;
}

BenchMachine describe_machine() {
  BenchMachine m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);)
    if (line.rfind("model name", 0) == 0) {
      m.cpu = line.substr(line.find(':') + 2);
      break;
    }
  if (m.cpu.empty()) m.cpu = "unknown CPU";
  m.cores = static_cast<int>(std::thread::hardware_concurrency());
#if defined(__clang__)
  m.compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  m.compiler = std::string("g++ ") + __VERSION__;
#endif
  m.load_before = load_average();
  return m;
}

std::vector<std::pair<int, double>> flock_update_seconds(const scene::SceneDesc& flock,
                                                         const std::vector<int>& sizes) {
  constexpr int kMaxFrames = 9;
  constexpr double kEnough = 2.0;  // seconds per size; slow updates are timed on fewer frames
  std::vector<std::pair<int, double>> out;
  for (int n : sizes) {
    render::Renderer renderer(first_birds(flock, n));
    const int middle = (flock.clip.frame_count + 1) / 2;
    std::vector<double> times;
    const auto start = Clock::now();
    for (int k = 0; k < kMaxFrames && (times.size() < 3 || seconds_since(start) < kEnough); ++k) {
      const int frame = std::clamp(middle - kMaxFrames / 2 + k, 1, flock.clip.frame_count);
      const auto t0 = Clock::now();
      renderer.update(frame);
      times.push_back(seconds_since(t0));
    }
    std::sort(times.begin(), times.end());
    out.emplace_back(n, times[times.size() / 2]);
  }
  return out;
}

double motion_poses_per_second(const scene::SceneDesc& flock, int birds, double min_seconds,
                               bool batched) {
  std::vector<motion::Flight> flights;
  for (int b = 0; b < std::min<int>(birds, static_cast<int>(flock.birds.size())); ++b)
    flights.push_back(motion::plan(flock.birds[b], flock.clip));
  if (flights.empty()) return 0;
  std::vector<double> times;
  for (int frame = 1; frame <= flock.clip.frame_count; ++frame)
    times.push_back(flock.clip.time_of_frame(frame));
  // Batched: every bird at the frame's time in one call of a PoseBatch built
  // once for the flock, outside the timing (it copies each flight's
  // constants once; a set of flights posed frame after frame keeps one).
  const motion::PoseBatch batch(flights);
  std::vector<motion::Pose> poses(batched ? flights.size() : 0);
  const auto pose_frame = [&](double time) {
    double sum = 0;
    if (batched) {
      batch.pose_all(time, poses);
      for (const motion::Pose& p : poses) sum += p.tip_left.x;
    } else {
      for (const motion::Flight& f : flights) sum += motion::pose(f, time).tip_left.x;
    }
    return sum;
  };
  return motion::bird_frames_per_cpu_second(times, double(flights.size()), min_seconds, pose_frame);
}

namespace {

// A process's peak resident set so far, /proc/PID/status's VmHWM in KiB (0
// once it has exited).
long vm_hwm_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  return 0;
}

}  // namespace

// The child's own peak, read from /proc while it runs, not wait4's
// ru_maxrss: a forked child starts with its parent's pages and exec keeps
// that high-water mark, so a bench holding the planned 100 000-bird flock
// read 1366 MB for a render that peaks at 383 MB. A close-on-exec pipe says
// when the exec has happened; from then on VmHWM is the render's alone,
// polled every millisecond (a render's last millisecond frees, it does not
// grow). A child too quick to be polled falls back to ru_maxrss.
double child_peak_rss_mb(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string self = "/proc/self/exe";
  argv.push_back(self.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  int exec_pipe[2];
  if (pipe2(exec_pipe, O_CLOEXEC) != 0)
    throw RunError(std::string("peak RSS: cannot make a pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) throw RunError(std::string("peak RSS: cannot fork: ") + std::strerror(errno));
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(exec_pipe[1]);
  char byte = 0;
  while (read(exec_pipe[0], &byte, 1) < 0 && errno == EINTR) {
  }
  close(exec_pipe[0]);
  int status = 0;
  struct rusage usage {};
  pid_t waited;
  long peak_kib = 0;
  for (;;) {
    peak_kib = std::max(peak_kib, vm_hwm_kib(pid));
    waited = wait4(pid, &status, WNOHANG, &usage);
    if (waited == pid || (waited < 0 && errno != EINTR)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (waited < 0) throw RunError(std::string("peak RSS: wait4 failed: ") + std::strerror(errno));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string command = "wingbeat";
    for (const std::string& a : args) command += " " + a;
    throw RunError("peak RSS: '" + command + "' failed (" +
                   (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                      : "signal " + std::to_string(WTERMSIG(status))) +
                   ")");
  }
  return static_cast<double>(peak_kib > 0 ? peak_kib : usage.ru_maxrss) / 1024.0;  // KiB
}

}  // namespace wingbeat::app
