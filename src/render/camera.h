// The perspective camera and its three modes: fixed, follow and orbit.
#pragma once

#include <glm/geometric.hpp>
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
  Ray ray(double x, double y, int width, int height) const {
    const double sx = (2 * x / width - 1) * tan_half_fov * aspect;
    const double sy = (1 - 2 * y / height) * tan_half_fov;
    Ray r;
    r.org = glm::vec3(position);
    r.dir = glm::vec3(glm::normalize(forward + sx * right + sy * up));
    return r;
  }
  // between(a, b, t).ray(x, y, ...) to the bit, without building the camera
  // (one per sample of a moving camera).
  static Ray ray_between(const Camera& a, const Camera& b, double t, double x, double y, int width,
                         int height) {
    const glm::dvec3 position = a.position + (b.position - a.position) * t;
    const glm::dvec3 forward = glm::normalize(a.forward + (b.forward - a.forward) * t);
    const glm::dvec3 right = glm::normalize(glm::cross(forward, a.up + (b.up - a.up) * t));
    const glm::dvec3 up = glm::cross(right, forward);
    const double sx = (2 * x / width - 1) * a.tan_half_fov * a.aspect;
    const double sy = (1 - 2 * y / height) * a.tan_half_fov;
    Ray r;
    r.org = glm::vec3(position);
    r.dir = glm::vec3(glm::normalize(forward + sx * right + sy * up));
    return r;
  }
  // Where a world point lands on the film, in pixels; false behind the camera.
  bool project(const glm::dvec3& p, int width, int height, glm::dvec2& pixel) const;
};

// Everything the flights pass through over the clip (body positions, padded
// by the span), for auto framing.
Bounds flight_bounds(const std::vector<motion::Flight>& flights);

// Side view of the bounds, a little from above, far enough back for all of
// them to fit: the camera of a fixed camera without position.
Camera auto_frame(const scene::CameraDesc& desc, const Bounds& bounds, double aspect);

// The follow camera's offset when the scene gives none, in the bird's heading
// frame (+X left, +Y up, +Z forward): three-quarters behind on the bird's
// right, 15° above, 2.5 spans away, so the bird is about a fifth of the frame
// wide at the default 40° field of view whatever its size.
glm::dvec3 default_follow_offset(double span_m);

// The camera at clip time τ. `follow` and `orbit` read the flights; a fixed
// camera without position frames the bounds from the side.
Camera camera_at(const scene::CameraDesc& desc, double time,
                 const std::vector<motion::Flight>& flights, const Bounds& bounds, double aspect);

}  // namespace wingbeat::render
