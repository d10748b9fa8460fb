#include "render/camera_track.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/renderer.h"

namespace wingbeat::render {

glm::dvec3 chan_rotation(const Camera& c) {
  // Columns of R: the camera's x (right), y (up) and z (backwards) in the world.
  const glm::dvec3 z = -c.forward;
  // R = Ry(b)·Rx(a)·Rz(g): R[1][2] = −sin a, R[0][2] = sin b cos a, R[2][2] =
  // cos b cos a, R[1][0] = cos a sin g, R[1][1] = cos a cos g (row, column).
  const double a = std::asin(std::clamp(-z.y, -1.0, 1.0));
  const double b = std::atan2(z.x, z.z);
  const double g = std::atan2(c.right.y, c.up.y);
  return {a, b, g};
}

std::string chan_track(const Renderer& renderer) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  std::string out;
  char line[256];
  for (int f = 1; f <= renderer.scene().clip.frame_count; ++f) {
    const Camera c = renderer.camera_for_frame(f);
    const glm::dvec3 r = chan_rotation(c) * kDeg;
    std::snprintf(line, sizeof line, "%d %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", f, c.position.x,
                  c.position.y, c.position.z, r.x, r.y, r.z, 2 * std::atan(c.tan_half_fov) * kDeg);
    out += line;
  }
  return out;
}

}  // namespace wingbeat::render
