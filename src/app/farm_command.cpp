#include "app/farm_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/check_command.h"
#include "app/cli_error.h"
#include "app/colour_flags.h"
#include "app/farm_script.h"
#include "app/farm_slurm.h"
#include "app/preflight.h"
#include "app/scene_options.h"
#include "app/subcommand.h"
#include "frames/atomic_file.h"
#include "frames/frame_pattern.h"
#include "frames/frame_spec_format.h"
#include "frames/preview.h"
#include "frames/write_error.h"
#include "render/cpu_isa.h"

namespace wingbeat::app {
namespace {
namespace fs = std::filesystem;

struct FarmArgs {
  std::string scene;
  std::string out;
  std::optional<int> tasks, chunk;
  std::optional<std::string> frames, preview;
  QualityFlags quality;
  JobRequest job;
  bool submit = false, wait = false, print_chunks = false;
};

std::string absolute(const std::string& path) {
  return fs::absolute(path).lexically_normal().string();
}

// The flags before any work: exit 2 with nothing written when one is wrong.
void check_flags(const FarmArgs& a) {
  if (a.wait && !a.submit) throw UsageError("--wait: only with --submit");
  if (a.quality.threads)
    throw UsageError("--threads: a farm task uses the CPUs Slurm gives it; use --cpus-per-task");
  if (a.tasks && (*a.tasks < 1 || *a.tasks > 100000))
    throw UsageError("--tasks: expected 1-100000, got " + std::to_string(*a.tasks));
  if (a.chunk && *a.chunk < 1)
    throw UsageError("--chunk: expected at least 1 frame, got " + std::to_string(*a.chunk));
  if (a.job.max_running && *a.job.max_running < 1)
    throw UsageError("--max-running: expected at least 1, got " +
                     std::to_string(*a.job.max_running));
  if (a.job.cpus_per_task < 1 || a.job.cpus_per_task > 1024)
    throw UsageError("--cpus-per-task: expected 1-1024, got " +
                     std::to_string(a.job.cpus_per_task));
  if (!image::output_format(a.out))
    throw UsageError("--out: unknown image format '" + a.out + "' (use .exr, .png, .tif or .jpg)");
  if (a.submit && !find_on_path("sbatch"))
    throw UsageError(
        "--submit: sbatch is not on PATH (is this a Slurm login node?); without "
        "--submit the script is written for you to send");
  if (a.wait && !find_on_path("squeue")) throw UsageError("--wait: squeue is not on PATH");
  if (a.preview) {
    try {
      image::Preview::check(*a.preview);
    } catch (const image::PreviewError& e) {
      throw UsageError(e.what());
    }
  }
}

FarmScript plan_farm(const FarmArgs& a, scene::SceneDesc& sc, const std::vector<int>& frames) {
  const int tasks =
      a.tasks
          ? *a.tasks
          : static_cast<int>((frames.size() + std::size_t(*a.chunk) - 1) / std::size_t(*a.chunk));
  FarmScript f;
  for (const auto& share : share_frames(frames, tasks, a.job.contiguous))
    f.shares.push_back(image::format_frame_spec(share));
  f.clip = sc.name;
  f.wingbeat = fs::read_symlink("/proc/self/exe").string();
  f.scene = absolute(a.scene);
  f.pattern = absolute(image::with_frame_placeholder(a.out));
  f.folder = fs::path(f.pattern).parent_path().string();
  // Pinned: nodes of another CPU would otherwise pick another ISA, and other
  // ISAs can differ in a few pixels.
  if (sc.render.isa.empty()) sc.render.isa = render::cpu_isa();
  f.render_flags = {
      "--spp",        std::to_string(sc.render.spp),
      "--resolution", std::to_string(sc.render.width) + "x" + std::to_string(sc.render.height),
      "--seed",       std::to_string(sc.render.seed),
      "--isa",        sc.render.isa};
  f.all_frames = image::format_frame_spec(frames);
  f.job = a.job;
  if (a.preview) f.preview = absolute(*a.preview);
  return f;
}

void write_text(const std::string& path, const std::string& text) {
  try {
    image::write_file_atomically(
        path, {reinterpret_cast<const unsigned char*>(text.data()), text.size()});
  } catch (const image::WriteError& e) {
    throw RunError(e.what());
  }
}

// --submit: the array, then the check after it; --wait: to the end, then
// this machine's own check of every frame decides the exit code.
int submit(const FarmArgs& a, const FarmScript& f, const std::string& array_path,
           const std::string& check_path, const scene::SceneDesc& sc,
           const std::vector<int>& frames) {
  const std::string array_id = sbatch(array_path);
  const std::string check_id = sbatch(check_path, array_id);
  std::printf("%s\n", array_id.c_str());
  std::fflush(stdout);
  std::fprintf(stderr, "wingbeat: farm: submitted job %s (%zu tasks), check job %s after it\n",
               array_id.c_str(), f.shares.size(), check_id.c_str());
  if (!a.wait) return kOk;
  if (!wait_for_jobs({array_id, check_id}).empty())
    std::fprintf(stderr,
                 "wingbeat: farm: a task of job %s failed or was cancelled, so check job %s "
                 "could not run; checking here\n",
                 array_id.c_str(), check_id.c_str());
  // The tasks render with the scene's view ($OCIO as this machine has it).
  const int rc =
      check_sequence(sc, frames, f.pattern, ColourFlags{}.resolve(sc), false, std::nullopt);
  if (rc != kOk)
    std::fprintf(stderr,
                 "wingbeat: farm: not every frame is whole; submit again to render the "
                 "rest (finished frames are kept)\n");
  return rc;
}

int run_farm(const FarmArgs& a) {
  if (!a.tasks && !a.chunk) throw UsageError("farm: give --tasks N or --chunk K");
  check_flags(a);
  scene::SceneDesc sc = load_scene_or_throw(a.scene);
  a.quality.apply(sc);
  const std::vector<int> frames = frames_or_throw(sc, a.frames);
  const FarmScript f = plan_farm(a, sc, frames);
  if (a.print_chunks) {
    for (const std::string& share : f.shares) std::printf("%s\n", share.c_str());
    return kOk;
  }
  check_output_folder(image::expand_pattern(f.pattern, frames.front()));
  const std::string array_path = f.folder + "/" + f.clip + ".sbatch";
  const std::string check_path = f.folder + "/" + f.clip + ".check.sbatch";
  write_text(array_path, array_script(f));
  write_text(check_path, check_script(f));
  std::fprintf(stderr, "wingbeat: farm: wrote %s (%zu tasks, frames %s) and %s\n",
               array_path.c_str(), f.shares.size(), f.all_frames.c_str(), check_path.c_str());
  if (!a.submit) return kOk;
  return submit(a, f, array_path, check_path, sc, frames);
}

}  // namespace

std::function<int()> add_farm_command(CLI::App& app) {
  auto a = std::make_shared<FarmArgs>();
  CLI::App* cmd =
      add_scene_command(app, "farm", "render the clip on a Slurm cluster as a job array", a->scene);
  cmd->add_option("--out", a->out, "output pattern on a folder every node shares")->required();
  auto* tasks = cmd->add_option("--tasks", a->tasks, "array tasks to share the frames among");
  auto* chunk = cmd->add_option("--chunk", a->chunk, "frames per task (tasks = frames / K)");
  tasks->excludes(chunk);
  chunk->excludes(tasks);
  add_frames_option(*cmd, a->frames, "frames to render");
  a->quality.add_to(*cmd);
  cmd->add_flag("--contiguous", a->job.contiguous, "blocks of frames per task, not interleaved");
  cmd->add_option("--max-running", a->job.max_running, "at most M tasks at once (--array=1-N%M)");
  cmd->add_option("--partition", a->job.partition, "Slurm partition");
  cmd->add_option("--time", a->job.time, "Slurm time limit per task, e.g. 2:00:00");
  cmd->add_option("--mem", a->job.mem, "Slurm memory per task, e.g. 4G");
  cmd->add_option("--cpus-per-task", a->job.cpus_per_task, "CPUs (render threads) per task");
  cmd->add_option("--preview", a->preview, "the check job also writes this .gif or .mp4");
  cmd->add_flag("--submit", a->submit, "send the scripts to sbatch and print the job id");
  cmd->add_flag("--wait", a->wait, "with --submit: wait for every task, exit 0 when all is whole");
  cmd->add_flag("--print-chunks", a->print_chunks,
                "print each task's --frames spec, one a line, for other schedulers; write nothing");
  return run_if_given(cmd, a, run_farm);
}

}  // namespace wingbeat::app
