#include "app/bench_command.h"

#include <tbb/task_arena.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "app/bench_clock.h"
#include "app/bench_perf.h"
#include "app/bench_probes.h"
#include "app/bench_result.h"
#include "app/cli_error.h"
#include "app/scene_options.h"
#include "app/subcommand.h"
#include "frames/atomic_file.h"
#include "frames/frame_pattern.h"
#include "frames/frame_writer.h"
#include "motion/pose_batch.h"
#include "render/bench_rays.h"
#include "render/raw_trace.h"
#include "render/renderer.h"
#include "util/limits.h"

namespace wingbeat::app {
namespace {

struct BenchArgs {
  std::string scene = "scenes/fig5_2_natural.toml";
  std::optional<int> frame;
  QualityFlags quality;
  std::string flock = "scenes/flock_1000.toml";
  std::string flock_sizes = "1,100,1000";
  std::string scale_flock = "scenes/murmuration.toml", scale_sizes = "1,100,1000,10000,100000";
  std::optional<std::string> json;
  bool no_rss = false;
  std::string rss_resolution = "1920x1080";
  int repeat = 2;
  double method_seconds = 0.25;
  double motion_seconds = 0.5;
  int clip_frames = 12;
  bool quiet = false;
  bool cpu_time = false;  // thread CPU clock for the frame and Embree alone (--threads 1)
};

std::vector<int> parse_sizes(const std::string& text, int available) {
  const std::optional<std::vector<int>> sizes = parse_bird_counts(text);
  if (!sizes)
    throw UsageError("--flock-sizes: expected bird counts such as 1,100,1000, got '" + text + "'");
  for (int n : *sizes)
    if (n > available)
      throw UsageError("--flock-sizes: " + std::to_string(n) + " birds, but the flock scene has " +
                       std::to_string(available));
  if (sizes->empty()) throw UsageError("--flock-sizes: expected at least one bird count");
  return *sizes;
}

// A private folder for files the bench writes and removes again.
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir() {
    std::string t = (std::filesystem::temp_directory_path() / "wingbeat-bench-XXXXXX").string();
    if (!mkdtemp(t.data())) throw RunError("cannot make a scratch folder in " + t);
    path = t;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

class Stage {
 public:
  explicit Stage(bool quiet) : quiet_(quiet) {}
  void operator()(const char* what) const {
    if (!quiet_) std::fprintf(stderr, "wingbeat bench: %s\n", what);
  }

 private:
  bool quiet_;
};

struct FrameRun {
  double seconds = 1e300, update = 0, integrate = 0, rays = 0;
  image::FrameImage image;
};

// The best of `repeat` renders of one frame: the least loaded one. With
// `cpu`, the whole render_frame call on this thread's CPU clock.
void render_best(render::Renderer& renderer, int frame, FrameRun& best, bool cpu = false) {
  render::FrameTiming t;
  const double start = render::bench_clock(true);
  image::FrameImage img = renderer.render_frame(frame, t);
  const double seconds =
      cpu ? render::bench_clock(true) - start : t.update_seconds + t.integrate.seconds;
  if (seconds < best.seconds) {
    best.seconds = seconds;
    best.update = t.update_seconds;
    best.integrate = t.integrate.seconds;
    best.rays = t.integrate.rays;
    best.image = std::move(img);
  }
}

double time_write(const scene::SceneDesc& sc, const image::FrameImage& img, const ScratchDir& dir) {
  const std::string ext = std::filesystem::path(sc.output.pattern).extension().string();
  const std::string path =
      (dir.path / ("frame" + (ext.empty() ? std::string(".png") : ext))).string();
  image::WriteOptions options;
  options.alpha = sc.output.alpha;
  const auto start = Clock::now();
  image::write_frame(path, img, {}, options);
  return seconds_since(start);
}

// What the bench measures, checked before anything runs (as pbrt's Create
// comes before Render): both scenes loaded, the frame, the sizes and the
// paths valid. Bad input is said at once, not after a minute of measuring.
struct BenchPlan {
  scene::SceneDesc scene, flock;
  int frame = 1;
  std::vector<int> sizes;
  scene::SceneDesc scale_scene;
  std::optional<FlockScale> scale;  // the large flock, planned (app/bench_flock.h)
};

BenchPlan check_bench(const BenchArgs& args) {
  BenchPlan p;
  scene::SceneDesc& sc = p.scene;
  sc = load_scene_or_throw(args.scene);
  args.quality.apply(sc);
  p.frame = args.frame.value_or((sc.clip.frame_count + 1) / 2);
  if (p.frame < 1 || p.frame > sc.clip.frame_count)
    throw UsageError("--frame: " + std::to_string(p.frame) + " is outside the clip (1-" +
                     std::to_string(sc.clip.frame_count) + ")");
  scene::SceneDesc& flock = p.flock;
  flock = load_scene_or_throw(args.flock);
  // The flock keeps its own resolution and samples; threads and ISA follow
  // the command line, as for the scene.
  QualityFlags machine_flags;
  machine_flags.threads = args.quality.threads;
  machine_flags.isa = args.quality.isa;
  machine_flags.apply(flock);
  p.sizes = parse_sizes(args.flock_sizes, static_cast<int>(flock.birds.size()));
  if (args.repeat < 1 || args.repeat > 100) throw UsageError("--repeat: expected 1-100");
  if (args.cpu_time && sc.render.threads != 1)
    throw UsageError("--cpu-time: needs --threads 1 (a thread's CPU clock sees only its own work)");
  const auto rss_size = parse_resolution(args.rss_resolution);
  if (!rss_size || rss_size->first < 1 || rss_size->second < 1 ||
      rss_size->first > util::kMaxImageSide || rss_size->second > util::kMaxImageSide)
    throw UsageError("--rss-resolution: expected WxH such as 1920x1080, got '" +
                     args.rss_resolution + "'");

  // A JSON path that cannot be written is bad input: said now, not after
  // a minute of measuring.
  if (args.json) {
    const std::filesystem::path parent = std::filesystem::absolute(*args.json).parent_path();
    std::error_code ec;
    if (std::filesystem::is_directory(*args.json, ec) ||
        std::filesystem::path(*args.json).filename().empty())
      throw UsageError("--json: " + *args.json + " is a folder, not a file name");
    if (std::filesystem::exists(parent, ec) && !std::filesystem::is_directory(parent, ec))
      throw UsageError("--json: " + parent.string() + " is not a folder");
  }
  if (!args.scale_flock.empty())
    p.scale = load_flock_scale(args.scale_flock, args.scale_sizes, machine_flags, p.scale_scene);

  return p;
}

// The frame: Embree alone on its rays, the renderer on all threads and on
// one, and writing the image.
void measure_frame(const BenchArgs& args, const BenchPlan& p, const Stage& stage,
                   const ScratchDir& scratch, BenchResult& r) {
  const scene::SceneDesc& sc = p.scene;
  const int frame = p.frame;
  r.scene = args.scene;
  r.frame = frame;
  r.width = sc.render.width;
  r.height = sc.render.height;
  r.spp = sc.render.spp;
  r.cpu_time = args.cpu_time;
  r.threads = sc.render.threads > 0 ? sc.render.threads : tbb::this_task_arena::max_concurrency();
  r.flock_scene = args.flock;

  render::Renderer renderer(sc);
  scene::SceneDesc single = sc;
  single.render.threads = 1;
  render::Renderer one_thread(single);
  r.machine.embree = renderer.embree_version();
  r.machine.isa = renderer.isa();

  stage("Embree alone on the frame's rays");
  render::LimitOptions limit_options;
  limit_options.threads = sc.render.threads;
  limit_options.seconds_per_method = args.method_seconds;
  limit_options.cpu_time = args.cpu_time;
  r.limit = render::measure_embree_limit(renderer, frame, limit_options);

  FrameRun all, one;
  for (int k = 0; k < args.repeat; ++k) {
    stage(("the renderer on the same frame, all threads and one (" + std::to_string(k + 1) +
           " of " + std::to_string(args.repeat) + ")")
              .c_str());
    render_best(renderer, frame, all, args.cpu_time);
    if (r.threads > 1) render_best(one_thread, frame, one);
  }
  r.render_rays = all.rays;
  r.frame_seconds = all.seconds;
  r.update_seconds = all.update;
  r.integrate_seconds = all.integrate;
  r.frame_seconds_1 = r.threads > 1 ? one.seconds : all.seconds;
  r.write_seconds = time_write(sc, all.image, scratch);
  all.image = {};
}

// Issue 15: the efficiency on AVX2 beside the machine's own ISA, and a clip
// written to disk while it renders.
void measure_isa_and_clip(const BenchArgs& args, const BenchPlan& p, const Stage& stage,
                          const ScratchDir& scratch, BenchResult& r) {
  constexpr const char* kIsa = "avx2";
  if (r.machine.isa.rfind(kIsa, 0) == 0) {  // the frame above ran on AVX2 already
    r.limit_avx2_mrays = r.limit.mrays;
    r.render_avx2_mrays = r.render_mrays();
  } else {
    stage("Embree alone and the renderer again, Embree pinned to AVX2");
    if (const auto e = measure_isa_efficiency(p.scene, p.frame, kIsa, args.repeat,
                                              args.method_seconds, args.cpu_time)) {
      r.limit_avx2_mrays = e->limit_mrays;
      r.render_avx2_mrays = e->render_mrays;
    }
  }
  stage(("a clip of " + std::to_string(args.clip_frames) + " frames written to disk").c_str());
  const ClipRun clip = measure_clip(p.scene, p.frame, args.clip_frames, scratch.path);
  r.clip_frames = clip.frames;
  r.clip_wall_seconds = clip.wall_seconds;
  r.clip_render_seconds = clip.render_seconds;
}

// The peak memory of a child process rendering the flock.
void measure_rss(const BenchArgs& args, const BenchPlan& p, const Stage& stage,
                 const ScratchDir& scratch, BenchResult& r) {
  std::vector<std::string> child = {"render",
                                    args.flock,
                                    "--frames",
                                    "1",
                                    "--resolution",
                                    args.rss_resolution,
                                    "--spp",
                                    "1",
                                    "--quiet",
                                    "--out",
                                    (scratch.path / "rss.####.png").string()};
  if (args.quality.threads)
    child.insert(child.end(), {"--threads", std::to_string(*args.quality.threads)});
  if (args.quality.isa) child.insert(child.end(), {"--isa", *args.quality.isa});
  r.rss_command = "wingbeat";
  for (const std::string& a : child) r.rss_command += " " + a;
  stage(("peak memory of a child rendering the flock at " + args.rss_resolution).c_str());
  r.peak_rss_mb = child_peak_rss_mb(child);
  r.rss_birds = static_cast<int>(p.flock.birds.size());
  r.rss_resolution = args.rss_resolution;
}

void write_json(const BenchArgs& args, const BenchResult& r) {
  const std::string text = bench_json(r);
  try {
    image::write_file_atomically(
        *args.json, std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
  } catch (const std::exception& e) {
    throw RunError(std::string("--json: ") + e.what());
  }
}

int run_bench(const BenchArgs& args) {
  const Stage stage(args.quiet);
  BenchResult r;
  r.machine = describe_machine();
  const BenchPlan p = check_bench(args);
  const ScratchDir scratch;
  measure_frame(args, p, stage, scratch, r);
  measure_isa_and_clip(args, p, stage, scratch, r);
  stage("flock updates");
  r.flock_update_seconds = flock_update_seconds(p.flock, p.sizes);
  stage("motion alone, one core");
  const int birds = *std::max_element(p.sizes.begin(), p.sizes.end());
  r.motion_poses_per_second = motion_poses_per_second(p.flock, birds, args.motion_seconds, true);
  r.motion_scalar_poses_per_second =
      motion_poses_per_second(p.flock, birds, args.motion_seconds, false);
  r.motion_simd = motion::pose_batch_target();
  if (p.scale) {
    stage("large flock: setup and updates");
    r.flock_scale = p.scale;
    measure_flock_scale(p.scale_scene, *r.flock_scale);
  }
  if (!args.no_rss) measure_rss(args, p, stage, scratch, r);
  r.machine.load_after = load_average();
  print_bench_table(r, stdout);
  if (args.json) write_json(args, r);
  return kOk;
}

}  // namespace

std::function<int()> add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "measure the renderer against Embree's own limit, flock updates, motion and memory");
  cmd->add_option("scene", args->scene,
                  "scene whose frame is measured (default: the README's clip)")
      ->capture_default_str();
  cmd->add_option("--frame", args->frame, "the frame to measure (default: the middle of the clip)");
  args->quality.add_to(*cmd);
  cmd->add_option("--flock", args->flock, "flock scene for the update, motion and memory measures")
      ->capture_default_str();
  cmd->add_option("--flock-sizes", args->flock_sizes, "bird counts whose per-frame update is timed")
      ->capture_default_str();
  cmd->add_option("--scale-flock", args->scale_flock,
                  "large flock: planning, setup, updates ('' skips)")
      ->capture_default_str();
  cmd->add_option("--scale-sizes", args->scale_sizes, "bird counts of the large flock's update")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "also write the results as one JSON object to FILE");
  cmd->add_flag("--no-rss", args->no_rss, "skip the peak-memory child render of the flock");
  cmd->add_option("--rss-resolution", args->rss_resolution,
                  "the size at which the child renders the flock for its peak memory")
      ->capture_default_str();
  cmd->add_option("--repeat", args->repeat, "renders of the frame; the fastest counts")
      ->capture_default_str();
  cmd->add_option("--method-seconds", args->method_seconds,
                  "least time spent on each way of calling Embree; the fastest pass counts")
      ->capture_default_str();
  cmd->add_option("--motion-seconds", args->motion_seconds, "least time spent posing birds")
      ->capture_default_str();
  cmd->add_option("--clip-frames", args->clip_frames,
                  "frames of the clip written to disk for clip_frame_ratio")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->add_flag("--cpu-time", args->cpu_time,
                "time the frame and Embree alone by this thread's CPU clock, not the wall "
                "(with --threads 1; for a machine shared with other jobs)");
  return run_if_given(cmd, args, run_bench);
}

}  // namespace wingbeat::app
