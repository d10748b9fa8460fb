#include "render/environment.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace wingbeat::render {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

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
  basis(e.sun_direction, e.sun_tangent, e.sun_bitangent);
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

}  // namespace wingbeat::render
