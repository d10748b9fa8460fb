// Checks made before the first frame, so a long render does not die late:
// the memory a render needs is there, the output folder can be written.
#pragma once

#include <cstdint>
#include <string>

namespace wingbeat::app {

// What a render will hold in memory at its peak.
struct MemoryRequest {
  int width = 0, height = 0;  // of one frame
  int birds = 0;
  std::string format = "png";  // "exr", "png", "tif" or "jpg" (image::output_format)
  // Hook for `render --preview FILE.gif`: a preview keeps every frame, at its
  // own (smaller) size, until the GIF is written at the end. Leave 0 without one.
  int preview_frames = 0;
  int preview_width = 0, preview_height = 0;
  // Frames held by the writer thread (waiting or being encoded) besides the
  // one rendering; each is a whole film, and the one encoding its encoder copy.
  int frames_in_writer = 0;
  // The compositing passes ([render] passes): each adds to the film and, in
  // an EXR, to the encoding. Only an EXR holds them: for other formats they
  // are not rendered (app::passes_for_format) and not counted.
  int cryptomatte_levels = 0;  // 0 without the cryptomatte pass
  bool vector = false;
};

// The estimate, in bytes, part by part so the message can say what is large.
struct MemoryEstimate {
  std::uint64_t film = 0;     // linear RGBA + depth + normal + id, as floats; compositing films
  std::uint64_t encode = 0;   // the encoder's copy and the file's bytes in memory
  std::uint64_t scene = 0;    // meshes, Embree, per-bird poses, libraries
  std::uint64_t preview = 0;  // the preview's frames (0 without --preview)
  std::uint64_t total() const { return film + encode + scene + preview; }
  // "film and AOVs 9.0 GiB + PNG encoding 4.0 GiB + scene 70 MiB"
  std::string describe(const std::string& format) const;
};

MemoryEstimate estimate_memory(const MemoryRequest& request);

// Memory this process may still use: the least of MemAvailable, the cgroup's
// limit (containers) and RLIMIT_AS, or WINGBEAT_MEMORY_LIMIT_MB when set
// (tests, and machines whose limits the process cannot see). `source` names
// where the number came from, for the message.
struct AvailableMemory {
  std::uint64_t bytes = ~0ull;
  std::string source = "unknown";
};
AvailableMemory available_memory();

// UsageError with the estimate and what is available when the estimate
// exceeds it.
void check_memory(const MemoryRequest& request);
// The same for one PNG frame of width × height (the still command's use).
void check_memory(int width, int height, int birds);

// Creates the folder of `path` and proves a file can be created there;
// UsageError naming the folder and the reason otherwise.
void check_output_folder(const std::string& path);

// "512 MiB", "9.0 GiB".
std::string format_bytes(std::uint64_t bytes);

}  // namespace wingbeat::app
