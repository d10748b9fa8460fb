#include "scene/flock_behaviour.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "flock/flock.h"
#include "flock/placement.h"
#include "scene/hash_random.h"

namespace wingbeat::scene::detail {
namespace {

// The route's nodes: every quarter second, fewer when the flock's routes
// would pass the scene's 4,000,000 route points.
constexpr double kRouteStep = 0.25;
constexpr double kMaxFlockPoints = 4'000'000;
// Bird-steps of simulation a scene may ask for: 100,000 birds for 12.5 s.
constexpr double kMaxBirdSteps = 5e7;
constexpr double kStepsPerSecond = 40;  // flock::simulate's fixed step
// Placement channels start here, above those of the offset expansion.
constexpr std::uint64_t kPlacementChannel = 1000;
// A simulated route's segment is 0.25–0.5 s of nearly straight flight, a few
// metres: 8 arc-length samples (3-point Gauss–Legendre each) and 4 inverse
// cells hold its length to far below a millimetre (going from 16 and 8 moved
// the record by at most 1e-8 m), against 256 and 128 for an authored segment:
// 3.6 KB a bird instead of 8.2 KB, which a 100 000-bird flock's memory shows.
constexpr motion::RouteTables kSimulatedRouteTables{8, 4};
// The birds' own samples of their routes (mode decisions; bank, climb and
// power tables over the clip and a second either side) in all: at 1/240 s,
// 100 000 birds of a 4 s clip would hold 1.1 GB in each table and spend
// 2 × 1441 route samples a bird. Past this, a flock's birds sample every
// 2, 5, 10, 20, … × 1/240 s (so that 24 fps frames stay on the knots); the
// nodes are 0.25 s apart and the bank is averaged over ±0.25 s.
constexpr double kMaxFlockTableSamples = 2e7;

double table_step(std::size_t birds, double duration_s) {
  const double samples_at_finest = static_cast<double>(birds) * (duration_s + 2) * 240;
  for (int scale = 1; scale < 1000; scale *= 10)
    for (int m : {1, 2, 5})
      if (samples_at_finest / (m * scale) <= kMaxFlockTableSamples)
        return m * scale == 1 ? 0.0 : m * scale / 240.0;  // 0: the default 1/240 s
  return 1000 / 240.0;
}

std::string metres(double v) {
  return format_number(std::round(v * 100) / 100) + " m";
}

}  // namespace

void fly_as_flock(const TableReader& t, const RouteInput& route, const FlockBehaviourInput& in,
                  std::vector<motion::FlightDesc>& birds,
                  const std::function<void(int, int)>& progress) {
  const std::size_t n = birds.size();
  const double bird_steps = static_cast<double>(n) * in.duration_s * kStepsPerSecond;
  if (bird_steps > kMaxBirdSteps) {
    t.fail("count", std::to_string(n) + " birds flying " + format_number(in.duration_s) +
                        " s are more than " + format_number(kMaxBirdSteps / kStepsPerSecond) +
                        " bird-seconds of flock simulation; shorten the clip or use "
                        "behaviour = \"offset\"");
  }
  flock::FlockParams params;
  params.neighbours = in.neighbours;
  params.min_spacing = in.min_spacing;
  params.duration_s = in.duration_s;
  const double nodes_allowed = std::floor((kMaxFlockPoints / static_cast<double>(n) - 1) / 3);
  params.route_step_s = std::max(kRouteStep, in.duration_s / std::max(1.0, nodes_allowed));

  std::vector<flock::FlockBird> flock(n);
  double largest_span = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const motion::FlightDesc& b = birds[i];
    flock[i].span_m = b.species.span_m;
    flock[i].speed_mps = b.speed_mps;
    // A coordinated turn at the species' largest bank: ω = g·tan(φ_max)/v.
    flock[i].max_turn_rad_s = motion::kGravity * std::tan(b.species.max_bank_rad) / b.speed_mps;
    if (b.species.max_climb_rad > 0) flock[i].max_climb_rad = b.species.max_climb_rad;
    largest_span = std::max(largest_span, b.species.span_m);
  }

  // Session 6's inverse table, bit for bit: the steering turns any change
  // in the base route's last bits into centimetres (RouteTables::split_cells).
  motion::RouteTables base_tables;
  base_tables.split_cells = false;
  const motion::Route base = motion::Route::make(route.kind, route.points, base_tables);
  if (in.formation == Formation::V) {
    // A wingspan (times min_spacing and the kept margin) out, half of it
    // back per rank: a goose's place behind and beside the one ahead.
    const double k = flock::kept_spacing(params, largest_span, largest_span);
    const auto places = flock::place_in_v(n, k, 0.5 * k);
    for (std::size_t i = 0; i < n; ++i) flock[i].place = places[i];
  } else {
    std::vector<double> spacing(n);
    for (std::size_t i = 0; i < n; ++i)
      spacing[i] = flock::kept_spacing(params, flock[i].span_m, flock[i].span_m);
    std::vector<glm::dvec3> offsets;
    const auto failure = flock::place_in_spread(
        spacing, in.spread,
        [&](std::uint64_t bird, std::uint64_t channel) {
          return unit_random(in.seed, bird, kPlacementChannel + channel);
        },
        offsets);
    if (failure) {
      const auto [lo, hi] = std::minmax_element(spacing.begin(), spacing.end());
      const std::string key = t.has("spread") ? "spread" : "count";
      t.fail(key, "too dense: " + std::to_string(n) + " birds kept " + metres(*lo) +
                      (*hi > *lo ? " to " + metres(*hi) : std::string()) + " apart (min_spacing " +
                      format_number(in.min_spacing) + " spans, with a 1.25 margin) need about " +
                      format_number(std::round(failure->needed_m3)) + " m³ but spread [" +
                      format_number(in.spread.x) + ", " + format_number(in.spread.y) + ", " +
                      format_number(in.spread.z) + "] holds " +
                      format_number(std::round(failure->available_m3)) + " m³; bird " +
                      std::to_string(failure->bird) + " found no place in " +
                      std::to_string(failure->tries) +
                      " tries. Widen spread, or lower count or min_spacing");
    }
    // The spread is in world axes at the route's start; the places ride
    // with the path's frame from there on.
    glm::dvec3 start, tangent;
    base.position_and_derivative(0, start, tangent);
    const glm::dvec3 T = glm::normalize(tangent);
    glm::dvec3 N = glm::cross(glm::dvec3(0, 1, 0), T);
    N = glm::length(N) > 1e-9 ? glm::normalize(N) : glm::dvec3(1, 0, 0);
    const glm::dvec3 U = glm::cross(T, N);
    for (std::size_t i = 0; i < n; ++i) {
      flock[i].place = {glm::dot(offsets[i], N), glm::dot(offsets[i], U), glm::dot(offsets[i], T)};
    }
  }

  flock::FlockRoutes routes = flock::simulate(base, flock, params, progress);
  motion::RouteTables tables = kSimulatedRouteTables;
  tables.sample_step_s = table_step(n, in.duration_s);
  for (std::size_t i = 0; i < n; ++i) {
    birds[i].route_kind = motion::RouteKind::Bezier;
    birds[i].route_points = std::move(routes.control_points[i]);
    birds[i].route_tables = tables;
    birds[i].speed_mps = routes.speed_mps[i];
  }
}

}  // namespace wingbeat::scene::detail
