#include "render/ground_texture.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace wingbeat::render {
namespace {

// ∫₀ˣ odd(t) dt, odd(t) = floor(t) mod 2: pbrt's BUMPINT, one unit per two
// cells plus the part of an odd cell already crossed.
[[gnu::always_inline]] inline double odd_integral(double x) {
  const double h = std::floor(x / 2);
  return h + 2 * std::max(x / 2 - h - 0.5, 0.0);
}

// Where the ray from `org` along `dir` (any length) meets the plane y = h,
// as its x and z; false when it never does.
[[gnu::always_inline]] inline bool meet_ground(const glm::vec3& org, const glm::vec3& dir, float h,
                                               double& x, double& z) {
  if (!(dir.y < 0)) return false;
  const double t = (double(h) - org.y) / dir.y;
  x = org.x + t * dir.x;
  z = org.z + t * dir.z;
  return true;
}

// odd_fraction (ground_texture.h), inlined into both clones below. Inside
// one cell floor(x) is floor(x − r): x − r ≤ x ≤ x + r survive rounding.
[[gnu::always_inline]] inline double odd_fraction_inline(double x, double r) {
  if (!(r < 1e6)) return 0.5;  // also NaN: the mean of the squares
  const double lo = std::floor(x - r);
  if (lo == std::floor(x + r)) return (static_cast<long long>(lo) & 1) ? 1.0 : 0.0;
  return (odd_integral(x + r) - odd_integral(x - r)) / (2 * r);
}

}  // namespace

PixelFootprint pixel_footprint(const Camera& camera, int width, int height) {
  PixelFootprint fp;
  fp.enabled = true;
  // Half a pixel either side: every sample sees the checker averaged over
  // one pixel's footprint around it. pbrt-v4 scales the differentials by
  // max(1/8, 1/√spp) instead, which keeps most of the aliasing noise at 16 spp
  // (fig5_2_natural frame 20, ground band below the horizon: RMS 0.0055
  // against 1024 spp, 0.0020 with this half-pixel box; docs/image-quality.md).
  constexpr double scale = 0.5;
  const double sx = 2 * camera.tan_half_fov * camera.aspect / width * scale;
  const double sy = 2 * camera.tan_half_fov / height * scale;
  fp.forward = glm::vec3(camera.forward);
  fp.step_x = glm::vec3(camera.right * sx);
  fp.step_y = glm::vec3(-camera.up * sy);  // film y grows downwards
  return fp;
}

double odd_fraction(double x, double r) {
  return odd_fraction_inline(x, r);
}

// Cloned for SSE4.1 (the CPU picks at load time): there floor is one
// roundsd instead of SSE2's eight-instruction sequence, and this function
// with the four floors of its two odd_fraction calls was 8 % of a frame.
// floor is exact either way, so both clones give the same bits.
[[gnu::target_clones("sse4.1", "default")]] glm::vec3 filtered_ground_albedo(
    const Environment& env, const PixelFootprint& fp, const Ray& prim, const glm::vec3& p) {
  if (!env.checker || !fp.enabled) return env.ground_albedo(p);
  const float along = glm::dot(prim.dir, fp.forward);
  double odd = 0.5;  // a footprint reaching the horizon averages every square
  double xa, za, xb, zb;
  if (along > 0) {
    const glm::vec3 d = prim.dir / along;  // the film ray, forward component 1
    if (meet_ground(prim.org, d + fp.step_x, env.ground_height, xa, za) &&
        meet_ground(prim.org, d + fp.step_y, env.ground_height, xb, zb)) {
      const double size = env.checker_size;
      const double u = p.x / size, v = p.z / size;
      const double ru = std::max(std::abs(xa - p.x), std::abs(xb - p.x)) / size;
      const double rv = std::max(std::abs(za - p.z), std::abs(zb - p.z)) / size;
      // A square is odd when exactly one of its two cell indices is odd.
      const double fu = odd_fraction_inline(u, ru), fv = odd_fraction_inline(v, rv);
      odd = fu + fv - 2 * fu * fv;
    }
  }
  if (odd == 0) return env.ground_color;
  if (odd == 1) return env.ground_color2;
  return env.ground_color + (env.ground_color2 - env.ground_color) * static_cast<float>(odd);
}

}  // namespace wingbeat::render
