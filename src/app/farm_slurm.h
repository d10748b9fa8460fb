// Talking to Slurm for `wingbeat farm --submit [--wait]`: through its own
// commands (sbatch, squeue, scancel), as a user would.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace wingbeat::app {

// The full path of `program` on PATH, nullopt when it is not there.
std::optional<std::string> find_on_path(const std::string& program);

// `sbatch --parsable [--dependency=afterok:ID] SCRIPT`: the job id, or a
// RunError with what sbatch said.
std::string sbatch(const std::string& script, const std::optional<std::string>& after_ok = {});

// Polls squeue until none of `jobs` (array tasks included) is queued or
// running. A job left pending because its dependency can never be met (an
// array task failed or was cancelled) is cancelled, and its id returned.
std::vector<std::string> wait_for_jobs(const std::vector<std::string>& jobs);

}  // namespace wingbeat::app
