// The flight route (paper §4.4, spec §4): a chain of cubic Béziers.
#pragma once

#include <glm/geometric.hpp>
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

  // Arc length, from a table built once (natural timing).
  double length() const { return arc_.back(); }
  double distance_at(double u) const;
  double u_at_distance(double s) const;

 private:
  explicit Route(std::vector<glm::dvec3> points);
  void locate(double u, int& segment, double& t) const;
  std::vector<glm::dvec3> points_;
  std::vector<double> arc_;  // arc length at u = i / (arc_.size() - 1)
};

}  // namespace wingbeat::motion
