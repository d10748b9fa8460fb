// An image as its file stores it, for `wingbeat compare`: every channel, by
// name, in the file's own values (8-bit PNG as encoded 0-1, EXR as linear
// floats), which is what idiff compares and what its thresholds refer to.
// read_frame (frame_reader.h) is the other way in: it decodes to the film's
// linear RGBA and would hide a change in how a frame was encoded.
#pragma once

#include <OpenImageIO/imagebuf.h>

#include <string>
#include <vector>

namespace wingbeat::image {

struct StoredImage {
  std::string path;
  // Float pixels, the file's channels in the file's order, origin (0, 0).
  OIIO::ImageBuf pixels;
  std::vector<std::string> channels;  // as OIIO names them: R G B A, Z, Normal.X …
  int x = 0, y = 0;                   // the data window's origin in the file
  bool linear = false;                // float or half data (EXR); else display-encoded

  int width() const { return pixels.spec().width; }
  int height() const { return pixels.spec().height; }
};

// Reads the first subimage. Alpha is associated as OIIO does by default, as
// idiff reads it, so that numbers printed by both tools agree. Throws
// ReadError (frame_reader.h) for a missing, unreadable, deep or truncated
// file.
StoredImage read_stored_image(const std::string& path);

}  // namespace wingbeat::image
