// Neighbour lists kept between the flock's searches (Verlet 1967's lists, as
// in molecular dynamics): each bird keeps every bird within its k-th
// neighbour's distance (or the close radius) plus a skin, and the next
// searches look only at those while that is provably enough. The answers
// are exactly NeighbourGrid::k_nearest_and_close's on the same positions,
// so the flock's records do not change; only the work does.
//
// Why a list stays exact: a bird j left out was at least the list's reach R
// from bird i when the list was made. Since then the two moved by Δi and
// Δj, so now they are at least R − |Δi − Δj| apart. Every bird now within D
// of bird i (D: the list's k-th distance now, or its close radius) lies in
// one of the blocks (a coarse grid) that the ball of radius D touches, and
// those blocks' birds' moves Δ all lie in one box. So when D plus the
// distance from Δi to that box's farthest corner is below R, no bird left
// out is within D: the list's k nearest and close birds are the true ones.
// (When the grid itself would answer short, beyond kMaxRings cells, or too
// few birds are listed, the bird searches the grid.)
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "flock/neighbour_grid.h"

namespace wingbeat::flock {

class NeighbourLists {
 public:
  // k neighbours, and for bird i every bird closer than radius[i]; `skin`:
  // how much farther a list reaches, metres; `tie_key` as NeighbourGrid's.
  NeighbourLists(int k, std::vector<double> radius, double skin,
                 std::span<const std::uint32_t> tie_key);

  // Called once per bird, from any thread, with its k nearest (nearest
  // first) and its close birds (in no set order; the callee may change it):
  // every bird within its radius, and perhaps some within the largest.
  using Found = std::function<void(std::uint32_t bird, const std::vector<Neighbour>& nearest,
                                   std::vector<Neighbour>& close)>;
  // Every bird's answer at `positions`: what a NeighbourGrid of `positions`
  // with cells of about `cell` gives.
  void search(std::span<const glm::dvec3> positions, double cell, const Found& found);

  // How the searches went: lists made, birds answered by their list, birds
  // searched in a grid, and the birds the lists held in all.
  struct Counts {
    long long rebuilds = 0, from_lists = 0, from_grid = 0, entries = 0;
  };
  const Counts& counts() const { return counts_; }

 private:
  // Each block's birds' moves since the lists were made lie in [lo, hi].
  struct Block {
    glm::dvec3 lo{1e300}, hi{-1e300};
  };
  void rebuild(std::span<const glm::dvec3> positions);
  void measure_blocks(std::span<const glm::dvec3> positions, double cell);
  // Answers the birds marked stale_ from their lists; counts the rest.
  std::size_t answer_stale(std::span<const glm::dvec3> positions, const Found& found);
  bool answer_from_list(std::uint32_t i, std::span<const glm::dvec3> positions,
                        std::vector<Neighbour>& nearest, std::vector<Neighbour>& close) const;
  double drift_bound(std::uint32_t i, const glm::dvec3& p, double d) const;
  void told(std::uint32_t i, const std::vector<Neighbour>& nearest);

  std::size_t k_;
  std::vector<double> radius_;
  double largest_radius_ = 0, skin_;
  std::span<const std::uint32_t> tie_key_;
  std::vector<double> kth_;           // per bird, its k-th distance at the last search
  std::vector<glm::dvec3> made_at_;   // every bird's position when the lists were made
  std::vector<std::uint32_t> order_;  // the birds in that grid's cell order
  std::vector<double> reach_;         // per bird, its list's reach; < 0: no list
  std::vector<std::vector<std::uint32_t>> chunks_;  // the lists' birds, a chunk of birds each
  std::vector<std::span<const std::uint32_t>> list_;
  std::vector<std::uint8_t> stale_;  // per bird: not answered yet in this search
  // This search's blocks, and the cell its grid would have.
  std::vector<Block> blocks_;
  std::vector<Block> around_;  // each block's with its 26 neighbours'
  double block_ = 1;
  glm::dvec3 block_origin_{0};
  double inverse_block_ = 1, grid_cell_ = 1;
  std::array<int, 3> block_dims_{1, 1, 1};
  Counts counts_;
};

}  // namespace wingbeat::flock
