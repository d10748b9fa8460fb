// The flock's base route as a table of frames by arc length, so that a
// step of the simulation can ask every bird's path frame cheaply (linear
// interpolation) instead of inverting the route's arc length per bird.
#pragma once

#include <glm/vec3.hpp>
#include <vector>

#include "motion/route.h"

namespace wingbeat::flock {

// The path's frame at one arc length: where it is, which way it goes (T),
// its horizontal left normal (N = up × T) and its own up (U = T × N).
struct PathFrame {
  glm::dvec3 position{0}, tangent{0, 0, 1}, normal{1, 0, 0}, up{0, 1, 0};
};

class BasePath {
 public:
  explicit BasePath(const motion::Route& route);
  double length() const { return length_; }
  // Before 0 and past the end the path goes on straight along its end
  // tangents, as a natural bird does past its route's end.
  PathFrame at(double s) const;
  // at(s)'s position and tangent alone (the same bits, for less work).
  void position_and_tangent(double s, glm::dvec3& position, glm::dvec3& tangent) const;
  // The arc length of the path point nearest p, refined from a guess.
  double project(const glm::dvec3& p, double guess) const;

 private:
  std::vector<PathFrame> table_;
  double step_ = 1, length_ = 0;
};

}  // namespace wingbeat::flock
