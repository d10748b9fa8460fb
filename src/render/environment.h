// Light and ground: a sun with an angular size, a gradient sky, a ground
// plane that receives shadows.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <numbers>

#include "scene/scene_desc.h"

namespace wingbeat::render {

struct Environment {
  glm::vec3 sun_direction{0, 1, 0};  // towards the sun, unit
  float sun_cos_radius = 1;          // cos of the sun's angular radius
  glm::vec3 sun_irradiance{3};       // W/m² on a surface facing the sun, per channel
  bool sky = true;
  glm::vec3 zenith{0.25f, 0.45f, 0.85f}, horizon{0.8f, 0.85f, 0.9f};
  bool ground = true;
  bool checker = true;
  float ground_height = 0;
  glm::vec3 ground_color{0.5f}, ground_color2{0.35f};
  float checker_size = 1;
  glm::vec3 sun_tangent{1, 0, 0}, sun_bitangent{0, 0, -1};  // basis(sun_direction), made once

  static Environment from(const scene::SceneDesc& scene);

  // Radiance of the sky seen along a direction (the background, and the
  // light of the hemisphere samples). Below the horizon: light bounced off
  // the ground.
  glm::vec3 sky_radiance(const glm::vec3& dir) const;
  // A direction inside the sun's disc, uniform in solid angle. Inline, as
  // sample_cosine_hemisphere below: once per sample, in the integrator's loop.
  glm::vec3 sample_sun(glm::vec2 u) const {
    const float cos_t = 1 - u.x * (1 - sun_cos_radius);
    const float sin_t = std::sqrt(std::max(0.0f, 1 - cos_t * cos_t));
    const float phi = 2 * std::numbers::pi_v<float> * u.y;
    return glm::normalize(sun_direction * cos_t +
                          (sun_tangent * std::cos(phi) + sun_bitangent * std::sin(phi)) * sin_t);
  }
  // Ground hit distance along a ray, or a negative number. Inline, as
  // ground_albedo: once per sample.
  float intersect_ground(const glm::vec3& org, const glm::vec3& dir) const {
    if (!ground || dir.y >= 0 || org.y <= ground_height) return -1;
    return (ground_height - org.y) / dir.y;
  }
  glm::vec3 ground_albedo(const glm::vec3& p) const {
    if (!checker) return ground_color;
    const auto cell = [&](float x) { return static_cast<long long>(std::floor(x / checker_size)); };
    return ((cell(p.x) + cell(p.z)) & 1) ? ground_color2 : ground_color;
  }
};

// An orthonormal basis around n (Duff et al. 2017), no branches on n.
inline void basis(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
  const float s = std::copysign(1.0f, n.z);
  const float a = -1.0f / (s + n.z);
  const float c = n.x * n.y * a;
  t = {1 + s * n.x * n.x * a, s * c, -s * n.x};
  b = {c, s + n.y * n.y * a, -n.y};
}

// A cosine-weighted direction about the normal n.
inline glm::vec3 sample_cosine_hemisphere(const glm::vec3& n, glm::vec2 u) {
  const float r = std::sqrt(u.x), phi = 2 * std::numbers::pi_v<float> * u.y;
  glm::vec3 t, b;
  basis(n, t, b);
  const float z = std::sqrt(std::max(0.0f, 1 - u.x));
  return glm::normalize(t * (r * std::cos(phi)) + b * (r * std::sin(phi)) + n * z);
}

}  // namespace wingbeat::render
