#include "app/farm_script.h"

#include <algorithm>
#include <string_view>

namespace wingbeat::app {
namespace {

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += " " + shell_quote(w);
  return out;
}

// The #SBATCH lines both scripts share.
std::string common_header(const FarmScript& f, const std::string& job, const std::string& log) {
  std::string s = "#!/bin/bash\n";
  s += "#SBATCH --job-name=" + shell_quote(job) + "\n";
  s += "#SBATCH --output=" + shell_quote(log) + "\n";
  if (f.job.partition) s += "#SBATCH --partition=" + shell_quote(*f.job.partition) + "\n";
  if (f.job.time) s += "#SBATCH --time=" + shell_quote(*f.job.time) + "\n";
  if (f.job.mem) s += "#SBATCH --mem=" + shell_quote(*f.job.mem) + "\n";
  return s;
}

}  // namespace

std::vector<std::vector<int>> share_frames(const std::vector<int>& frames, int tasks,
                                           bool contiguous) {
  const std::size_t n = frames.size();
  const std::size_t t = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(tasks, 1)));
  std::vector<std::vector<int>> shares(t);
  const std::size_t block = t > 0 ? (n + t - 1) / t : 0;
  for (std::size_t i = 0; i < n; ++i) shares[contiguous ? i / block : i % t].push_back(frames[i]);
  // Blocks of ceil(n / t) can use fewer than t tasks (10 frames, 4 tasks:
  // 3+3+3+1, but 9 frames, 4 tasks: 3+3+3): drop the empty ones.
  while (!shares.empty() && shares.back().empty()) shares.pop_back();
  return shares;
}

std::string shell_quote(const std::string& word) {
  bool plain = !word.empty();
  for (const char c : word) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    std::string_view("/._-+=:,%@").find(c) != std::string_view::npos;
    plain = plain && ok;
  }
  if (plain) return word;
  std::string out = "'";
  for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string array_script(const FarmScript& f) {
  const std::size_t n = f.shares.size();
  std::string s = common_header(f, "wingbeat-" + f.clip, f.folder + "/" + f.clip + ".%A_%a.log");
  s += "#SBATCH --array=1-" + std::to_string(n) +
       (f.job.max_running ? "%" + std::to_string(*f.job.max_running) : "") + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(f.job.cpus_per_task) + "\n";
  s += "#\n# Written by `wingbeat farm`: frames " + f.all_frames + " of " + f.scene + " in " +
       std::to_string(n) + (f.job.contiguous ? " contiguous" : " interleaved") + " shares.\n";
  s += "# Submit with the check after it:\n";
  s += "#   id=$(sbatch --parsable " + shell_quote(f.folder + "/" + f.clip + ".sbatch") +
       ") && sbatch --dependency=afterok:$id " +
       shell_quote(f.folder + "/" + f.clip + ".check.sbatch") + "\n";
  s += "# A task that dies is simply run again: --resume keeps the frames it finished.\n";
  s += "set -euo pipefail\n";
  s += "case \"${SLURM_ARRAY_TASK_ID:?run this script with sbatch}\" in\n";
  for (std::size_t i = 0; i < n; ++i)
    s += "  " + std::to_string(i + 1) + ") frames=" + f.shares[i] + " ;;\n";
  s += "  *) echo \"no share for array task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\nesac\n";
  s += "exec " + shell_quote(f.wingbeat) + " render " + shell_quote(f.scene) + " --out " +
       shell_quote(f.pattern) + " --frames \"$frames\" --resume --threads " +
       "\"${SLURM_CPUS_PER_TASK:-1}\"" + joined(f.render_flags) + "\n";
  return s;
}

std::string check_script(const FarmScript& f) {
  std::string s =
      common_header(f, "wingbeat-" + f.clip + "-check", f.folder + "/" + f.clip + ".check.%j.log");
  s += "#SBATCH --cpus-per-task=1\n";
  s += "#\n# Written by `wingbeat farm`: runs after every task of " + f.clip +
       ".sbatch ended well (--dependency=afterok) and says whether every frame is whole.\n";
  s += "set -euo pipefail\n";
  s += shell_quote(f.wingbeat) + " check " + shell_quote(f.pattern) + " --scene " +
       shell_quote(f.scene) + " --frames " + f.all_frames + joined(f.render_flags) + " --json " +
       shell_quote(f.folder + "/" + f.clip + ".check.json") + "\n";
  if (f.preview)
    s += shell_quote(f.wingbeat) + " render " + shell_quote(f.scene) + " --out " +
         shell_quote(f.pattern) + " --frames " + f.all_frames + " --resume --quiet --threads 1" +
         joined(f.render_flags) + " --preview " + shell_quote(*f.preview) + "\n";
  return s;
}

}  // namespace wingbeat::app
