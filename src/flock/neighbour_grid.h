// A uniform grid over bird positions for the flock's neighbour queries: built
// in O(n log n) (one sort of cell keys), each query visits a few cells. The
// answers depend on positions and bird indices only, never on the order
// threads ask in, so a step is the same with any thread count.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace wingbeat::flock {

struct Neighbour {
  double distance2;
  std::uint32_t index;
};

class NeighbourGrid {
 public:
  // `cell`: the edge of a grid cell, metres; within() answers radii up to it.
  NeighbourGrid(std::span<const glm::dvec3> positions, double cell);

  // The k birds nearest bird i (not i itself), nearest first, ties by index;
  // fewer when fewer lie within kMaxRings cells of it. `out` is reused.
  void k_nearest(std::uint32_t i, int k, std::vector<Neighbour>& out) const;

  // Calls f(j, distance²) for every bird j ≠ i closer than radius ≤ cell.
  template <class F>
  void within(std::uint32_t i, double radius, F&& f) const {
    const glm::dvec3& p = positions_[i];
    const Key c = key_of(p);
    const double r2 = radius * radius;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          for (std::uint32_t j : cell_birds(pack(c.x + dx, c.y + dy, c.z + dz))) {
            if (j == i) continue;
            const glm::dvec3 d = positions_[j] - p;
            const double d2 = d.x * d.x + d.y * d.y + d.z * d.z;
            if (d2 < r2) f(j, d2);
          }
        }
  }

  // Far enough for any sensible flock: beyond it a bird has fewer neighbours.
  static constexpr int kMaxRings = 6;

 private:
  struct Key {
    std::int64_t x, y, z;
  };
  Key key_of(const glm::dvec3& p) const;
  static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z);
  std::span<const std::uint32_t> cell_birds(std::uint64_t key) const;

  std::span<const glm::dvec3> positions_;
  double inverse_cell_;
  std::vector<std::uint32_t> order_;  // bird indices sorted by (cell key, index)
  // Open-addressing table: cell key → [begin, end) in order_.
  struct Slot {
    std::uint64_t key = kEmpty;
    std::uint32_t begin = 0, end = 0;
  };
  static constexpr std::uint64_t kEmpty = ~0ULL;
  std::vector<Slot> slots_;
  std::uint64_t mask_ = 0;
};

}  // namespace wingbeat::flock
