// Where each bird starts: random places in the flock's spread that keep the
// spacing (random sequential addition), or a V formation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <optional>
#include <span>
#include <vector>

namespace wingbeat::flock {

// A uniform random number in [0, 1) for (bird, channel): the caller's seeded
// hash, so that placement is the same on every machine.
using Random = std::function<double(std::uint64_t bird, std::uint64_t channel)>;

// What a flock too dense for its spread reports.
struct PlacementFailure {
  std::size_t bird = 0;     // the first bird that found no place
  int tries = 0;            // places tried for it
  double needed_m3 = 0;     // Σ (kept spacing)³ over all birds
  double available_m3 = 0;  // the spread's box, grown by one spacing
};

// Offsets within ±spread per axis, every pair at least spacing(i, j) apart.
// Fails when a bird finds no such place in `tries` random ones.
std::optional<PlacementFailure> place_in_spread(std::span<const double> spacing_of_bird,
                                                const glm::dvec3& spread, const Random& random,
                                                std::vector<glm::dvec3>& offsets);

// A V (geese): bird 0 at the apex, then alternately to the left and right,
// each rank `lateral` metres further out and `back` metres further behind.
// Offsets in the path frame (x left, y up, z ahead).
std::vector<glm::dvec3> place_in_v(std::size_t count, double lateral, double back);

}  // namespace wingbeat::flock
