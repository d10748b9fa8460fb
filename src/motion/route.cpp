#include "motion/route.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wingbeat::motion {
namespace {

// Points per cell where build_inverse checks the interpolant (interior ones).
constexpr int kInverseChecks = 8;

bool finite(const glm::dvec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

}  // namespace

// RouteTables' defaults: inverse cells fine enough that the quintic's error
// (~h⁶) stays near the searched inverse's own (1e-12 of the route).
Route::Route(std::vector<glm::dvec3> points, const RouteTables& tables)
    : points_(std::move(points)) {
  // Arc length by 3-point Gauss–Legendre on each table interval: exact to
  // well below the 0.5 % frame-distance tolerance of natural timing.
  const int n = segment_count() * std::max(1, tables.arc_samples);
  arc_.assign(n + 1, 0.0);
  const double h = 1.0 / n;
  const double g = std::sqrt(0.6) / 2;
  for (int i = 0; i < n; ++i) {
    const double a = i * h;
    const double mid = a + h / 2;
    const double len =
        h *
        (5 * glm::length(derivative(mid - g * h)) + 8 * glm::length(derivative(mid)) +
         5 * glm::length(derivative(mid + g * h))) /
        18;
    arc_[i + 1] = arc_[i] + len;
  }
  length_ = arc_.back();
  build_inverse(std::max(1, tables.inverse_cells));
}

void Route::build_inverse(int cells_per_segment) {
  const int n = segment_count() * cells_per_segment;
  const double total = length();
  inverse_step_ = total > 0 ? total / n : 1;
  inverse_scale_ = 1 / inverse_step_;
  const double h = inverse_step_;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // Per node u, and du/ds, d²u/ds² times h and h² (the cell-local f's
  // derivatives): du/ds = 1/|P′|, d²u/ds² = −(P′·P″)/|P′|⁴. A vanishing
  // tangent leaves NaN.
  std::vector<glm::dvec3> node(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double u = k == n ? 1.0 : u_at_distance_searched(k * h);
    const glm::dvec3 d1 = derivative(u), d2 = second_derivative(u);
    const double speed = glm::length(d1);  // ds/du
    if (speed > 1e-9) {
      const double du = 1 / speed;
      node[k] = {u, h * du, -h * h * glm::dot(d1, d2) * du * du * du * du};
    } else {
      node[k] = {u, kNaN, kNaN};
    }
  }
  inverse_.assign(n, InverseCell{});
  for (int k = 0; k < n; ++k) {
    const glm::dvec3 a = node[k], b = node[k + 1];
    InverseCell& c = inverse_[k];
    // p(f) = Σ c_i f^i with p, p′, p″ matching the nodes at f = 0 and 1.
    c.c[0] = a.x, c.c[1] = a.y, c.c[2] = 0.5 * a.z;
    const double ea = b.x - (c.c[0] + c.c[1] + c.c[2]);
    const double eb = b.y - (c.c[1] + 2 * c.c[2]);
    const double ec = b.z - 2 * c.c[2];
    c.c[3] = 10 * ea - 4 * eb + 0.5 * ec;
    c.c[4] = -15 * ea + 7 * eb - ec;
    c.c[5] = 6 * ea - 3 * eb + 0.5 * ec;
    // A cell is interpolated only where the interpolant holds inside it
    // (a NaN node propagates into c[5] by itself).
    constexpr double kTolerance = 1e-11;
    for (int j = 1; j < kInverseChecks && !std::isnan(c.c[5]); ++j) {
      const double f = double(j) / kInverseChecks;
      const double u =
          c.c[0] + f * (c.c[1] + f * (c.c[2] + f * (c.c[3] + f * (c.c[4] + f * c.c[5]))));
      if (!(std::abs(u - u_at_distance_searched((k + f) * h)) <= kTolerance)) c.c[5] = kNaN;
    }
  }
}

Route Route::from_control_points(std::vector<glm::dvec3> points, const RouteTables& tables) {
  const size_t n = points.size();
  if (n < 4 || (n - 1) % 3 != 0)
    throw RouteError("needs 4 or 3n+1 points, got " + std::to_string(n));
  for (size_t i = 0; i < n; ++i)
    if (!finite(points[i])) throw RouteError("point " + std::to_string(i) + " is not finite");
  if (std::all_of(points.begin(), points.end(),
                  [&](const glm::dvec3& p) { return p == points[0]; }))
    throw RouteError("all points are equal: the route has no length");
  return Route(std::move(points), tables);
}

Route Route::through_waypoints(const std::vector<glm::dvec3>& w) {
  if (w.size() < 2) throw RouteError("needs at least 2 waypoints, got " + std::to_string(w.size()));
  // Catmull–Rom through the waypoints as Bézier segments: the tangent at W_i
  // is (W_{i+1} − W_{i−1})/2, so the inner control points lie a sixth of that
  // span away; the ends reuse their own point as the missing neighbour.
  std::vector<glm::dvec3> b{w[0]};
  const size_t n = w.size();
  for (size_t i = 0; i + 1 < n; ++i) {
    const glm::dvec3& prev = w[i == 0 ? 0 : i - 1];
    const glm::dvec3& next2 = w[std::min(i + 2, n - 1)];
    b.push_back(w[i] + (w[i + 1] - prev) / 6.0);
    b.push_back(w[i + 1] - (next2 - w[i]) / 6.0);
    b.push_back(w[i + 1]);
  }
  return from_control_points(std::move(b));
}

Route Route::make(RouteKind kind, std::vector<glm::dvec3> points, const RouteTables& tables) {
  return kind == RouteKind::Bezier ? from_control_points(std::move(points), tables)
                                   : through_waypoints(points);
}

glm::dvec3 Route::position(double u) const {
  double t;
  const glm::dvec3* b = segment_at(u, t);
  const double m = 1 - t;
  // eq. 4.6
  return m * m * m * b[0] + 3 * t * m * m * b[1] + 3 * t * t * m * b[2] + t * t * t * b[3];
}

glm::dvec3 Route::velocity(double u) const {
  double t;
  const glm::dvec3* b = segment_at(u, t);
  const double m = 1 - t;
  // eq. 4.7 = P'(t)/3
  return m * m * (b[1] - b[0]) + 2 * t * m * (b[2] - b[1]) + t * t * (b[3] - b[2]);
}

glm::dvec3 Route::acceleration(double u) const {
  double t;
  const glm::dvec3* b = segment_at(u, t);
  // eq. 4.8 = P''(t)/6
  return (1 - t) * (b[2] - 2.0 * b[1] + b[0]) + t * (b[3] - 2.0 * b[2] + b[1]);
}

glm::dvec3 Route::derivative(double u) const {
  return 3.0 * segment_count() * velocity(u);
}

glm::dvec3 Route::second_derivative(double u) const {
  const double n = segment_count();
  return 6.0 * n * n * acceleration(u);
}

double Route::distance_at(double u) const {
  const int n = static_cast<int>(arc_.size()) - 1;
  const double x = std::clamp(u, 0.0, 1.0) * n;
  const int i = std::min(static_cast<int>(x), n - 1);
  const double h = 1.0 / n;
  const double a = i * h, du = (x - i) * h;
  // Gauss–Legendre over the partial interval [a, u].
  const double mid = a + du / 2, g = std::sqrt(0.6) / 2;
  return arc_[i] +
         du *
             (5 * glm::length(derivative(mid - g * du)) + 8 * glm::length(derivative(mid)) +
              5 * glm::length(derivative(mid + g * du))) /
             18;
}

double Route::u_at_distance_searched(double s) const {
  if (s <= 0) return 0;
  if (s >= length()) return 1;
  const auto it = std::lower_bound(arc_.begin(), arc_.end(), s);
  const int i = std::max(1, static_cast<int>(it - arc_.begin()));
  const int n = static_cast<int>(arc_.size()) - 1;
  const double span = arc_[i] - arc_[i - 1];
  double u = (i - 1 + (span > 0 ? (s - arc_[i - 1]) / span : 0)) / n;
  // One Newton step on s(u) − s = 0 refines the linear guess.
  const double speed = glm::length(derivative(u));
  if (speed > 1e-12) u = std::clamp(u - (distance_at(u) - s) / speed, (i - 1.0) / n, double(i) / n);
  return u;
}

}  // namespace wingbeat::motion
