// One rendered frame as the film hands it over: beauty plus optional AOVs.
#pragma once

#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace wingbeat::image {

// One Cryptomatte type ("CryptoObject", "CryptoMaterial") as the
// Cryptomatte specification 1.2.0 lays it out: per pixel `ranks` (ID,
// coverage) pairs, best covered first, IDs the MurmurHash3_32 of a name as
// a float (uint32_to_float32). Written as <name>00.R G B A, <name>01 ...
struct CryptomatteLayer {
  std::string name;      // the type name, e.g. "CryptoObject"
  std::string key;       // the 7 hex digits of its cryptomatte/<key>/ metadata
  std::string manifest;  // JSON {"name":"hex of the float's bits", ...}
  int ranks = 0;
  std::vector<float> values;  // 2 * ranks per pixel: id, coverage, id, coverage, ...
};

// Pixels run row by row from the top-left. An empty AOV vector means the AOV
// is not present; a present one holds exactly width * height entries.
struct FrameImage {
  int width = 0, height = 0;
  std::vector<float> rgba;        // linear, premultiplied alpha, 4 per pixel
  std::vector<float> depth;       // Z: camera distance, +inf where nothing was hit
  std::vector<glm::vec3> normal;  // world normal, 0 where nothing was hit
  std::vector<float> id;          // render::frame_id(bird, part), 0 = nothing (float for EXR)
  // Screen-space motion in pixels per frame, Nuke's convention: forward.u,
  // forward.v (to where the surface is one frame later), backward.u,
  // backward.v (to where it was one frame earlier); u right, v up. 4 per pixel.
  std::vector<float> motion;
  std::vector<CryptomatteLayer> cryptomatte;

  std::size_t pixel_count() const { return std::size_t(width) * std::size_t(height); }
};

}  // namespace wingbeat::image
