#include "flock/placement.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <unordered_map>

namespace wingbeat::flock {
namespace {

// Random sequential addition jams near 38 % of the volume for spheres; a
// bird that misses this many times is in a flock that is too dense.
constexpr int kTries = 1000;

std::uint64_t cell_key(const glm::dvec3& p, double inverse_cell) {
  const auto c = [&](double v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inverse_cell)) +
                                      (1 << 20)) &
           0x1fffff;
  };
  return c(p.x) << 42 | c(p.y) << 21 | c(p.z);
}

}  // namespace

std::optional<PlacementFailure> place_in_spread(std::span<const double> spacing,
                                                const glm::dvec3& spread, const Random& random,
                                                std::vector<glm::dvec3>& offsets) {
  const std::size_t n = spacing.size();
  offsets.assign(n, glm::dvec3(0));
  if (n == 0) return std::nullopt;
  const double largest = *std::max_element(spacing.begin(), spacing.end());
  // Two birds conflict when closer than the mean of their spacings, at most
  // `largest`: a grid of that edge finds every conflict in 27 cells.
  const double cell = largest, inverse_cell = 1 / cell;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  grid.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    bool placed = false;
    for (int t = 0; t < kTries && !placed; ++t) {
      const auto channel = static_cast<std::uint64_t>(3 * t);
      const glm::dvec3 p{spread.x * (2 * random(i, channel) - 1),
                         spread.y * (2 * random(i, channel + 1) - 1),
                         spread.z * (2 * random(i, channel + 2) - 1)};
      bool free = true;
      for (int dx = -1; dx <= 1 && free; ++dx)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dz = -1; dz <= 1 && free; ++dz) {
            const auto it = grid.find(cell_key(p + cell * glm::dvec3(dx, dy, dz), inverse_cell));
            if (it == grid.end()) continue;
            for (std::uint32_t j : it->second) {
              const double need = 0.5 * (spacing[i] + spacing[j]);
              if (glm::length(p - offsets[j]) < need) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      offsets[i] = p;
      grid[cell_key(p, inverse_cell)].push_back(static_cast<std::uint32_t>(i));
      placed = true;
    }
    if (!placed) {
      PlacementFailure f;
      f.bird = i;
      f.tries = kTries;
      for (double s : spacing) f.needed_m3 += s * s * s;
      const double mean = f.needed_m3 > 0 ? std::cbrt(f.needed_m3 / static_cast<double>(n)) : 0;
      f.available_m3 = (2 * spread.x + mean) * (2 * spread.y + mean) * (2 * spread.z + mean);
      return f;
    }
  }
  return std::nullopt;
}

std::vector<glm::dvec3> place_in_v(std::size_t count, double lateral, double back) {
  std::vector<glm::dvec3> places(count, glm::dvec3(0));
  for (std::size_t k = 1; k < count; ++k) {
    const double rank = static_cast<double>((k + 1) / 2);
    const double side = k % 2 == 1 ? 1.0 : -1.0;
    places[k] = {side * rank * lateral, 0, -rank * back};
  }
  return places;
}

}  // namespace wingbeat::flock
