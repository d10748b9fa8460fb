// Checks made before the first frame, so a long render does not die late:
// the output folder can be written, the memory a frame needs is there.
#pragma once

#include <cstdint>
#include <string>

namespace wingbeat::app {

// Bytes one frame of width × height needs at peak (film, AOVs, encoding).
std::uint64_t frame_memory_bytes(int width, int height, int birds);
// UsageError when the estimate exceeds the memory available.
void check_memory(int width, int height, int birds);
// Creates the folder of `path` and proves a file can be written there;
// UsageError naming the folder otherwise.
void check_output_folder(const std::string& path);

}  // namespace wingbeat::app
