// Whether a frame file decodes to its last pixel, without converting a pixel:
// what `wingbeat check` needs of a thousand frames, several times faster
// than read_frame's linear floats.
#pragma once

#include <string>

namespace wingbeat::image {

struct FrameProbe {
  bool opened = false;    // OIIO opened it as an image (its header reads)
  bool complete = false;  // and every pixel decoded without an error
  int width = 0, height = 0;
  std::string error;  // OIIO's reason when not complete
};

// Decodes every pixel in the file's own format into one scanline-sized
// buffer at a time (a few MB at most).
FrameProbe probe_frame(const std::string& path);

}  // namespace wingbeat::image
