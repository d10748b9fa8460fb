// The steering simulation of flock.h. Each step reads only the previous
// step's state and writes each bird's own next state, so the result does not
// depend on how the birds are split between threads.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <optional>

#include "flock/base_path.h"
#include "flock/flock.h"
#include "flock/neighbour_grid.h"
#include "flock/neighbour_lists.h"

namespace wingbeat::flock {
namespace {

// The fixed step, independent of the clip's frame rate: a gull at 12 m/s
// moves 0.3 m, a fifth of its span, and turns at most 1.4° per step.
constexpr double kStep = 1.0 / 40;
// The record must show min_spacing; the simulation keeps this much more, for
// what the route's cubic between nodes and the constant-speed timing change.
constexpr double kKeptMargin = 1.25;
// Separation acts from this many kept spacings in: only near the kept
// spacing, so that birds at their places (all that far apart) fly straight.
constexpr double kSeparationRange = 1.15;
// How far ahead along the path a bird aims at its place, seconds.
constexpr double kLookAhead = 1.0;
// Steering weights (Reynolds 1987's three rules plus the pull to the place;
// alignment's is FlockParams::alignment).
constexpr double kSeparationWeight = 3.0;
constexpr double kCohesionWeight = 0.15;
constexpr double kPlaceWeight = 1.0;
// Steps turn and climb at most this fraction of the species' limits: a
// margin, like the spacing's, for the route's cubic between nodes, which
// rounds the simulated corners a little more tightly than the steps flew.
constexpr double kLimitMargin = 0.85;
// Jacobi passes that push birds apart which steering let come too close.
constexpr int kSpacingPasses = 2;

glm::dvec3 safe_normalize(const glm::dvec3& v, const glm::dvec3& fallback) {
  const double l = glm::length(v);
  return l > 1e-12 ? v / l : fallback;
}

// `from` turned towards `to` by at most `max_angle` radians (both unit);
// `cos_max` is cos(max_angle).
glm::dvec3 turn_towards(const glm::dvec3& from, const glm::dvec3& to, double max_angle,
                        double cos_max) {
  const double c = std::clamp(glm::dot(from, to), -1.0, 1.0);
  // acos only where the cosines cannot tell: acos and cos are within an ulp
  // or two, so farther than 1e-9 from cos_max they decide as the angles do.
  if (max_angle >= 3.141592653589793 || c > cos_max + 1e-9) return to;
  if (c >= cos_max - 1e-9 && std::acos(c) <= max_angle) return to;
  glm::dvec3 side = to - c * from;
  const double l = glm::length(side);
  // Opposite directions: turn about any axis across `from`.
  if (l < 1e-12)
    side = glm::cross(from, std::abs(from.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0));
  side = glm::normalize(side);
  return cos_max * from + std::sin(max_angle) * side;
}

// The most a bird's direction turns in one step, radians.
double turn_per_step(const FlockBird& b) {
  return kLimitMargin * b.max_turn_rad_s * kStep;
}

// `d` (unit) climbing at most asin(sin_max): a steeper climb keeps its
// horizontal heading (or, straight up, `heading`'s) at the steepest climb.
glm::dvec3 limit_climb(const glm::dvec3& d, double sin_max, double cos_max,
                       const glm::dvec3& heading) {
  if (d.y <= sin_max) return d;
  glm::dvec3 level(d.x, 0, d.z);
  double l = glm::length(level);
  if (l < 1e-12) level = glm::dvec3(heading.x, 0, heading.z), l = glm::length(level);
  if (l < 1e-12) level = glm::dvec3(1, 0, 0), l = 1;
  return level * (cos_max / l) + glm::dvec3(0, sin_max, 0);
}

// Arc length of one cubic Bézier by 5-point Gauss–Legendre.
double bezier_length(const glm::dvec3* b) {
  static constexpr double x[5] = {0.0469100770306680, 0.2307653449471585, 0.5, 0.7692346550528415,
                                  0.9530899229693320};
  static constexpr double w[5] = {0.1184634425280945, 0.2393143352496832, 0.2844444444444444,
                                  0.2393143352496832, 0.1184634425280945};
  double sum = 0;
  for (int k = 0; k < 5; ++k) {
    const double t = x[k], m = 1 - t;
    const glm::dvec3 d =
        3.0 * (m * m * (b[1] - b[0]) + 2 * t * m * (b[2] - b[1]) + t * t * (b[3] - b[2]));
    sum += w[k] * glm::length(d);
  }
  return sum;
}

// The neighbours are found again every this many steps (0.05 s, below a
// starling's 0.08 s reaction time: Pomeroy and Heppner 1992); in between a
// bird steers by the same k birds at their new places.
constexpr int kNeighbourSteps = 2;
// The spacing passes look at no more than this many close birds per bird,
// the nearest ones: more could not all be at the kept spacing anyway.
constexpr std::size_t kMaxClose = 32;
// The grid's cells: this share of the farthest a search must reach (the
// flock's mean distance to the k-th neighbour, or the close radius), so that
// most searches end after two rings, 5³ cells of (0.55·reach)³: 21 reach³
// of birds read, against 59 reach³ for 3³ cells of 1.3 reach.
constexpr double kCellOverReach = 0.55;
// The neighbour lists reach this share of the close radius farther than a
// search must (neighbour_lists.h): birds drift apart by about 1.5 m/s, so
// a list serves a few tenths of a second of searches.
constexpr double kListSkin = 0.4;

struct State {
  std::vector<glm::dvec3> position, direction;
  std::vector<double> along;  // arc length of the nearest path point
};

// The Catmull–Rom curve through a bird's nodes (tangents from the
// neighbouring nodes, one-sided at the ends) as Bézier control points: the
// tangents average out the step-to-step pushes of the spacing passes.
std::vector<glm::dvec3> bezier_through(const std::vector<glm::dvec3>& w) {
  const std::size_t m = w.size();
  std::vector<glm::dvec3> c;
  c.reserve(3 * (m - 1) + 1);
  const auto tangent = [&](std::size_t k) {  // metres per node step
    if (k == 0) return w[1] - w[0];
    if (k + 1 == m) return w[m - 1] - w[m - 2];
    return 0.5 * (w[k + 1] - w[k - 1]);
  };
  c.push_back(w[0]);
  for (std::size_t k = 0; k + 1 < m; ++k) {
    c.push_back(w[k] + tangent(k) / 3.0);
    c.push_back(w[k + 1] - tangent(k + 1) / 3.0);
    c.push_back(w[k + 1]);
  }
  return c;
}

template <class F>
void for_each_bird(std::size_t n, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) f(i);
  });
}

class Simulation {
 public:
  Simulation(const motion::Route& base, std::span<const FlockBird> birds,
             const FlockParams& params);
  FlockRoutes run(const std::function<void(int, int)>& progress);

 private:
  void find_neighbours(const State& s);
  void store_neighbours(std::size_t i, const std::vector<Neighbour>& nearest,
                        std::vector<Neighbour>& close);
  void steer(std::size_t i);
  void keep_apart(State& s, const State* before);
  glm::dvec3 push_of(const State& s, std::size_t i) const;
  void add_node(const State& s);
  FlockRoutes routes() const;
  void renumber(std::span<const FlockBird> birds);
  // Whether simulation bird a comes before b in the caller's order.
  bool first(std::uint32_t a, std::uint32_t b) const { return orig_[a] < orig_[b]; }

  const BasePath path_;
  // The birds in the simulation's own order: by grid cell at the start, so
  // that flock-mates sit near each other in memory (at 100 000 birds the
  // steps read their neighbours' state from cache, not from RAM). orig_[i]
  // is bird i's number in the caller's order; every sum and every tie that
  // depends on an order follows that one, so the result is the same bits.
  std::vector<FlockBird> birds_;
  std::vector<std::uint32_t> orig_, rank_;  // simulation → caller, caller → simulation
  const FlockParams& params_;
  std::size_t n_, k_;
  int steps_per_node_ = 1, nodes_ = 1;
  double flock_speed_ = 0;
  double margin_ = 0;        // how much closer two birds can come until the next search
  double close_radius_ = 0;  // farther than this no pair comes within its spacing by then
  double mean_kth_ = 0;      // the flock's mean distance to the k-th neighbour
  State now_, next_;
  std::optional<NeighbourLists> lists_;  // made once orig_ is known (its tie key)
  std::vector<Neighbour> nearest_;       // k per bird, nearest first
  std::vector<std::uint32_t> nearest_count_;
  std::vector<std::uint32_t> close_;  // kMaxClose per bird, by index
  std::vector<std::uint32_t> close_count_;
  std::vector<double> kth_;
  std::vector<double> cos_turn_;               // per bird, the cosine of its largest turn in a step
  std::vector<double> sin_climb_, cos_climb_;  // per bird, of its steepest climb
  std::vector<double> span_;  // birds_[i].span_m, packed: the neighbours' are read often
  std::vector<glm::dvec3> push_;
  std::vector<std::vector<glm::dvec3>> node_positions_;
};

Simulation::Simulation(const motion::Route& base, std::span<const FlockBird> birds,
                       const FlockParams& params)
    : path_(base),
      params_(params),
      n_(birds.size()),
      k_(static_cast<std::size_t>(std::max(params.neighbours, 0))) {
  steps_per_node_ = std::max(1, static_cast<int>(std::lround(params.route_step_s / kStep)));
  const double node_step = steps_per_node_ * kStep;
  nodes_ = std::max(1, static_cast<int>(std::ceil(params.duration_s / node_step - 1e-9)));
  double largest_span = 0, fastest = 0;
  for (const auto& b : birds) {
    largest_span = std::max(largest_span, b.span_m);
    fastest = std::max(fastest, b.speed_mps);
    flock_speed_ += b.speed_mps / static_cast<double>(n_);
  }
  // Two birds close in by at most 2·v·Δt a step (pushes aside), for as
  // many steps as the close lists serve.
  const double keep = kept_spacing(params, largest_span, largest_span);
  margin_ = 2 * fastest * kStep * kNeighbourSteps;
  close_radius_ = std::max(kSeparationRange * keep, keep + margin_);
  for (State* s : {&now_, &next_}) {
    s->position.resize(n_);
    s->direction.resize(n_);
    s->along.resize(n_);
  }
  glm::dvec3 lo(1e300), hi(-1e300);
  for (std::size_t i = 0; i < n_; ++i) {
    const PathFrame f = path_.at(birds[i].place.z);
    now_.position[i] = f.position + f.normal * birds[i].place.x + f.up * birds[i].place.y;
    now_.direction[i] = f.tangent;
    now_.along[i] = birds[i].place.z;
    lo = glm::min(lo, now_.position[i]), hi = glm::max(hi, now_.position[i]);
  }
  // The first grid's cells from the flock's density: the radius of a ball
  // holding k birds. Later steps measure it.
  const glm::dvec3 box = hi - lo + close_radius_;
  mean_kth_ = std::cbrt(3.0 * static_cast<double>(k_ + 1) * box.x * box.y * box.z /
                        (4 * 3.14159265358979 * static_cast<double>(std::max<std::size_t>(n_, 1))));
  renumber(birds);
  cos_turn_.resize(n_);
  sin_climb_.resize(n_);
  cos_climb_.resize(n_);
  span_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    cos_turn_[i] = std::cos(turn_per_step(birds_[i]));
    sin_climb_[i] = std::sin(kLimitMargin * birds_[i].max_climb_rad);
    cos_climb_[i] = std::cos(kLimitMargin * birds_[i].max_climb_rad);
    span_[i] = birds_[i].span_m;
  }
  // Bird i's close birds are those within its spacing from the largest
  // bird and the margin: store_neighbours keeps no farther pair.
  std::vector<double> close(n_);
  for (std::size_t i = 0; i < n_; ++i)
    close[i] = kept_spacing(params, birds_[i].span_m, largest_span) + margin_;
  lists_.emplace(params.neighbours, std::move(close), kListSkin * close_radius_, orig_);
  next_ = now_;
  nearest_.resize(n_ * k_);
  nearest_count_.resize(n_);
  close_.resize(n_ * kMaxClose);
  close_count_.resize(n_);
  kth_.resize(n_);
  push_.resize(n_);
  node_positions_.resize(n_);
  for (auto& v : node_positions_) v.reserve(static_cast<std::size_t>(nodes_) + 1);
}

// Puts the birds (now_, still in the caller's order) in the order of the
// first search's grid cells.
void Simulation::renumber(std::span<const FlockBird> birds) {
  const NeighbourGrid grid(now_.position, kCellOverReach * std::max(close_radius_, mean_kth_));
  orig_.assign(grid.order().begin(), grid.order().end());
  rank_.resize(n_);
  birds_.resize(n_);
  State caller = now_;
  for (std::size_t i = 0; i < n_; ++i) {
    const std::uint32_t o = orig_[i];
    rank_[o] = static_cast<std::uint32_t>(i);
    birds_[i] = birds[o];
    now_.position[i] = caller.position[o];
    now_.direction[i] = caller.direction[o];
    now_.along[i] = caller.along[o];
  }
}

FlockRoutes Simulation::run(const std::function<void(int, int)>& progress) {
  find_neighbours(now_);
  keep_apart(now_, nullptr);
  add_node(now_);
  const int steps = nodes_ * steps_per_node_;
  for (int step = 1; step <= steps; ++step) {
    if ((step - 1) % kNeighbourSteps == 0) find_neighbours(now_);
    for_each_bird(n_, [&](std::size_t i) { steer(i); });
    keep_apart(next_, &now_);
    std::swap(now_, next_);
    if (step % steps_per_node_ == 0) add_node(now_);
    if (progress) progress(step, steps);
  }
  return routes();
}

// Every bird's k nearest and its close birds at `s`: what one grid of `s`
// answers, mostly from the lists kept since an earlier search. The answers
// do not depend on the cell size, which only makes them cheap.
void Simulation::find_neighbours(const State& s) {
  lists_->search(s.position, kCellOverReach * std::max(close_radius_, mean_kth_),
                 [&](std::uint32_t i, const std::vector<Neighbour>& nearest,
                     std::vector<Neighbour>& close) { store_neighbours(i, nearest, close); });
  double sum = 0;  // in the caller's bird order: the same sum with any thread count
  for (std::size_t o = 0; o < n_; ++o) sum += kth_[rank_[o]];
  if (n_ > 0 && sum > 0) mean_kth_ = sum / static_cast<double>(n_);
}

void Simulation::store_neighbours(std::size_t i, const std::vector<Neighbour>& nearest,
                                  std::vector<Neighbour>& close) {
  std::copy(nearest.begin(), nearest.end(), nearest_.begin() + static_cast<std::ptrdiff_t>(i * k_));
  nearest_count_[i] = static_cast<std::uint32_t>(nearest.size());
  kth_[i] = nearest.empty() ? 0 : std::sqrt(nearest.back().distance2);
  // Only the pairs that can come within their own spacing before the next
  // search (close_radius_ is that for the largest birds).
  std::erase_if(close, [&](const Neighbour& nb) {
    const double reach = kept_spacing(params_, span_[i], span_[nb.index]) + margin_;
    return nb.distance2 >= reach * reach;
  });
  if (close.size() > kMaxClose) {
    // Nearest first, ties by the caller's numbers.
    std::nth_element(close.begin(), close.begin() + kMaxClose, close.end(),
                     [&](const Neighbour& a, const Neighbour& b) {
                       return a.distance2 < b.distance2 ||
                              (a.distance2 == b.distance2 && first(a.index, b.index));
                     });
    close.resize(kMaxClose);
  }
  // In the caller's order, so that the pushes add up in one order whatever
  // the grid or the numbering.
  // (Sorted as caller's number and index in one word: the numbers differ.)
  std::array<std::uint64_t, kMaxClose> by_caller;
  for (std::size_t m = 0; m < close.size(); ++m)
    by_caller[m] = std::uint64_t{orig_[close[m].index]} << 32 | close[m].index;
  std::sort(by_caller.begin(), by_caller.begin() + static_cast<std::ptrdiff_t>(close.size()));
  for (std::size_t m = 0; m < close.size(); ++m)
    close_[i * kMaxClose + m] = static_cast<std::uint32_t>(by_caller[m]);
  close_count_[i] = static_cast<std::uint32_t>(close.size());
}

// One bird's step from now_ into next_ (Reynolds 1987's rules and the
// pull to its place), turning at most its species' rate.
void Simulation::steer(std::size_t i) {
  const FlockBird& b = birds_[i];
  const glm::dvec3 p = now_.position[i], dir = now_.direction[i];
  glm::dvec3 separation(0), heading(0), centre(0);
  const std::size_t count = nearest_count_[i];
  for (std::size_t m = 0; m < count; ++m) {
    const Neighbour& nb = nearest_[i * k_ + m];
    const glm::dvec3 q = now_.position[nb.index];
    const double dist = glm::length(p - q);
    const double keep = kept_spacing(params_, b.span_m, span_[nb.index]);
    const double reach = kSeparationRange * keep;
    if (dist < reach && dist > 1e-9) {
      // 0 at the reach, 1 at the kept spacing, growing inside it.
      separation += (p - q) / dist * ((reach - dist) / (reach - keep));
    }
    heading += now_.direction[nb.index];
    centre += q;
  }
  glm::dvec3 want(0);
  if (count > 0) {
    want += kSeparationWeight * separation;
    want += params_.alignment * safe_normalize(heading, dir);
    // Cohesion saturates at a span away, so it never outweighs the rest.
    const glm::dvec3 to_centre = centre / static_cast<double>(count) - p;
    want += kCohesionWeight * to_centre / std::max(glm::length(to_centre), b.span_m);
  }
  // The place: the bird's own offset across the path, at the path point
  // ahead of where it is now. Along the path no place is kept: a bird's
  // constant speed decides whether it drifts forward or back.
  const PathFrame ahead = path_.at(now_.along[i] + flock_speed_ * kLookAhead);
  const glm::dvec3 place = ahead.position + ahead.normal * b.place.x + ahead.up * b.place.y;
  want += kPlaceWeight * safe_normalize(place - p, dir);

  const glm::dvec3 d =
      limit_climb(turn_towards(dir, safe_normalize(want, dir), turn_per_step(b), cos_turn_[i]),
                  sin_climb_[i], cos_climb_[i], dir);
  next_.direction[i] = d;
  next_.position[i] = p + d * (b.speed_mps * kStep);
  next_.along[i] = path_.project(next_.position[i],
                                 now_.along[i] + glm::dot(d, ahead.tangent) * b.speed_mps * kStep);
}

// How far bird i moves away from the close birds nearer than they keep
// (half the overlap each; Jacobi: all read the same positions).
glm::dvec3 Simulation::push_of(const State& s, std::size_t i) const {
  glm::dvec3 d(0);
  const glm::dvec3 p = s.position[i];
  for (std::size_t m = 0; m < close_count_[i]; ++m) {
    const std::uint32_t j = close_[i * kMaxClose + m];
    const glm::dvec3 v = p - s.position[j];
    const double d2 = v.x * v.x + v.y * v.y + v.z * v.z;
    const double keep = kept_spacing(params_, span_[i], span_[j]);
    if (d2 >= keep * keep) continue;
    const double dist = std::sqrt(d2);
    // Coincident: split by the caller's numbers.
    const bool before = first(static_cast<std::uint32_t>(i), j);
    const glm::dvec3 away = dist > 1e-9 ? v / dist : glm::dvec3(before ? -1 : 1, 0, 0);
    d += 0.5 * (keep - dist) * away;
  }
  return d;
}

// Pushes birds apart that are closer than they keep (Jacobi passes).
void Simulation::keep_apart(State& s, const State* before) {
  for (int pass = 0; pass < kSpacingPasses; ++pass) {
    for_each_bird(n_, [&](std::size_t i) { push_[i] = push_of(s, i); });
    for_each_bird(n_, [&](std::size_t i) {
      s.position[i] += push_[i];
      if (!before) return;
      // A push must not change the bird's speed, or its route's constant
      // speed timing would no longer meet the simulated times: keep the
      // step's length, take the push's change of direction. The heading
      // the bird steers by stays its own: pushes are not turns.
      const glm::dvec3 p0 = before->position[i];
      // Nor make it climb more steeply than its species can.
      const glm::dvec3 dir = limit_climb(safe_normalize(s.position[i] - p0, s.direction[i]),
                                         sin_climb_[i], cos_climb_[i], s.direction[i]);
      s.position[i] = p0 + dir * (birds_[i].speed_mps * kStep);
    });
  }
}

void Simulation::add_node(const State& s) {
  for (std::size_t i = 0; i < n_; ++i) node_positions_[i].push_back(s.position[i]);
}

FlockRoutes Simulation::routes() const {
  FlockRoutes out;
  out.duration_s = nodes_ * steps_per_node_ * kStep;
  out.control_points.resize(n_);
  out.speed_mps.resize(n_);
  for_each_bird(n_, [&](std::size_t i) {
    const std::uint32_t o = orig_[i];  // the caller's number
    out.control_points[o] = bezier_through(node_positions_[i]);
    const auto& c = out.control_points[o];
    double length = 0;
    for (std::size_t k = 0; k + 3 < c.size(); k += 3) length += bezier_length(&c[k]);
    out.speed_mps[o] = length / out.duration_s;
  });
  return out;
}

}  // namespace

double kept_spacing(const FlockParams& params, double span_a, double span_b) {
  return kKeptMargin * params.min_spacing * 0.5 * (span_a + span_b);
}

FlockRoutes simulate(const motion::Route& base, std::span<const FlockBird> birds,
                     const FlockParams& params, const std::function<void(int, int)>& progress) {
  Simulation sim(base, birds, params);
  return sim.run(progress);
}

}  // namespace wingbeat::flock
