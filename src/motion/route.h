// The flight route (paper §4.4, spec §4): a chain of cubic Béziers.
#pragma once

#include <algorithm>
#include <cmath>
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

// How finely a route's arc length is tabulated, per segment: samples of the
// arc-length table and cells of its inverse. The defaults suit a long
// authored segment; a flock's simulated routes (segments of a fraction of a
// second of nearly straight flight, 100 000 birds of them) need far fewer,
// and the inverse's check against the search keeps them as exact.
struct RouteTables {
  int arc_samples = 256;
  int inverse_cells = 128;
  // Seconds between the flight's own samples of the route (natural mode
  // decisions, the bank, climb and power tables); 0 = kModeStep (1/240 s).
  // A simulated route's nodes are a quarter second apart and its bank is
  // averaged over half a second, so a flock's birds sample it coarser.
  double sample_step_s = 0;
  // Whether the inverse is the exact one (the search two Newton steps deep,
  // cells split at segment joins and halved where their polynomial does not
  // hold: every lookup on a polynomial) or session 6's (one Newton step,
  // those cells searched), kept bit for bit for a flock's base route: its
  // steering simulation turns a change in the last bits into centimetres.
  bool split_cells = true;
};

class Route {
 public:
  // No route yet, holding nothing and answering no query until one is
  // assigned: a Flight about to be planned (a flock's 100 000 would each
  // build a stand-in only to free it).
  struct Unset {};
  explicit Route(Unset) {}

  // 4 control points (the paper's one cubic) or a chain of 3n+1 sharing ends.
  static Route from_control_points(std::vector<glm::dvec3> points, const RouteTables& tables = {});
  // A smooth curve through >= 2 waypoints (Catmull–Rom, as Bézier segments).
  static Route through_waypoints(const std::vector<glm::dvec3>& waypoints,
                                 const RouteTables& tables = {});
  static Route make(RouteKind kind, std::vector<glm::dvec3> points, const RouteTables& tables = {});

  int segment_count() const { return static_cast<int>((points_.size() - 1) / 3); }
  const std::vector<glm::dvec3>& control_points() const { return points_; }

  // u in [0, 1] over the whole chain, each segment an equal share (the
  // paper's uniform t). Values outside are clamped.
  // Inline: building the arc-length tables evaluates P′ a few thousand
  // times a route (a flock builds 100 000 routes).
  glm::dvec3 position(double u) const {
    double t;
    const glm::dvec3* b = segment_at(u, t);
    const double m = 1 - t;
    // eq. 4.6
    return m * m * m * b[0] + 3 * t * m * m * b[1] + 3 * t * t * m * b[2] + t * t * t * b[3];
  }
  glm::dvec3 velocity(double u) const {  // eq. 4.7: P'(t)/3 of the segment
    double t;
    const glm::dvec3* b = segment_at(u, t);
    const double m = 1 - t;
    return m * m * (b[1] - b[0]) + 2 * t * m * (b[2] - b[1]) + t * t * (b[3] - b[2]);
  }
  glm::dvec3 acceleration(double u) const {  // eq. 4.8: P''(t)/6 of the segment
    double t;
    const glm::dvec3* b = segment_at(u, t);
    return (1 - t) * (b[2] - 2.0 * b[1] + b[0]) + t * (b[3] - 2.0 * b[2] + b[1]);
  }
  glm::dvec3 derivative(double u) const {  // dP/du
    return 3.0 * segment_count() * velocity(u);
  }
  glm::dvec3 second_derivative(double u) const {  // d²P/du²
    const double n = segment_count();
    return 6.0 * n * n * acceleration(u);
  }
  // position(u) and derivative(u) to the bit, locating the segment once.
  void position_and_derivative(double u, glm::dvec3& position, glm::dvec3& derivative) const {
    double t;
    const glm::dvec3* b = segment_at(u, t);
    const double m = 1 - t;
    // eq. 4.6, and 3n times eq. 4.7
    position = m * m * m * b[0] + 3 * t * m * m * b[1] + 3 * t * t * m * b[2] + t * t * t * b[3];
    derivative = 3.0 * segment_count() *
                 (m * m * (b[1] - b[0]) + 2 * t * m * (b[2] - b[1]) + t * t * (b[3] - b[2]));
  }

  // The control points of the segment holding u, and its local t.
  const glm::dvec3* segment_at(double u, double& t) const {
    int s;
    locate(u, s, t);
    return &points_[3 * s];
  }

  // Arc length, from a table built once (natural timing).
  double length() const { return length_; }
  double distance_at(double u) const;
  double u_at_distance(double s) const {
    if (s <= 0) return 0;
    if (s >= length()) return 1;
    double f = 0;
    const InverseCell* c = cell_at(s, f);
    if (!c) [[unlikely]]
      return u_at_distance_searched(s);
    // The cell's quintic Hermite interpolant of u(s), in powers of f.
    const double u =
        c->c[0] + f * (c->c[1] + f * (c->c[2] + f * (c->c[3] + f * (c->c[4] + f * c->c[5]))));
    return std::clamp(u, 0.0, 1.0);
  }
  // The inverse cell u_at_distance(s) reads first, for the batched poses to
  // ask for its line ahead (pose_batch.cpp); no effect on any result.
  const void* inverse_cell_address(double s) const {
    const double x = std::clamp(s * inverse_scale_, 0.0, static_cast<double>(cells_ - 1));
    return &inverse_[static_cast<size_t>(x)];
  }
  // u_at_distance by search and Newton steps on the arc table: what the
  // inverse table is built from, checked against and falls back on.
  double u_at_distance_searched(double s) const;
  // Whether u_at_distance(s) reads a polynomial (no search).
  bool on_fast_path(double s) const;

 private:
  Route(std::vector<glm::dvec3> points, const RouteTables& tables);
  void locate(double u, int& segment, double& t) const {
    const int n = segment_count();
    const double x = std::clamp(u, 0.0, 1.0) * n;
    segment = std::min(static_cast<int>(x), n - 1);
    t = x - segment;
  }
  // u_at_distance_searched with the arc interval given (what
  // std::lower_bound finds for s, at least 1).
  double u_searched_in(int interval, double s) const;
  double arc_over(double a, double du) const;
  struct InverseNode;
  struct InverseCell;
  InverseCell inverse_cell(const InverseNode& a, const InverseNode& b, double offset,
                           double width_m) const;
  static InverseNode inverse_node(double u, const glm::dvec3& d1, const glm::dvec3& d2);
  InverseCell fit(const InverseNode& a, const InverseNode& b, double start_m, double width_m,
                  int halvings);
  InverseCell split(const InverseNode& a, const InverseNode& b, double start_m, double width_m,
                    double at, const InverseNode& before, const InverseNode& after, int halvings);
  InverseCell split_at_join(size_t k, const InverseNode& a, const InverseNode& b, int join);
  void build_inverse(int cells_per_segment);
  // Members in the order a pose reads them (points, inverse table, its
  // scale, the length), then the rest.
  std::vector<glm::dvec3> points_;
  // The inverse, u(s), on cells of inverse_step_ metres: per cell the
  // quintic Hermite interpolant of u, du/ds and d²u/ds² at its two ends, as
  // polynomial coefficients in the cell-local f. build_inverse keeps a cell
  // only where it matches the searched inverse within 1e-11 of u (a few
  // 1e-12 on smooth routes), from a table small enough to stay in cache (48
  // bytes a cell, 128 cells a segment). A cell holding one segment join is
  // split there into two pieces, stored after the cells_ whole ones (the
  // curvature jumps at a join, which no one polynomial follows), and so is
  // any other cell whose polynomial does not hold, in halves.
  struct InverseCell {
    double c[6];
  };
  // A split cell's coefficients (c[5] NaN): the split's f, the index of the
  // left piece (the right one follows it; < 0: search the whole cell), and
  // the pieces' 1/width in f.
  // A piece may be split again (in halves, where its polynomial does not hold).
  static constexpr int kJoinF = 0, kPieceIndex = 1, kLeftScale = 2, kRightScale = 3;
  static constexpr InverseCell kSearchCell{{__builtin_nan(""), -1.0, __builtin_nan(""),
                                            __builtin_nan(""), __builtin_nan(""),
                                            __builtin_nan("")}};
  // The polynomial cell (or split piece) holding distance s, in 0 < s <
  // length(), with f its cell-local f ∈ [0, 1]; nullptr where the inverse
  // searches. A NaN coefficient flags a cell that is not one polynomial: one
  // split at a segment join (where the curvature jumps) into two pieces, each
  // in its own local f, or (near a cusp or a vanishing tangent) one where no
  // interpolant holds.
  const InverseCell* cell_at(double s, double& f) const {
    const double x = s * inverse_scale_;
    const size_t k = std::min(static_cast<size_t>(x), cells_ - 1);
    const InverseCell* c = &inverse_[k];
    f = x - static_cast<double>(k);
    while (std::isnan(c->c[5])) [[unlikely]] {
        if (!(c->c[kPieceIndex] >= 0)) return nullptr;
        const bool right = f >= c->c[kJoinF];
        f = right ? (f - c->c[kJoinF]) * c->c[kRightScale] : f * c->c[kLeftScale];
        c = &inverse_[static_cast<size_t>(c->c[kPieceIndex]) + (right ? 1 : 0)];
      }
    return c;
  }
  std::vector<InverseCell> inverse_;
  size_t cells_ = 1;          // whole cells; the split cells' pieces follow
  double inverse_scale_ = 1;  // cells per metre
  double length_ = 0;         // arc_.back()
  std::vector<double> arc_;   // arc length at u = i / (arc_.size() - 1)
  double inverse_step_ = 1;   // metres per cell
  bool split_cells_ = true;   // RouteTables::split_cells
};

}  // namespace wingbeat::motion
