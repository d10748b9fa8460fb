#include "app/preflight.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "app/cli_error.h"

namespace wingbeat::app {
namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t kMiB = 1ull << 20;

// Peak bytes per pixel that writing a frame adds to the film: the encoder's
// interleaved copy, OIIO's conversion to the file's channel types and the
// encoded file held in memory until it is written. Measured with OIIO 2.4.7
// (peak RSS of a 2048x2048 frame less a 16x16 one, less the film: EXR 46,
// TIFF 33, PNG 5, JPEG 1) and rounded up.
std::uint64_t encode_bytes_per_pixel(const std::string& format) {
  if (format == "exr") return 64;
  if (format == "tif") return 48;
  if (format == "jpg") return 12;
  return 16;  // png
}

}  // namespace

std::string format_bytes(std::uint64_t bytes) {
  char buf[32];
  if (bytes >= (1ull << 30)) {
    std::snprintf(buf, sizeof buf, "%.1f GiB", double(bytes) / double(1ull << 30));
  } else {
    std::snprintf(buf, sizeof buf, "%llu MiB",
                  static_cast<unsigned long long>((bytes + kMiB - 1) / kMiB));
  }
  return buf;
}

std::string MemoryEstimate::describe(const std::string& format) const {
  std::string text = "film and AOVs " + format_bytes(film);
  std::string upper = format;
  for (char& c : upper) c = static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  text += " + " + upper + " encoding " + format_bytes(encode);
  text += " + scene " + format_bytes(scene);
  if (preview > 0) text += " + preview " + format_bytes(preview);
  return text;
}

MemoryEstimate estimate_memory(const MemoryRequest& r) {
  const std::uint64_t px =
      std::uint64_t(std::max(r.width, 0)) * std::uint64_t(std::max(r.height, 0));
  MemoryEstimate e;
  // FrameImage: rgba 16 B + depth 4 B + normal 12 B + id 4 B per pixel.
  // Cryptomatte: while rendering, per pixel and rank a (key, coverage) pair of
  // 8 B for objects and for materials; in the frame, 2 × 8 B per rank; in an
  // EXR, 4 float channels per two ranks and type, 8 B each (the interleaved
  // copy and the compressed bytes, as the 64 B above for 9 channels).
  // Vector: the nearest surface per pixel (28 B) while rendering and 4 floats
  // of motion in the frame. Every frame the writer thread holds is a whole one.
  // A PNG, TIFF or JPEG frame is rendered without the compositing passes, and
  // holds only its 16 B of RGBA once rendered (app::passes_for_format).
  const bool exr = r.format == "exr";
  const std::uint64_t ranks = exr ? std::uint64_t(std::max(r.cryptomatte_levels, 0)) : 0;
  const bool vector = exr && r.vector;
  const std::uint64_t crypto_channels = 2 * 4 * ((ranks + 1) / 2);
  const std::uint64_t frame = px * (36 + 16 * ranks + (vector ? 16 : 0));
  const std::uint64_t held = exr ? frame : px * 16;
  const std::uint64_t rendering = px * (16 * ranks + (vector ? 28 : 0));
  e.film = frame + held * std::uint64_t(std::max(r.frames_in_writer, 0)) + rendering;
  e.encode = px * encode_bytes_per_pixel(r.format);
  if (exr) e.encode += px * 8 * (crypto_channels + (vector ? 4 : 0));
  // Libraries, Embree's device and one species' meshes (136 MiB measured),
  // then per bird its flight plan, instances and poses (20 KiB measured with
  // 20,000 birds at 5 time steps).
  e.scene = (160ull << 20) + std::uint64_t(std::max(r.birds, 0)) * (24ull << 10);
  // A preview keeps every frame as 8-bit RGBA until the GIF is encoded.
  e.preview = std::uint64_t(std::max(r.preview_frames, 0)) *
              std::uint64_t(std::max(r.preview_width, 0)) *
              std::uint64_t(std::max(r.preview_height, 0)) * 4;
  return e;
}

void check_memory(const MemoryRequest& request) {
  const MemoryEstimate need = estimate_memory(request);
  const AvailableMemory have = available_memory();
  if (need.total() <= have.bytes) return;
  throw UsageError("not enough memory: rendering " + std::to_string(request.width) + "x" +
                   std::to_string(request.height) + " frames needs about " +
                   format_bytes(need.total()) + " (" + need.describe(request.format) +
                   "), but only " + format_bytes(have.bytes) + " is available (" + have.source +
                   "); lower --resolution");
}

void check_memory(int width, int height, int birds) {
  check_memory(MemoryRequest{width, height, birds, "png", 0, 0, 0, 0});
}

void check_output_folder(const std::string& path) {
  fs::path folder = fs::path(path).parent_path();
  if (folder.empty()) folder = ".";
  const auto refuse = [&](const std::string& why) {
    throw UsageError("output folder '" + folder.string() + "' " + why);
  };
  std::error_code ec;
  // Outputs are written next to their name and renamed over it: a device or
  // pipe there (/dev/null, a FIFO) would be replaced, not written to.
  const fs::file_status target = fs::symlink_status(path, ec);
  if (fs::exists(target) && !fs::is_regular_file(target))
    throw UsageError(
        "output '" + path +
        "' exists and is not a regular file; wingbeat writes whole files and "
        "renames them into place, so it never replaces a device, pipe, link or folder");
  fs::create_directories(folder, ec);
  if (ec) refuse("cannot be created: " + ec.message());
  if (!fs::is_directory(folder, ec)) refuse("cannot be created: a file is in the way");
  // Proves what the frames' temporary files will need: creating a new file.
  const fs::path probe = folder / (".wingbeat-probe-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) refuse(std::string("is not writable: ") + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace wingbeat::app
