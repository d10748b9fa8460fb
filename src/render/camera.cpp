#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace wingbeat::render {

Camera Camera::look_at(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up_hint,
                       double fov_rad, double aspect) {
  Camera c;
  c.position = eye;
  glm::dvec3 f = target - eye;
  c.forward = glm::length(f) > 1e-12 ? glm::normalize(f) : glm::dvec3(0, 0, -1);
  glm::dvec3 r = glm::cross(c.forward, up_hint);
  if (glm::length(r) < 1e-9)
    r = glm::cross(c.forward, glm::dvec3(0, 0, 1));  // looking straight up/down
  c.right = glm::normalize(r);
  c.up = glm::cross(c.right, c.forward);
  c.tan_half_fov = std::tan(fov_rad / 2);
  c.aspect = aspect;
  return c;
}

Camera Camera::between(const Camera& a, const Camera& b, double t) {
  Camera c = a;
  c.position = a.position + (b.position - a.position) * t;
  c.forward = glm::normalize(a.forward + (b.forward - a.forward) * t);
  c.right = glm::normalize(glm::cross(c.forward, a.up + (b.up - a.up) * t));
  c.up = glm::cross(c.right, c.forward);
  return c;
}

bool Camera::project(const glm::dvec3& p, int width, int height, glm::dvec2& pixel) const {
  const glm::dvec3 d = p - position;
  const double z = glm::dot(d, forward);
  if (z <= 1e-9) return false;
  const double sx = glm::dot(d, right) / z / (tan_half_fov * aspect);
  const double sy = glm::dot(d, up) / z / tan_half_fov;
  pixel = {(sx + 1) * 0.5 * width, (1 - sy) * 0.5 * height};
  return true;
}

Bounds flight_bounds(const std::vector<motion::Flight>& flights) {
  Bounds b;
  for (const motion::Flight& f : flights) {
    const double pad = 0.6 * f.desc.species.span_m;
    const int n = std::clamp(f.clip.frame_count, 2, 400);
    for (int i = 0; i < n; ++i) {
      const glm::dvec3 p = motion::pose(f, f.clip.duration() * i / (n - 1)).state.position;
      b.add(p - glm::dvec3(pad));
      b.add(p + glm::dvec3(pad));
    }
  }
  if (flights.empty()) b.add(glm::dvec3(0)), b.add(glm::dvec3(1));
  return b;
}

// Side view of the bounds: the camera looks across the thinner horizontal
// axis, a little from above, far enough back for everything to fit.
Camera auto_frame(const scene::CameraDesc& desc, const Bounds& b, double aspect) {
  const glm::dvec3 e = b.extent(), c = b.center();
  const bool along_x = e.x >= e.z;  // the flight spreads along x: look along −z
  const double width = along_x ? e.x : e.z, depth = along_x ? e.z : e.x;
  const double t = std::tan(desc.fov_rad / 2);
  const double dist = 1.25 * std::max(width / 2 / (t * aspect), e.y / 2 / t) + depth / 2;
  const double elevation = 8.0 * std::numbers::pi / 180;
  const glm::dvec3 back = along_x ? glm::dvec3(0, 0, 1) : glm::dvec3(-1, 0, 0);
  const glm::dvec3 eye =
      c + dist * (std::cos(elevation) * back + glm::dvec3(0, std::sin(elevation), 0));
  return Camera::look_at(eye, c, desc.up, desc.fov_rad, aspect);
}

glm::dvec3 default_follow_offset(double span_m) {
  constexpr double kSpans = 2.5;
  constexpr double kAzimuth = std::numbers::pi / 4;     // from straight behind to the right
  constexpr double kElevation = std::numbers::pi / 12;  // 15° above
  const double d = kSpans * span_m, flat = d * std::cos(kElevation);
  return {-flat * std::sin(kAzimuth), d * std::sin(kElevation), -flat * std::cos(kAzimuth)};
}

namespace {

// The bird's position and horizontal heading averaged over `window` seconds
// centred on τ (a box filter of poses: no lag on a straight line, pure in τ,
// so the camera never shakes with wing beats or bank and any frame can be
// rendered alone).
void smoothed_track(const motion::Flight& f, double time, double window, glm::dvec3& position,
                    glm::dvec3& forward) {
  const int n = window > 0 ? 17 : 1;
  position = glm::dvec3(0);
  forward = glm::dvec3(0);
  for (int i = 0; i < n; ++i) {
    const double t = time + (n > 1 ? window * (double(i) / (n - 1) - 0.5) : 0.0);
    const motion::BirdState s = motion::pose(f, t).state;
    position += s.position;
    forward += glm::dvec3(std::sin(s.heading), 0, std::cos(s.heading));
  }
  position /= n;
  forward = glm::length(forward) > 1e-9 ? glm::normalize(forward) : glm::dvec3(0, 0, 1);
}

}  // namespace

Camera camera_at(const scene::CameraDesc& desc, double time,
                 const std::vector<motion::Flight>& flights, const Bounds& bounds, double aspect) {
  using Mode = scene::CameraDesc::Mode;
  switch (desc.mode) {
    case Mode::Fixed:
      if (desc.auto_frame) return auto_frame(desc, bounds, aspect);
      return Camera::look_at(desc.position, desc.look_at, desc.up, desc.fov_rad, aspect);
    case Mode::Follow: {
      const motion::Flight& f = flights.at(desc.follow_bird);
      glm::dvec3 p, fwd;
      smoothed_track(f, time, desc.follow_smoothing_s, p, fwd);
      const glm::dvec3 left = glm::cross(glm::dvec3(0, 1, 0), fwd);
      const glm::dvec3 o =
          desc.follow_offset.value_or(default_follow_offset(f.desc.species.span_m));
      const glm::dvec3 eye = p + o.x * left + o.y * glm::dvec3(0, 1, 0) + o.z * fwd;
      return Camera::look_at(eye, p, desc.up, desc.fov_rad, aspect);
    }
    case Mode::Orbit: {
      // One turn per frame_count frames: the clip loops, its last frame one
      // orbit step before the first.
      const double duration =
          flights.empty() ? 1.0 : flights[0].clip.frame_count / flights[0].clip.fps;
      const double a =
          desc.orbit_start_rad + 2 * std::numbers::pi * desc.orbit_turns * time / duration;
      const glm::dvec3 eye =
          desc.orbit_center + glm::dvec3(desc.orbit_radius * std::sin(a), desc.orbit_height,
                                         desc.orbit_radius * std::cos(a));
      return Camera::look_at(eye, desc.orbit_center, desc.up, desc.fov_rad, aspect);
    }
  }
  return {};
}

}  // namespace wingbeat::render
