// The perspective camera and its three modes: fixed, follow and orbit.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "motion/flight.h"
#include "render/world.h"
#include "scene/scene_desc.h"

namespace wingbeat::render {

struct Bounds {
  glm::dvec3 lo{1e300}, hi{-1e300};
  void add(const glm::dvec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
  glm::dvec3 center() const { return (lo + hi) * 0.5; }
  glm::dvec3 extent() const { return hi - lo; }
};

struct Camera {
  glm::dvec3 position{0}, forward{0, 0, 1}, right{1, 0, 0}, up{0, 1, 0};
  double tan_half_fov = 0.36;  // vertical
  double aspect = 16.0 / 9.0;

  static Camera look_at(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up,
                        double fov_rad, double aspect);
  // The camera part way between two shutter instants (a moving camera is
  // motion-blurred with the world, so a tracked bird stays sharp).
  static Camera between(const Camera& a, const Camera& b, double t);
  // A ray through film position (x, y) in pixels from the top-left.
  Ray ray(double x, double y, int width, int height) const;
  // Where a world point lands on the film, in pixels; false behind the camera.
  bool project(const glm::dvec3& p, int width, int height, glm::dvec2& pixel) const;
};

// Everything the flights pass through over the clip (body positions, padded
// by the span), for auto framing.
Bounds flight_bounds(const std::vector<motion::Flight>& flights);

// The camera at clip time τ. `follow` and `orbit` read the flights; a fixed
// camera without position frames the bounds from the side.
Camera camera_at(const scene::CameraDesc& desc, double time,
                 const std::vector<motion::Flight>& flights, const Bounds& bounds, double aspect);

}  // namespace wingbeat::render
