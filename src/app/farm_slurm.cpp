#include "app/farm_slurm.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <thread>

#include "app/cli_error.h"
#include "app/farm_script.h"

namespace wingbeat::app {
namespace {

struct Output {
  int status = -1;
  std::string text;  // stdout and stderr
};

Output run(const std::string& command) {
  Output out;
  std::FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.text.append(buf, n);
  out.status = ::pclose(p);
  return out;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// "123" and "123_4" (a task of array 123) belong to job 123.
bool belongs_to(const std::string& id, const std::vector<std::string>& jobs) {
  for (const std::string& j : jobs)
    if (id == j || id.rfind(j + "_", 0) == 0) return true;
  return false;
}

}  // namespace

std::optional<std::string> find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return std::nullopt;
}

std::string sbatch(const std::string& script, const std::optional<std::string>& after_ok) {
  std::string command = "sbatch --parsable";
  if (after_ok) command += " --dependency=afterok:" + *after_ok;
  const Output out = run(command + " " + shell_quote(script));
  const std::string text = trimmed(out.text);
  // --parsable: "id" or "id;cluster".
  const std::string id = text.substr(0, text.find(';'));
  const bool number = !id.empty() && id.find_first_not_of("0123456789") == std::string::npos;
  if (out.status != 0 || !number) throw RunError("sbatch " + script + " failed: " + text);
  return id;
}

std::vector<std::string> wait_for_jobs(const std::vector<std::string>& jobs) {
  std::vector<std::string> cancelled;
  int failures = 0, shown = -1;
  for (;;) {
    // Every job of this user; a finished job leaves the list (and asking
    // for it by id after that is an error, so ids are not passed).
    const Output out = run("squeue -h -r -o '%i %T %r'");
    if (out.status != 0) {
      // A busy controller can time out once; a minute of failures is real.
      if (++failures >= 30) throw RunError("squeue failed: " + trimmed(out.text));
      std::this_thread::sleep_for(std::chrono::seconds(2));
      continue;
    }
    failures = 0;
    int left = 0;
    std::istringstream lines(out.text);
    for (std::string line; std::getline(lines, line);) {
      std::istringstream words(line);
      std::string id, state, reason;
      words >> id >> state >> reason;
      if (!belongs_to(id, jobs)) continue;
      ++left;
      if (state == "PENDING" && reason == "DependencyNeverSatisfied") {
        run("scancel " + shell_quote(id));
        cancelled.push_back(id);
      }
    }
    if (left == 0) return cancelled;
    // A line when the count changes: a wrangler sees the farm move.
    if (left != shown)
      std::fprintf(stderr, "wingbeat: farm: %d job%s queued or running\n", left,
                   left == 1 ? "" : "s");
    shown = left;
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
}

}  // namespace wingbeat::app
