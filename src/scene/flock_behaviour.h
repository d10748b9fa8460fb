// [flock] behaviour = "flock": the birds' starting places, the steering
// simulation's routes, and the scene errors a too dense flock raises.
// Internal to the scene module; parse_flock.cpp reads the keys.
#pragma once

#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "motion/flight.h"
#include "scene/parse_parts.h"
#include "scene/toml_reader.h"

namespace wingbeat::scene::detail {

enum class Formation { Cloud, V };

struct FlockBehaviourInput {
  int neighbours = 7;
  double min_spacing = 1.0;
  Formation formation = Formation::Cloud;
  glm::dvec3 spread{2, 1, 2};
  std::uint64_t seed = 1;
  double duration_s = 0;  // how long the routes must reach (the clip's time plus a tail)
};

// Places the birds (each with species and speed already set in `birds`),
// simulates the flock along `route` and gives every bird its own route.
// `t` is the [flock] table, for errors.
void fly_as_flock(const TableReader& t, const RouteInput& route, const FlockBehaviourInput& in,
                  std::vector<motion::FlightDesc>& birds,
                  const std::function<void(int, int)>& progress);

}  // namespace wingbeat::scene::detail
