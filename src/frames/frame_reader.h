// Reading frames back: for --resume, for comparing against references and
// for tests.
#pragma once

#include <stdexcept>
#include <string>

#include "frames/frame_image.h"
#include "frames/frame_metadata.h"

namespace wingbeat::image {

struct ReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// True when `path` is a nonempty file that OIIO opens and decodes, every
// pixel, without an error: what --resume needs before it skips a frame. A
// frame cut short by a crash or a full disk is not complete.
bool frame_is_complete(const std::string& path);

// The frame as the film had it: linear, premultiplied alpha. Channels are
// found by name (OIIO may reorder them): R G B A, Z, Normal.X/Y/Z (or the older N.x/y/z), id;
// missing AOVs stay empty, a missing A reads as opaque. 8- and 16-bit files are taken to be sRGB
// with unassociated alpha, as write_frame makes them.
FrameImage read_frame(const std::string& path);

// The wingbeat attributes write_frame recorded (unset where absent).
FrameMetadata read_frame_metadata(const std::string& path);

}  // namespace wingbeat::image
