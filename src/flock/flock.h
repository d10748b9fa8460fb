// Flocks that fly as flocks (docs/flocks.md): every bird steers by its k
// nearest neighbours (separation, alignment, cohesion; Reynolds 1987, with
// Ballerini et al. 2008's topological neighbours) and towards its own place
// around the flock's base route, at its own constant speed and within its
// species' turn and climb limits. The simulation runs at a fixed step of its own, not
// the clip's frame rate; its positions become each bird's own route, which
// motion::plan flies like any other.
#pragma once

#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "motion/route.h"

namespace wingbeat::flock {

struct FlockBird {
  double span_m = 1;
  double speed_mps = 10;      // constant: the natural model flies a route at one speed
  double max_turn_rad_s = 1;  // heading change per second at most (coordinated turn at max bank)
  // The steepest climb its body takes (the natural model's max_climb): no
  // step, steered or pushed, climbs more steeply. Dives are not limited.
  double max_climb_rad = 1.5707963267948966;
  // The bird's place around the path in the path's frame: x along its left
  // normal, y along its up, z along the path (ahead > 0), metres.
  glm::dvec3 place{0};
};

struct FlockParams {
  int neighbours = 7;          // topological neighbours (Ballerini et al. 2008: 6–7)
  double min_spacing = 1.0;    // bodies at least this many mean spans apart
  double duration_s = 4;       // simulated time; the routes reach at least this far
  double route_step_s = 0.25;  // time between the route's nodes
  double alignment = 3.0;      // the alignment rule's weight (0: off, for the tests)
};

struct FlockRoutes {
  // Per bird: Bézier control points (3n+1) through its simulated positions,
  // one node every route_step_s with the simulated velocity as tangent.
  std::vector<std::vector<glm::dvec3>> control_points;
  // Per bird: the speed at which flying its route at constant speed takes
  // the simulated time from node to node (route length / duration).
  std::vector<double> speed_mps;
  double duration_s = 0;  // time of the last node
};

// The spacing the simulation keeps between birds i and j, metres: a margin
// above what the record must show, for the route's smoothing between nodes.
double kept_spacing(const FlockParams& params, double span_a, double span_b);

// `progress(done, total)` is called once per simulation step.
FlockRoutes simulate(const motion::Route& base, std::span<const FlockBird> birds,
                     const FlockParams& params, const std::function<void(int, int)>& progress = {});

}  // namespace wingbeat::flock
