// The flight route (paper §4.4, spec §4): a chain of cubic Béziers.
#pragma once

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace wingbeat::motion {

struct RouteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class RouteKind { Bezier, Waypoints };

class Route {
 public:
  // 4 control points (the paper's one cubic) or a chain of 3n+1 sharing ends.
  static Route from_control_points(std::vector<glm::dvec3> points);
  // A smooth curve through >= 2 waypoints (Catmull–Rom, as Bézier segments).
  static Route through_waypoints(const std::vector<glm::dvec3>& waypoints);
  static Route make(RouteKind kind, std::vector<glm::dvec3> points);

  int segment_count() const { return static_cast<int>((points_.size() - 1) / 3); }
  const std::vector<glm::dvec3>& control_points() const { return points_; }

  // u in [0, 1] over the whole chain, each segment an equal share (the
  // paper's uniform t). Values outside are clamped.
  glm::dvec3 position(double u) const;      // eq. 4.6
  glm::dvec3 velocity(double u) const;      // eq. 4.7: P'(t)/3 of the segment
  glm::dvec3 acceleration(double u) const;  // eq. 4.8: P''(t)/6 of the segment
  glm::dvec3 derivative(double u) const;         // dP/du
  glm::dvec3 second_derivative(double u) const;  // d²P/du²
  // position(u) and derivative(u) to the bit, locating the segment once.
  void position_and_derivative(double u, glm::dvec3& position, glm::dvec3& derivative) const;

  // Arc length, from a table built once (natural timing).
  double length() const { return arc_.back(); }
  double distance_at(double u) const;
  double u_at_distance(double s) const;

 private:
  explicit Route(std::vector<glm::dvec3> points);
  void locate(double u, int& segment, double& t) const;
  // u_at_distance by search and one Newton step on the arc table; what the
  // inverse table below is built from and falls back on.
  double u_at_distance_searched(double s) const;
  void build_inverse();
  std::vector<glm::dvec3> points_;
  std::vector<double> arc_;  // arc length at u = i / (arc_.size() - 1)
  // The inverse, u(s), at s = k · inverse_step_: u and du/ds per node for
  // cubic Hermite interpolation, which matches the searched inverse to ~1e-13
  // where the route is smooth at a tenth of its cost. A NaN slope marks a
  // cell (near a cusp or a vanishing tangent) where the search is used.
  std::vector<glm::dvec2> inverse_;
  double inverse_step_ = 1, inverse_scale_ = 1;  // metres per cell, and its reciprocal
};

}  // namespace wingbeat::motion
