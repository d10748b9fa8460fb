// A dense uniform grid over bird positions for the flock's neighbour queries:
// built in O(n) (a counting sort of the birds by cell, their positions copied
// in that order so that a query reads contiguous memory), each query visits a
// few cells. The answers depend on positions and bird indices only, never on
// the cell size or the order threads ask in, so a step is the same with any
// thread count.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace wingbeat::flock {

struct Neighbour {
  double distance2;
  std::uint32_t index;
};

// Nearest first, ties by index: the one order every query answers in.
inline bool nearer(const Neighbour& a, const Neighbour& b) {
  return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.index < b.index);
}

class NeighbourGrid {
 public:
  // `cell`: the wanted edge of a grid cell, metres; the grid widens it when
  // the flock's box would need more than about 8 cells a bird. `tie_key`,
  // when given, breaks equal distances instead of the index (a caller that
  // numbers its birds in its own order keeps the ties of the original one).
  NeighbourGrid(std::span<const glm::dvec3> positions, double cell,
                std::span<const std::uint32_t> tie_key = {});

  // The k birds nearest bird i (not i itself), nearest first, ties by index
  // (by tie_key where given);
  // fewer when fewer lie within kMaxRings cells of it. `out` is reused.
  void k_nearest(std::uint32_t i, int k, std::vector<Neighbour>& out) const;

  // k_nearest, and in the same sweep every bird j ≠ i closer than `radius`
  // (up to kMaxRings cells) into `close`, in the order the cells hold them.
  void k_nearest_and_close(std::uint32_t i, int k, double radius, std::vector<Neighbour>& nearest,
                           std::vector<Neighbour>& close) const;

  // Every bird j ≠ i nearer than `reach`, into `out` in no order: the
  // birds a neighbour list keeps (neighbour_lists.h). False when the reach
  // is more than kMaxRings cells (then nothing is looked at).
  bool within(std::uint32_t i, double reach, std::vector<Neighbour>& out) const;

  // The edge a grid over n birds in a box of this extent gives its cells
  // when `cell` is wanted: at most about kCellsPerBird cells a bird.
  static double widened_cell(const glm::dvec3& extent, std::size_t n, double cell);

  double cell() const { return cell_; }
  // The birds in cell order: asking in this order keeps queries local.
  std::span<const std::uint32_t> order() const { return order_; }

  // Far enough for any sensible flock (the simulation's cells are about half
  // the flock's mean k-th distance): beyond it a bird has fewer neighbours.
  static constexpr int kMaxRings = 12;

 private:
  using Cell = std::array<int, 3>;
  Cell cell_of(const glm::dvec3& p) const;
  // Visits the shell of cells at Chebyshev distance r around c; false when
  // the shell lies wholly outside the grid.
  template <class F>
  bool shell(const Cell& c, int r, F&& f) const;
  // The squared distance from p to the box of cells x, y, z0..z1.
  double box_distance2(const glm::dvec3& p, int x, int y, int z0, int z1) const;

  double cell_ = 1, inverse_cell_ = 1;
  glm::dvec3 origin_{0};
  Cell dims_{1, 1, 1};
  std::vector<std::uint32_t> start_;  // per cell: its first slot in order_; one more at the end
  std::vector<std::uint32_t> order_;  // bird indices sorted by (cell, index)
  std::vector<glm::dvec3> sorted_;    // positions in order_'s order
  std::vector<std::uint32_t> slot_;   // bird → its slot in order_
  std::span<const std::uint32_t> tie_key_;
};

}  // namespace wingbeat::flock
