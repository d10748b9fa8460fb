// A preview of a clip small enough to attach to a message: an animated GIF
// at the clip's frame rate (OpenImageIO writes GIF subimages), or an MP4
// through ffmpeg when it is installed.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "frames/display_transform.h"
#include "frames/frame_image.h"

namespace wingbeat::image {

struct PreviewError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Preview {
 public:
  // `path` ends in .gif or .mp4; frames are scaled to at most `max_width`.
  Preview(std::string path, double fps, int max_width = 360);

  // Throws PreviewError before any work when the format cannot be written
  // (an unknown extension, or .mp4 without ffmpeg on the PATH).
  static void check(const std::string& path);
  // Bytes held per frame until finish(), for the memory estimate.
  static std::uint64_t bytes_per_frame(int width, int height, int max_width = 360);

  // The view the frames are encoded with (null: the exact sRGB curve); it
  // must outlive the preview.
  void set_display(const DisplayTransform* display) { display_ = display; }
  void add(const FrameImage& frame);  // in clip order
  // Writes the file atomically; WriteError or PreviewError on failure.
  void finish();
  int frames() const { return static_cast<int>(frames_.size()); }

 private:
  std::string path_;
  double fps_;
  int max_width_;
  const DisplayTransform* display_ = nullptr;
  int width_ = 0, height_ = 0;
  std::vector<std::vector<unsigned char>> frames_;  // sRGB RGB, 8 bit
};

}  // namespace wingbeat::image
