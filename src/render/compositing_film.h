// What the compositing passes need from a frame's samples, kept beside the
// beauty film: the Cryptomatte ranking filter's per-pixel coverage of each
// bird and each part, and the nearest surface each pixel saw (for the
// motion vectors). Filled by the integrator, one pixel at a time, from the
// same samples the beauty averages.
#pragma once

#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace wingbeat::render {

// One camera sample as the compositing passes see it.
struct CompositingSample {
  bool hit = false;  // a surface (bird, route, ground); false: the sky
  int bird = -1, part = -1;
  float t = 0;            // distance along the primary ray
  glm::vec3 position{0};  // world, at the sample's time
  float time = 0.5f;      // inside the shutter, [0, 1]
};

// The surface a pixel's nearest sample hit (as the Z and normal AOVs keep it).
struct PixelSurface {
  bool hit = false;
  int bird = -1, part = -1;
  glm::vec3 position{0};
  float time = 0.5f;
};

class CompositingFilm {
 public:
  // `ranks` > 0 makes the Cryptomatte films, `surfaces` the nearest-surface one.
  CompositingFilm(int width, int height, int ranks, bool surfaces);

  // Pixel (x, y)'s samples, in sample order. Threads may store distinct pixels
  // at once; a pixel's result depends on its samples only.
  void store(int x, int y, std::span<const CompositingSample> samples);

  int ranks() const { return ranks_; }
  bool has_surfaces() const { return !surfaces_.empty(); }
  // Per pixel `ranks` (key, coverage) pairs, best covered first: the key is
  // the bird (object) or the part (material) index, −1 for no bird; unused
  // ranks have coverage 0.
  struct Ranked {
    int key = -1;
    float coverage = 0;
  };
  const std::vector<Ranked>& objects() const { return objects_; }
  const std::vector<Ranked>& materials() const { return materials_; }
  const std::vector<PixelSurface>& surfaces() const { return surfaces_; }

 private:
  int width_, ranks_;
  std::vector<Ranked> objects_, materials_;
  std::vector<PixelSurface> surfaces_;
};

}  // namespace wingbeat::render
