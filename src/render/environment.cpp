#include "render/environment.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace wingbeat::render {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// An orthonormal basis around n (Duff et al. 2017), no branches on n.
void basis(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
  const float s = std::copysign(1.0f, n.z);
  const float a = -1.0f / (s + n.z);
  const float c = n.x * n.y * a;
  t = {1 + s * n.x * n.x * a, s * c, -s * n.x};
  b = {c, s + n.y * n.y * a, -n.y};
}

}  // namespace

Environment Environment::from(const scene::SceneDesc& scene) {
  Environment e;
  e.sun_direction = glm::normalize(glm::vec3(scene.sun.direction()));
  e.sun_cos_radius = static_cast<float>(std::cos(scene.sun.angular_diameter_rad / 2));
  e.sun_irradiance = glm::vec3(scene.sun.color * scene.sun.intensity);
  e.sky = scene.sky.kind == scene::SkyDesc::Kind::Gradient;
  e.zenith = glm::vec3(scene.sky.zenith * scene.sky.intensity);
  e.horizon = glm::vec3(scene.sky.horizon * scene.sky.intensity);
  e.ground = scene.ground.kind != scene::GroundDesc::Kind::None;
  e.checker = scene.ground.kind == scene::GroundDesc::Kind::Checker;
  e.ground_height = static_cast<float>(scene.ground.height);
  e.ground_color = glm::vec3(scene.ground.color);
  e.ground_color2 = glm::vec3(scene.ground.color2);
  e.checker_size = static_cast<float>(scene.ground.checker_size);
  return e;
}

glm::vec3 Environment::sky_radiance(const glm::vec3& dir) const {
  if (!sky) return glm::vec3(0);
  if (dir.y >= 0) {
    // Brighter, paler towards the horizon, as a clear sky is.
    const float t = std::sqrt(dir.y);
    return horizon + (zenith - horizon) * t;
  }
  // Below the horizon: the average ground lit by sun and sky.
  const glm::vec3 albedo = checker ? 0.5f * (ground_color + ground_color2) : ground_color;
  const glm::vec3 irradiance =
      sun_irradiance * std::max(0.0f, sun_direction.y) + kPi * 0.5f * (zenith + horizon);
  return albedo * irradiance / kPi;
}

glm::vec3 Environment::sample_sun(glm::vec2 u) const {
  const float cos_t = 1 - u.x * (1 - sun_cos_radius);
  const float sin_t = std::sqrt(std::max(0.0f, 1 - cos_t * cos_t));
  const float phi = 2 * kPi * u.y;
  glm::vec3 t, b;
  basis(sun_direction, t, b);
  return glm::normalize(sun_direction * cos_t + (t * std::cos(phi) + b * std::sin(phi)) * sin_t);
}

float Environment::intersect_ground(const glm::vec3& org, const glm::vec3& dir) const {
  if (!ground || dir.y >= 0 || org.y <= ground_height) return -1;
  return (ground_height - org.y) / dir.y;
}

glm::vec3 Environment::ground_albedo(const glm::vec3& p) const {
  if (!checker) return ground_color;
  const auto cell = [&](float x) { return static_cast<long long>(std::floor(x / checker_size)); };
  return ((cell(p.x) + cell(p.z)) & 1) ? ground_color2 : ground_color;
}

glm::vec3 sample_cosine_hemisphere(const glm::vec3& n, glm::vec2 u) {
  const float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
  glm::vec3 t, b;
  basis(n, t, b);
  const float z = std::sqrt(std::max(0.0f, 1 - u.x));
  return glm::normalize(t * (r * std::cos(phi)) + b * (r * std::sin(phi)) + n * z);
}

}  // namespace wingbeat::render
