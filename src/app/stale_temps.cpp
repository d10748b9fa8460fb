#include "app/stale_temps.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <map>

#include "frames/atomic_file.h"

namespace wingbeat::app {
namespace fs = std::filesystem;

namespace {

bool all_digits(const std::string& s) {
  if (s.empty() || s.size() > 18) return false;
  for (const char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

bool process_is_running(long pid) {
  if (pid == static_cast<long>(::getpid()))
    return false;  // ours from an earlier life: we wrote nothing yet
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

bool is_host_tag(const std::string& s) {
  if (s.empty() || s.size() > 255) return false;
  for (const char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
          c == '-'))
      return false;
  return true;
}

}  // namespace

std::optional<TempOwner> temp_owner(const std::string& frame_path, const std::string& file_name) {
  // temp_path_for puts the pid (and "-attempt", then "@host") between a fixed
  // prefix and the frame's extension; pid 0 on host "h" shows where.
  const std::string ext = fs::path(frame_path).extension().string();
  const std::string with_zero =
      fs::path(image::temp_path_for(frame_path, 0, 0, "h")).filename().string();
  const std::string prefix = with_zero.substr(0, with_zero.size() - ext.size() - 3);
  if (file_name.size() <= prefix.size() + ext.size() ||
      file_name.compare(0, prefix.size(), prefix) != 0 ||
      file_name.compare(file_name.size() - ext.size(), ext.size(), ext) != 0)
    return std::nullopt;
  std::string middle =
      file_name.substr(prefix.size(), file_name.size() - prefix.size() - ext.size());
  TempOwner owner;
  if (const auto at = middle.find('@'); at != std::string::npos) {
    owner.host = middle.substr(at + 1);
    if (!is_host_tag(owner.host)) return std::nullopt;
    middle.erase(at);
  }
  const auto dash = middle.find('-');
  const std::string pid = middle.substr(0, dash);
  if (!all_digits(pid)) return std::nullopt;
  if (dash != std::string::npos && !all_digits(middle.substr(dash + 1))) return std::nullopt;
  owner.pid = std::stol(pid);
  return owner;
}

std::vector<std::string> remove_stale_temps(const std::vector<std::string>& frame_paths) {
  // One listing per folder, however many frames live in it.
  std::map<fs::path, std::vector<const std::string*>> by_folder;
  for (const std::string& p : frame_paths) {
    const fs::path folder = fs::path(p).parent_path();
    by_folder[folder.empty() ? fs::path(".") : folder].push_back(&p);
  }
  std::vector<std::string> removed;
  for (const auto& [folder, frames] : by_folder) {
    std::error_code ec;
    fs::directory_iterator it(folder, ec), end;
    if (ec) continue;  // not there yet: nothing to clean
    // Names start with "." + the frame's stem; index frames by that to keep
    // this linear in the folder's size.
    std::multimap<std::string, const std::string*> by_stem;
    for (const std::string* p : frames) by_stem.emplace("." + fs::path(*p).stem().string(), p);
    for (; it != end; it.increment(ec)) {
      if (ec) break;
      const std::string name = it->path().filename().string();
      const auto tmp = name.rfind(".tmp");
      if (name.empty() || name[0] != '.' || tmp == std::string::npos) continue;
      const auto [first, last] = by_stem.equal_range(name.substr(0, tmp));
      for (auto m = first; m != last; ++m) {
        const auto owner = temp_owner(*m->second, name);
        if (!owner) continue;
        const bool ours = owner->host.empty() || owner->host == image::host_tag();
        if (!ours || process_is_running(owner->pid)) continue;
        std::error_code rm;
        if (fs::remove(it->path(), rm)) removed.push_back(it->path().string());
        break;
      }
    }
  }
  return removed;
}

}  // namespace wingbeat::app
