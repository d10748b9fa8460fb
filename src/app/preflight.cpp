#include "app/preflight.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "app/cli_error.h"

namespace wingbeat::app {
namespace fs = std::filesystem;

std::uint64_t frame_memory_bytes(int width, int height, int birds) {
  const std::uint64_t px = std::uint64_t(width) * std::uint64_t(height);
  // rgba + depth + normal + id as float (36 B) + OIIO's copy for encoding
  // (~40 B) + per-bird instances and poses (~64 KiB) + a fixed base for
  // meshes and Embree's scenes.
  return px * 76 + std::uint64_t(birds) * 65536 + (64ull << 20);
}

namespace {
std::uint64_t available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  const long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? std::uint64_t(pages) * std::uint64_t(size) : ~0ull;
}
}  // namespace

void check_memory(int width, int height, int birds) {
  const std::uint64_t need = frame_memory_bytes(width, height, birds), have = available_memory();
  if (need > have)
    throw UsageError("a " + std::to_string(width) + "x" + std::to_string(height) + " frame needs about " +
                     std::to_string(need >> 20) + " MiB, but only " + std::to_string(have >> 20) +
                     " MiB are available");
}

void check_output_folder(const std::string& path) {
  fs::path folder = fs::path(path).parent_path();
  if (folder.empty()) folder = ".";
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder))
    throw UsageError("output folder '" + folder.string() + "' cannot be created: " +
                     (ec ? ec.message() : "a file is in the way"));
  const fs::path probe = folder / (".wingbeat-probe-" + std::to_string(getpid()));
  {
    std::ofstream out(probe);
    if (!out) throw UsageError("output folder '" + folder.string() + "' is not writable");
  }
  fs::remove(probe, ec);
}

}  // namespace wingbeat::app
