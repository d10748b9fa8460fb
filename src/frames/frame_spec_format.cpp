#include "frames/frame_spec_format.h"

namespace wingbeat::image {

std::string format_frame_spec(const std::vector<int>& frames) {
  std::string out;
  const auto add = [&out](const std::string& item) { out += (out.empty() ? "" : ",") + item; };
  std::size_t i = 0;
  while (i < frames.size()) {
    // The longest run from i at the step to the next frame (greedy: a frame
    // joins the first run that can take it).
    std::size_t end = i + 1;
    if (i + 2 < frames.size()) {
      const int step = frames[i + 1] - frames[i];
      while (end < frames.size() && frames[end] - frames[end - 1] == step) ++end;
    }
    if (end - i >= 3) {
      const int step = frames[i + 1] - frames[i];
      std::string item = std::to_string(frames[i]) + "-" + std::to_string(frames[end - 1]);
      if (step != 1) item += "x" + std::to_string(step);
      add(item);
      i = end;
    } else {
      add(std::to_string(frames[i]));
      ++i;
    }
  }
  return out;
}

}  // namespace wingbeat::image
