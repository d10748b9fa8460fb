// The pieces of `wingbeat farm` that are plain text: how a clip's frames are
// shared out among array tasks, and the sbatch scripts that render them and
// check the result (docs/farm.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace wingbeat::app {

// The frames of each of `tasks` shares. Interleaved (the default): share i
// gets frames[i], frames[i + tasks], ..., so the first tasks to finish
// already cover the whole clip; contiguous: blocks of ceil(n / tasks).
// Shares are never empty: tasks is at most frames.size().
std::vector<std::vector<int>> share_frames(const std::vector<int>& frames, int tasks,
                                           bool contiguous);

// A word for a POSIX shell: single-quoted unless it is plainly safe.
std::string shell_quote(const std::string& word);

// What the job array is asked for, from the farm command's flags as given.
struct JobRequest {
  bool contiguous = false;  // blocks of frames per task, not interleaved
  std::optional<int> max_running;
  std::optional<std::string> partition, time, mem;
  int cpus_per_task = 1;
};

struct FarmScript {
  std::string clip;                       // job names and log names
  std::string wingbeat;                   // absolute path of the binary every node runs
  std::string scene;                      // absolute
  std::string pattern;                    // absolute, with its '#' run
  std::string folder;                     // where scripts, logs and the check's JSON go
  std::vector<std::string> render_flags;  // passed through: --spp 4 --isa avx2 ...
  std::vector<std::string> shares;        // one --frames spec per task
  std::string all_frames;                 // the spec of every frame (the check's)
  JobRequest job;
  std::optional<std::string> preview;  // absolute
};

// `<clip>.sbatch`: the job array. Task i renders shares[i-1] with --resume,
// its threads from SLURM_CPUS_PER_TASK.
std::string array_script(const FarmScript& farm);
// `<clip>.check.sbatch`: run with --dependency=afterok on the array; checks
// every frame (JSON next to the logs) and writes the preview when asked.
std::string check_script(const FarmScript& farm);

}  // namespace wingbeat::app
