// How much memory this process may still take. MemAvailable alone is not the
// answer inside a container, whose cgroup limit /proc/meminfo does not show,
// nor under `ulimit -v` on a cluster node.
#include <sys/resource.h>

#include <charconv>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "app/cli_error.h"
#include "app/preflight.h"

namespace wingbeat::app {
namespace {

constexpr std::uint64_t kMiB = 1ull << 20;

std::optional<std::uint64_t> parse_u64(std::string_view text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.remove_suffix(1);
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return v;
}

std::optional<std::uint64_t> read_u64(const std::string& path) {
  std::ifstream in(path);
  std::string text;
  if (!std::getline(in, text)) return std::nullopt;
  return parse_u64(text);  // "max" (cgroup v2's "no limit") does not parse: no limit
}

// A "key value" line of a stat file such as memory.stat or /proc/meminfo.
std::optional<std::uint64_t> read_stat(const std::string& path, std::string_view key) {
  std::ifstream in(path);
  std::string name;
  std::uint64_t value = 0;
  std::string rest;
  while (in >> name >> value) {
    std::getline(in, rest);
    if (name == key) return value;
  }
  return std::nullopt;
}

void take_smaller(AvailableMemory& best, std::uint64_t bytes, std::string source) {
  if (bytes < best.bytes) best = {bytes, std::move(source)};
}

// One cgroup folder: its limit minus what it uses, page cache it could drop
// not counted as used.
void add_cgroup_limit(AvailableMemory& best, const std::string& dir, bool v2) {
  const auto limit = read_u64(dir + (v2 ? "/memory.max" : "/memory.limit_in_bytes"));
  // cgroup v1 writes "no limit" as a huge page-aligned number.
  if (!limit || *limit >= (1ull << 60)) return;
  const std::uint64_t used =
      read_u64(dir + (v2 ? "/memory.current" : "/memory.usage_in_bytes")).value_or(0);
  const std::uint64_t cache =
      read_stat(dir + "/memory.stat", v2 ? "inactive_file" : "total_inactive_file").value_or(0);
  const std::uint64_t in_use = used > cache ? used - cache : 0;
  take_smaller(best, *limit > in_use ? *limit - in_use : 0,
               "the cgroup limit in " + dir + (v2 ? "/memory.max" : "/memory.limit_in_bytes"));
}

// The process's cgroup and every parent up to the root: a limit can sit on any.
void add_cgroup_limits(AvailableMemory& best) {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    // "hierarchy-id:controllers:path"; v2 has id 0 and no controllers.
    const auto a = line.find(':'), b = line.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string controllers = line.substr(a + 1, b - a - 1);
    std::string path = line.substr(b + 1);
    const bool v2 = line.substr(0, a) == "0" && controllers.empty();
    bool memory = false;
    std::stringstream names(controllers);
    for (std::string c; std::getline(names, c, ',');) memory = memory || c == "memory";
    if (!v2 && !memory) continue;
    const std::string mount = v2 ? "/sys/fs/cgroup" : "/sys/fs/cgroup/memory";
    while (true) {
      add_cgroup_limit(best, mount + (path == "/" ? "" : path), v2);
      if (path.empty() || path == "/") break;
      const auto slash = path.find_last_of('/');
      path = slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
    }
  }
}

void add_address_space_limit(AvailableMemory& best) {
  rlimit r{};
  if (::getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return;
  // The address space already mapped counts against the limit too.
  std::ifstream statm("/proc/self/statm");
  std::uint64_t pages = 0;
  statm >> pages;
  const std::uint64_t mapped = pages * 4096;
  const std::uint64_t limit = r.rlim_cur;
  take_smaller(best, limit > mapped ? limit - mapped : 0, "RLIMIT_AS (ulimit -v)");
}

}  // namespace

AvailableMemory available_memory() {
  if (const char* env = std::getenv("WINGBEAT_MEMORY_LIMIT_MB"); env && *env) {
    const auto mb = parse_u64(env);
    if (!mb || *mb > (1ull << 40))
      throw UsageError(
          std::string("WINGBEAT_MEMORY_LIMIT_MB: expected a whole number of MiB, got '") + env +
          "'");
    return {*mb * kMiB, "WINGBEAT_MEMORY_LIMIT_MB"};
  }
  AvailableMemory best;
  if (const auto kb = read_stat("/proc/meminfo", "MemAvailable:")) {
    take_smaller(best, *kb * 1024, "MemAvailable in /proc/meminfo");
  }
  add_cgroup_limits(best);
  add_address_space_limit(best);
  return best;
}

}  // namespace wingbeat::app
