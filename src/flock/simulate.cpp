// The steering simulation of flock.h. Each step reads only the previous
// step's state and writes each bird's own next state, so the result does not
// depend on how the birds are split between threads.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "flock/base_path.h"
#include "flock/flock.h"
#include "flock/neighbour_grid.h"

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
// Steering weights (Reynolds 1987's three rules plus the pull to the place).
constexpr double kSeparationWeight = 3.0;
constexpr double kAlignmentWeight = 3.0;
constexpr double kCohesionWeight = 0.15;
constexpr double kPlaceWeight = 1.0;
// Jacobi passes that push birds apart which steering let come too close.
constexpr int kSpacingPasses = 2;

glm::dvec3 safe_normalize(const glm::dvec3& v, const glm::dvec3& fallback) {
  const double l = glm::length(v);
  return l > 1e-12 ? v / l : fallback;
}

// `from` turned towards `to` by at most `max_angle` radians (both unit).
glm::dvec3 turn_towards(const glm::dvec3& from, const glm::dvec3& to, double max_angle) {
  const double c = std::clamp(glm::dot(from, to), -1.0, 1.0);
  const double angle = std::acos(c);
  if (angle <= max_angle) return to;
  glm::dvec3 side = to - c * from;
  const double l = glm::length(side);
  // Opposite directions: turn about any axis across `from`.
  if (l < 1e-12)
    side = glm::cross(from, std::abs(from.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0));
  side = glm::normalize(side);
  return std::cos(max_angle) * from + std::sin(max_angle) * side;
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

struct State {
  std::vector<glm::dvec3> position, direction;
  std::vector<double> along;  // arc length of the nearest path point
};

}  // namespace

double kept_spacing(const FlockParams& params, double span_a, double span_b) {
  return kKeptMargin * params.min_spacing * 0.5 * (span_a + span_b);
}

FlockRoutes simulate(const motion::Route& base, std::span<const FlockBird> birds,
                     const FlockParams& params, const std::function<void(int, int)>& progress) {
  const BasePath path(base);
  const std::size_t n = birds.size();
  const auto steps_per_node =
      std::max(1, static_cast<int>(std::lround(params.route_step_s / kStep)));
  const double node_step = steps_per_node * kStep;
  const int nodes = std::max(1, static_cast<int>(std::ceil(params.duration_s / node_step - 1e-9)));
  const int steps = nodes * steps_per_node;

  double largest_span = 0, flock_speed = 0;
  for (const auto& b : birds) {
    largest_span = std::max(largest_span, b.span_m);
    flock_speed += b.speed_mps / static_cast<double>(n);
  }
  // Grid cells as large as the farthest separation reach, so that every
  // pair that separation or the spacing pass looks at is in 27 cells.
  const double cell =
      std::max(0.5, kSeparationRange * kept_spacing(params, largest_span, largest_span));

  State now, next;
  now.position.resize(n);
  now.direction.resize(n);
  now.along.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const PathFrame f = path.at(birds[i].place.z);
    now.position[i] = f.position + f.normal * birds[i].place.x + f.up * birds[i].place.y;
    now.direction[i] = f.tangent;
    now.along[i] = birds[i].place.z;
  }
  next = now;

  FlockRoutes out;
  out.control_points.assign(n, {});
  out.speed_mps.assign(n, 0);
  out.duration_s = nodes * node_step;
  // The route's nodes, one every node_step; made into Béziers at the end.
  std::vector<std::vector<glm::dvec3>> node_positions(n);
  for (auto& v : node_positions) v.reserve(static_cast<std::size_t>(nodes) + 1);
  const auto add_node = [&](const State& s) {
    for (std::size_t i = 0; i < n; ++i) node_positions[i].push_back(s.position[i]);
  };

  // Pushes birds apart that are closer than they keep (Jacobi passes).
  std::vector<glm::dvec3> push(n);
  const auto keep_apart = [&](State& s, const State* before, const NeighbourGrid& grid) {
    for (int pass = 0; pass < kSpacingPasses; ++pass) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const auto& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
          glm::dvec3 d(0);
          const auto ii = static_cast<std::uint32_t>(i);
          grid.within(ii, cell, [&](std::uint32_t j, double d2) {
            const double keep = kept_spacing(params, birds[i].span_m, birds[j].span_m);
            if (d2 >= keep * keep) return;
            const double dist = std::sqrt(d2);
            const glm::dvec3 away =
                dist > 1e-9 ? (s.position[i] - s.position[j]) / dist
                            : glm::dvec3(i < j ? -1 : 1, 0, 0);  // coincident: split by index
            d += 0.5 * (keep - dist) * away;
          });
          push[i] = d;
        }
      });
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const auto& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
          s.position[i] += push[i];
          if (!before) continue;
          // A push must not change the bird's speed, or its route's constant
          // speed timing would no longer meet the simulated times: keep the
          // step's length, take the push's change of direction. The heading
          // the bird steers by stays its own: pushes are not turns.
          const glm::dvec3 p0 = before->position[i];
          const glm::dvec3 dir = safe_normalize(s.position[i] - p0, s.direction[i]);
          s.position[i] = p0 + dir * (birds[i].speed_mps * kStep);
        }
      });
    }
  };

  {
    const NeighbourGrid grid(now.position, cell);
    keep_apart(now, nullptr, grid);
  }
  add_node(now);

  for (int step = 1; step <= steps; ++step) {
    const NeighbourGrid grid(now.position, cell);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const auto& r) {
      std::vector<Neighbour> nb;
      nb.reserve(static_cast<std::size_t>(params.neighbours) + 1);
      for (std::size_t i = r.begin(); i < r.end(); ++i) {
        const FlockBird& b = birds[i];
        const glm::dvec3 p = now.position[i], dir = now.direction[i];
        grid.k_nearest(static_cast<std::uint32_t>(i), params.neighbours, nb);
        glm::dvec3 separation(0), heading(0), centre(0);
        for (const Neighbour& m : nb) {
          const glm::dvec3 q = now.position[m.index];
          const double dist = std::sqrt(m.distance2);
          const double keep = kept_spacing(params, b.span_m, birds[m.index].span_m);
          const double reach = kSeparationRange * keep;
          if (dist < reach && dist > 1e-9) {
            // 0 at the reach, 1 at the kept spacing, growing inside it.
            separation += (p - q) / dist * ((reach - dist) / (reach - keep));
          }
          heading += now.direction[m.index];
          centre += q;
        }
        glm::dvec3 steer(0);
        if (!nb.empty()) {
          const double count = static_cast<double>(nb.size());
          steer += kSeparationWeight * separation;
          steer += kAlignmentWeight * safe_normalize(heading, dir);
          // Cohesion saturates at a span away, so it never outweighs the rest.
          const glm::dvec3 to_centre = centre / count - p;
          steer += kCohesionWeight * to_centre / std::max(glm::length(to_centre), b.span_m);
        }
        // The place: the bird's own offset across the path, at the path
        // point ahead of where it is now. Along the path no place is kept:
        // a bird's constant speed decides whether it drifts forward or back.
        const PathFrame ahead = path.at(now.along[i] + flock_speed * kLookAhead);
        const glm::dvec3 place = ahead.position + ahead.normal * b.place.x + ahead.up * b.place.y;
        steer += kPlaceWeight * safe_normalize(place - p, dir);

        const glm::dvec3 want = safe_normalize(steer, dir);
        const glm::dvec3 d = turn_towards(dir, want, b.max_turn_rad_s * kStep);
        next.direction[i] = d;
        next.position[i] = p + d * (b.speed_mps * kStep);
        next.along[i] = path.project(
            next.position[i], now.along[i] + glm::dot(d, ahead.tangent) * b.speed_mps * kStep);
      }
    });
    const NeighbourGrid moved(next.position, cell);
    keep_apart(next, &now, moved);
    std::swap(now, next);
    if (step % steps_per_node == 0) add_node(now);
    if (progress) progress(step, steps);
  }

  for (std::size_t i = 0; i < n; ++i) {
    // Catmull–Rom through the nodes (tangents from the neighbouring nodes,
    // one-sided at the ends), as Bézier segments: the tangents average out
    // the step-to-step pushes of the spacing passes.
    const auto& w = node_positions[i];
    auto& c = out.control_points[i];
    const std::size_t m = w.size();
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
    double length = 0;
    for (std::size_t k = 0; k + 3 < c.size(); k += 3) length += bezier_length(&c[k]);
    out.speed_mps[i] = length / out.duration_s;
  }
  return out;
}

}  // namespace wingbeat::flock
