#include "motion/route.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wingbeat::motion {
namespace {

// Points per cell where build_inverse checks the interpolant (interior ones:
// f = 1/4, 1/2, 3/4). Between exact nodes the quintic's error is smooth and
// largest mid-cell; tests/route_test.cpp checks 1000 points a route. Session
// 6's table (RouteTables::split_cells false) checked 7 against 1e-11.
constexpr int kInverseChecks = 4, kOldInverseChecks = 8;

bool finite(const glm::dvec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

}  // namespace

// RouteTables' defaults: inverse cells fine enough that the quintic's error
// (~h⁶) stays near the searched inverse's own (1e-12 of the route).
Route::Route(std::vector<glm::dvec3> points, const RouteTables& tables)
    : points_(std::move(points)), split_cells_(tables.split_cells) {
  // The arc length of each table interval (arc_over).
  const int n = segment_count() * std::max(1, tables.arc_samples);
  arc_.assign(n + 1, 0.0);
  const double h = 1.0 / n;
  for (int i = 0; i < n; ++i) arc_[i + 1] = arc_[i] + arc_over(i * h, h);
  length_ = arc_.back();
  build_inverse(std::max(1, tables.inverse_cells));
}

// u and its first two derivatives in s at one node: du/ds = 1/|P′|,
// d²u/ds² = −(P′·P″)/|P′|⁴ as −curl·du⁴ (curl = P′·P″). A vanishing tangent
// leaves du NaN.
struct Route::InverseNode {
  double u, du, curl;
};

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// How deep a cell whose polynomial does not hold is halved.
constexpr int kHalvings = 2;

// The interpolant within 5e-12 of u at its checks (a few 1e-12 on smooth
// routes), so that between them it stays within 1e-11.
constexpr double kInverseTolerance = 5e-12, kOldInverseTolerance = 1e-11;

double horner(const double (&c)[6], double f) {
  return c[0] + f * (c[1] + f * (c[2] + f * (c[3] + f * (c[4] + f * c[5]))));
}

}  // namespace

// The quintic Hermite interpolant of u(s) on [offset·w, (offset + 1)·w],
// w = width_m, in its local f, kept where it holds against the searched
// inverse at the checks (else kSearchCell).
Route::InverseCell Route::inverse_cell(const InverseNode& a, const InverseNode& b, double offset,
                                       double width_m) const {
  const double h = width_m;
  // Per end u, and du/ds, d²u/ds² times h and h² (the local f's derivatives).
  const auto scaled = [h](const InverseNode& n) {
    return glm::dvec3(n.u, h * n.du, -h * h * n.curl * n.du * n.du * n.du * n.du);
  };
  const glm::dvec3 p = scaled(a), q = scaled(b);
  InverseCell c;
  // p(f) = Σ c_i f^i with p, p′, p″ matching the ends at f = 0 and 1.
  c.c[0] = p.x, c.c[1] = p.y, c.c[2] = 0.5 * p.z;
  const double ea = q.x - (c.c[0] + c.c[1] + c.c[2]);
  const double eb = q.y - (c.c[1] + 2 * c.c[2]);
  const double ec = q.z - 2 * c.c[2];
  c.c[3] = 10 * ea - 4 * eb + 0.5 * ec;
  c.c[4] = -15 * ea + 7 * eb - ec;
  c.c[5] = 6 * ea - 3 * eb + 0.5 * ec;
  // A NaN end propagates into c[5] by itself.
  if (split_cells_) {
    // Checked forwards: the arc length at the interpolant's u misses s by
    // ds, so u misses the searched inverse (the root of distance_at(u) = s)
    // by ds·du/ds, du/ds within 0.1 % of the larger end's on a cell. One
    // arc length a check (3 points) against the search's two Newton steps (8).
    const double du = std::max(a.du, b.du);
    for (int j = 1; j < kInverseChecks && !std::isnan(c.c[5]); ++j) {
      const double f = double(j) / kInverseChecks;
      if (!(std::abs(distance_at(horner(c.c, f)) - (offset + f) * h) * du <= kInverseTolerance))
        c.c[5] = kNaN;
    }
    return std::isnan(c.c[5]) ? kSearchCell : c;
  }
  int interval = 1;
  for (int j = 1; j < kOldInverseChecks && !std::isnan(c.c[5]); ++j) {
    const double f = double(j) / kOldInverseChecks, s = (offset + f) * h;
    while (interval < static_cast<int>(arc_.size()) - 1 && arc_[interval] < s) ++interval;
    if (!(std::abs(horner(c.c, f) - u_searched_in(interval, s)) <= kOldInverseTolerance))
      c.c[5] = kNaN;
  }
  return std::isnan(c.c[5]) ? kSearchCell : c;
}

// The node at u from the route's P′ and P″ there.
Route::InverseNode Route::inverse_node(double u, const glm::dvec3& d1, const glm::dvec3& d2) {
  const double speed = glm::length(d1);  // ds/du
  return speed > 1e-9 ? InverseNode{u, 1 / speed, glm::dot(d1, d2)} : InverseNode{u, kNaN, kNaN};
}

// The interpolant on [start_m, start_m + width_m] from node a to node b;
// where it does not hold, two halves (up to `halvings` deep), each cutting
// the quintic's error about 64-fold.
Route::InverseCell Route::fit(const InverseNode& a, const InverseNode& b, double start_m,
                              double width_m, int halvings) {
  const InverseCell c = inverse_cell(a, b, start_m / width_m, width_m);
  if (!std::isnan(c.c[5]) || halvings == 0 || std::isnan(a.du) || std::isnan(b.du)) return c;
  const double u = u_at_distance_searched(start_m + 0.5 * width_m);
  const InverseNode mid = inverse_node(u, derivative(u), second_derivative(u));
  return split(a, b, start_m, width_m, 0.5, mid, mid, halvings - 1);
}

// Two pieces either side of the local f `at`, whose node is `before` on its
// left and `after` on its right (they differ at a segment join, where P″
// jumps), appended to inverse_; returns the cell that points at them.
Route::InverseCell Route::split(const InverseNode& a, const InverseNode& b, double start_m,
                                double width_m, double at, const InverseNode& before,
                                const InverseNode& after, int halvings) {
  if (!(at > 0 && at < 1)) return kSearchCell;
  const size_t i = inverse_.size();
  inverse_.resize(i + 2);
  const InverseCell left = fit(a, before, start_m, at * width_m, halvings);
  const InverseCell right = fit(after, b, start_m + at * width_m, (1 - at) * width_m, halvings);
  inverse_[i] = left;
  inverse_[i + 1] = right;
  InverseCell head = kSearchCell;
  head.c[kJoinF] = at;
  head.c[kPieceIndex] = static_cast<double>(i);
  head.c[kLeftScale] = 1 / at;
  head.c[kRightScale] = 1 / (1 - at);
  return head;
}

// Cell k (node a to node b) holds segment join `join` (u = join / n): split
// there, each piece with the join's P′ and P″ as the segment on its side
// ends or begins.
Route::InverseCell Route::split_at_join(size_t k, const InverseNode& a, const InverseNode& b,
                                        int join) {
  const int n = segment_count();
  const double s_join = arc_[static_cast<size_t>(join) * (arc_.size() - 1) / n];
  const glm::dvec3* l = &points_[3 * (join - 1)];
  const glm::dvec3* r = &points_[3 * join];
  const double dn = 3.0 * n, ddn = 6.0 * n * n, u = double(join) / n;
  const double s0 = static_cast<double>(k) * inverse_step_;
  return split(a, b, s0, inverse_step_, (s_join - s0) * inverse_scale_,
               inverse_node(u, dn * (l[3] - l[2]), ddn * (l[3] - 2.0 * l[2] + l[1])),
               inverse_node(u, dn * (r[1] - r[0]), ddn * (r[2] - 2.0 * r[1] + r[0])), kHalvings);
}

void Route::build_inverse(int cells_per_segment) {
  const int segments = segment_count();
  const int n = segments * cells_per_segment;
  const double total = length();
  inverse_step_ = total > 0 ? total / n : 1;
  inverse_scale_ = 1 / inverse_step_;
  const double h = inverse_step_;
  // The nodes k·h, searched in order (the arc interval only grows).
  thread_local std::vector<InverseNode> node;  // scratch: a flock builds 100 000 routes
  node.resize(static_cast<size_t>(n) + 1);
  int interval = 1;
  for (int k = 0; k <= n; ++k) {
    const double s = k * h;
    while (interval < static_cast<int>(arc_.size()) - 1 && arc_[interval] < s) ++interval;
    const double u = k == n ? 1.0 : k == 0 ? 0.0 : u_searched_in(interval, s);
    node[k] = inverse_node(u, derivative(u), second_derivative(u));
  }
  cells_ = static_cast<size_t>(n);
  // Built in scratch kept per thread, where split cells append their pieces,
  // then stored at its exact size: one allocation a route and no copies as
  // it grows (a flock builds 100 000 routes).
  thread_local std::vector<InverseCell> work;
  work.assign(cells_, InverseCell{});
  inverse_.swap(work);
  // The segment joins' arc lengths, in order: a cell holding exactly one is
  // split there; one holding more (segments shorter than a cell) searches.
  const size_t per_segment = (arc_.size() - 1) / static_cast<size_t>(segments);
  int join = 1;
  for (int k = 0; k < n; ++k) {
    const double end = (k + 1) * h;
    int first = join;
    while (join < segments && arc_[static_cast<size_t>(join) * per_segment] < end) ++join;
    // Joins at or before the cell's start belong to an earlier cell.
    while (first < join && !(arc_[static_cast<size_t>(first) * per_segment] > k * h)) ++first;
    const InverseCell c = !split_cells_ ? inverse_cell(node[k], node[k + 1], k, h)
                          : join - first == 1
                              ? split_at_join(static_cast<size_t>(k), node[k], node[k + 1], first)
                          : join - first > 1 ? kSearchCell
                                             : fit(node[k], node[k + 1], k * h, h, kHalvings);
    inverse_[k] = c;
  }
  work.assign(inverse_.begin(), inverse_.end());
  inverse_.swap(work);
}

bool Route::on_fast_path(double s) const {
  double f = 0;
  return s <= 0 || s >= length() || cell_at(s, f) != nullptr;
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

Route Route::through_waypoints(const std::vector<glm::dvec3>& w, const RouteTables& tables) {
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
  return from_control_points(std::move(b), tables);
}

Route Route::make(RouteKind kind, std::vector<glm::dvec3> points, const RouteTables& tables) {
  return kind == RouteKind::Bezier ? from_control_points(std::move(points), tables)
                                   : through_waypoints(points, tables);
}

// ∫|P′(u)| du over [a, a + du], inside one table interval: 3-point
// Gauss–Legendre, exact to well below the 0.5 % frame-distance tolerance of
// natural timing.
double Route::arc_over(double a, double du) const {
  const double mid = a + du / 2, g = std::sqrt(0.6) / 2;
  return du *
         (5 * glm::length(derivative(mid - g * du)) + 8 * glm::length(derivative(mid)) +
          5 * glm::length(derivative(mid + g * du))) /
         18;
}

double Route::distance_at(double u) const {
  const int n = static_cast<int>(arc_.size()) - 1;
  const double x = std::clamp(u, 0.0, 1.0) * n;
  const int i = std::min(static_cast<int>(x), n - 1);
  const double h = 1.0 / n;
  return arc_[i] + arc_over(i * h, (x - i) * h);
}

double Route::u_at_distance_searched(double s) const {
  if (s <= 0) return 0;
  if (s >= length()) return 1;
  const auto it = std::lower_bound(arc_.begin(), arc_.end(), s);
  return u_searched_in(std::max(1, static_cast<int>(it - arc_.begin())), s);
}

double Route::u_searched_in(int i, double s) const {
  if (s <= 0) return 0;
  if (s >= length()) return 1;
  const int n = static_cast<int>(arc_.size()) - 1;
  const double span = arc_[i] - arc_[i - 1];
  double u = (i - 1 + (span > 0 ? (s - arc_[i - 1]) / span : 0)) / n;
  // Two Newton steps on s(u) − s = 0 refine the linear guess to the arc
  // table's own inverse (within 1e-15 of u; one step, session 6's, left up
  // to 8e-11 on a flock's routes, more than the table's tolerance).
  for (int step = 0; step < (split_cells_ ? 2 : 1); ++step) {
    const double speed = glm::length(derivative(u));
    if (!(speed > 1e-12)) break;
    u = std::clamp(u - (distance_at(u) - s) / speed, (i - 1.0) / n, double(i) / n);
  }
  return u;
}

}  // namespace wingbeat::motion
