// One rendered frame as the film hands it over: beauty plus optional AOVs.
#pragma once

#include <glm/vec3.hpp>
#include <vector>

namespace wingbeat::image {

// Pixels run row by row from the top-left. An empty AOV vector means the AOV
// is not present; a present one holds exactly width * height entries.
struct FrameImage {
  int width = 0, height = 0;
  std::vector<float> rgba;        // linear, premultiplied alpha, 4 per pixel
  std::vector<float> depth;       // Z: camera distance, +inf where nothing was hit
  std::vector<glm::vec3> normal;  // world normal, 0 where nothing was hit
  std::vector<float> id;          // render::frame_id(bird, part), 0 = nothing (float for EXR)

  std::size_t pixel_count() const { return std::size_t(width) * std::size_t(height); }
};

}  // namespace wingbeat::image
