// `compare --report DIR`: an HTML page with each frame that did not pass
// shown as reference, result and difference side by side; hovering over the
// result flips it to the reference, as in Blender's render test report.
#pragma once

#include <map>
#include <string>

#include "figure/canvas.h"
#include "regress/compare_image.h"

namespace wingbeat::image {

struct CompareRun;
struct FrameResult;
struct DiffOptions;

class CompareReport {
 public:
  // Creates DIR and DIR/frames, removing pictures an earlier report left
  // there (and nothing else). WriteError if the folder cannot be made.
  explicit CompareReport(std::string dir);

  // Writes the pictures of a frame that did not pass: whichever of the
  // reference, result and difference exist.
  void add(const FrameResult& frame, const StoredImage* a, const StoredImage* b,
           const Canvas* difference);

  // Writes DIR/index.html for the whole run and returns its path.
  std::string finish(const CompareRun& run);

 private:
  struct Picture {
    std::string src;  // relative to the report folder; empty if absent
    int width = 0, height = 0;
  };
  struct Pictures {
    Picture reference, result, difference;
  };
  std::string dir_;
  std::map<std::string, Pictures> pictures_;  // by frame key
};

// "0012" for frame 12, "image" for a single pair: names the report's
// pictures and anchors.
std::string frame_key(const FrameResult& frame);

}  // namespace wingbeat::image
