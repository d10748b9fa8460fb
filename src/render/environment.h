// Light and ground: a sun with an angular size, a gradient sky, a ground
// plane that receives shadows.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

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

  static Environment from(const scene::SceneDesc& scene);

  // Radiance of the sky seen along a direction (the background, and the
  // light of the hemisphere samples). Below the horizon: light bounced off
  // the ground.
  glm::vec3 sky_radiance(const glm::vec3& dir) const;
  // A direction inside the sun's disc, uniform in solid angle.
  glm::vec3 sample_sun(glm::vec2 u) const;
  // Ground hit distance along a ray, or a negative number.
  float intersect_ground(const glm::vec3& org, const glm::vec3& dir) const;
  glm::vec3 ground_albedo(const glm::vec3& p) const;
};

// A cosine-weighted direction about the normal n.
glm::vec3 sample_cosine_hemisphere(const glm::vec3& n, glm::vec2 u);

}  // namespace wingbeat::render
