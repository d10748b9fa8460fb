#include "geometry/texture.h"

#include <algorithm>
#include <cmath>

namespace wingbeat::geometry {

namespace {

// A texel index on one axis of `n` texels under the wrap mode.
int wrap(int i, int n, Wrap mode) {
  switch (mode) {
    case Wrap::ClampToEdge:
      return std::clamp(i, 0, n - 1);
    case Wrap::MirroredRepeat: {
      const int period = 2 * n;
      int k = ((i % period) + period) % period;
      return k < n ? k : period - 1 - k;
    }
    case Wrap::Repeat:
      break;
  }
  return ((i % n) + n) % n;
}

}  // namespace

glm::vec3 Texture::sample(glm::vec2 uv) const {
  if (width <= 0 || height <= 0 || texels.empty()) return glm::vec3(1);
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) uv = glm::vec2(0);
  // Keep the coordinate small before the float → int step (REPEAT is
  // periodic; the clamps lose nothing a texel's width can show).
  const auto fold = [](float x) { return std::clamp(x, -1e6f, 1e6f); };
  const float x = fold(uv.x) * static_cast<float>(width) - 0.5f;
  const float y = fold(uv.y) * static_cast<float>(height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const float ax = x - fx, ay = y - fy;
  const auto at = [&](int i, int j) {
    return texels[static_cast<size_t>(wrap(j, height, wrap_t)) * static_cast<size_t>(width) +
                  static_cast<size_t>(wrap(i, width, wrap_s))];
  };
  const glm::vec3 top = at(x0, y0) * (1 - ax) + at(x0 + 1, y0) * ax;
  const glm::vec3 bottom = at(x0, y0 + 1) * (1 - ax) + at(x0 + 1, y0 + 1) * ax;
  return top * (1 - ay) + bottom * ay;
}

}  // namespace wingbeat::geometry
