#include "flock/neighbour_lists.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <utility>

namespace wingbeat::flock {
namespace {

// Birds a task takes (and a chunk of lists holds).
constexpr std::size_t kChunk = 256;
// A block's edge in the search's grid cells, about one search's reach: the
// ball a bird's answer reaches then lies in its block and the 26 around it,
// whose boxes of moves are merged once per search. No more blocks than birds.
constexpr double kBlockCells = 2;
// Far above the rounding of distances between birds a few hundred metres
// from the origin (1e-13 m), far below any spacing.
constexpr double kSlack = 1e-6;
// The lists are made again when more than this share of the birds could
// not use theirs: each of those then needs a full search anyway.
constexpr double kRebuildShare = 1.0 / 8;
// The grid that makes the lists: cells of this share of the mean reach.
constexpr double kListCell = 1;

}  // namespace

NeighbourLists::NeighbourLists(int k, std::vector<double> radius, double skin,
                               std::span<const std::uint32_t> tie_key)
    : k_(static_cast<std::size_t>(std::max(k, 0))),
      radius_(std::move(radius)),
      skin_(skin),
      tie_key_(tie_key) {
  for (const double r : radius_) largest_radius_ = std::max(largest_radius_, r);
}

void NeighbourLists::search(std::span<const glm::dvec3> positions, double cell,
                            const Found& found) {
  const std::size_t n = positions.size();
  stale_.assign(n, 1);
  std::size_t stale = n;
  if (made_at_.size() == n) {
    measure_blocks(positions, cell);
    stale = answer_stale(positions, found);
  }
  // The first search has no k-th distances to size the lists by: it
  // searches the grid, and the next one makes the lists.
  if (static_cast<double>(stale) > kRebuildShare * static_cast<double>(n) && kth_.size() == n) {
    rebuild(positions);
    measure_blocks(positions, cell);  // every bird's move is 0 now
    stale = answer_stale(positions, found);
  }
  if (stale == 0) return;
  kth_.resize(n);
  const NeighbourGrid grid(positions, cell, tie_key_);
  const auto order = grid.order();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kChunk), [&](const auto& r) {
    std::vector<Neighbour> nearest, close;
    for (std::size_t slot = r.begin(); slot < r.end(); ++slot) {
      const std::uint32_t i = order[slot];
      if (!stale_[i]) continue;
      grid.k_nearest_and_close(i, static_cast<int>(k_), largest_radius_, nearest, close);
      told(i, nearest);
      found(i, nearest, close);
    }
  });
  counts_.from_grid += static_cast<long long>(stale);
}

void NeighbourLists::told(std::uint32_t i, const std::vector<Neighbour>& nearest) {
  kth_[i] = nearest.size() == k_ && k_ > 0 ? std::sqrt(nearest.back().distance2) : 0;
}

std::size_t NeighbourLists::answer_stale(std::span<const glm::dvec3> positions,
                                         const Found& found) {
  std::atomic<std::size_t> missed = 0, answered = 0;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, order_.size(), kChunk), [&](const auto& r) {
    std::vector<Neighbour> nearest, close;
    std::size_t no = 0, yes = 0;
    for (std::size_t slot = r.begin(); slot < r.end(); ++slot) {
      const std::uint32_t i = order_[slot];
      if (!stale_[i]) continue;
      if (answer_from_list(i, positions, nearest, close)) {
        stale_[i] = 0;
        told(i, nearest);
        found(i, nearest, close);
        ++yes;
      } else {
        ++no;
      }
    }
    missed += no;
    answered += yes;
  });
  counts_.from_lists += static_cast<long long>(answered.load());
  return missed;
}

// Every bird's list: the birds within its last k-th distance (or its close
// radius) and the skin, its k nearest first.
void NeighbourLists::rebuild(std::span<const glm::dvec3> positions) {
  const std::size_t n = positions.size();
  made_at_.assign(positions.begin(), positions.end());
  reach_.resize(n);
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i) {
    reach_[i] = std::max(kth_[i], radius_[i]) + skin_;
    mean += reach_[i];
  }
  mean /= static_cast<double>(std::max<std::size_t>(n, 1));
  const NeighbourGrid grid(positions, kListCell * mean);
  order_.assign(grid.order().begin(), grid.order().end());
  list_.resize(n);
  chunks_.resize((n + kChunk - 1) / kChunk);
  tbb::parallel_for(std::size_t{0}, chunks_.size(), [&](std::size_t c) {
    std::vector<Neighbour> within;
    std::vector<std::uint32_t>& entries = chunks_[c];
    entries.clear();
    const std::size_t first = c * kChunk, last = std::min(n, first + kChunk);
    std::vector<std::size_t> begin(last - first + 1);
    for (std::size_t slot = first; slot < last; ++slot) {
      const std::uint32_t i = order_[slot];
      begin[slot - first] = entries.size();
      if (!grid.within(i, reach_[i], within)) {
        reach_[i] = -1;
        continue;
      }
      // The k nearest first: later answers then rarely insert past them.
      if (within.size() > k_)
        std::nth_element(
            within.begin(), within.begin() + static_cast<std::ptrdiff_t>(k_), within.end(),
            [](const Neighbour& a, const Neighbour& b) { return a.distance2 < b.distance2; });
      for (const Neighbour& nb : within) entries.push_back(nb.index);
    }
    begin.back() = entries.size();
    for (std::size_t slot = first; slot < last; ++slot) {
      const std::size_t b = begin[slot - first], e = begin[slot - first + 1];
      list_[order_[slot]] = std::span<const std::uint32_t>(entries.data() + b, e - b);
    }
  });
  ++counts_.rebuilds;
  for (const auto& c : chunks_) counts_.entries += static_cast<long long>(c.size());
}

void NeighbourLists::measure_blocks(std::span<const glm::dvec3> positions, double cell) {
  const std::size_t n = positions.size();
  // (Minima and maxima: the same in any order, so with any thread count.)
  using Box = std::pair<glm::dvec3, glm::dvec3>;
  const auto merge = [](const Box& a, const Box& b) {
    return Box{glm::min(a.first, b.first), glm::max(a.second, b.second)};
  };
  const Box box = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 4096),
      Box{n > 0 ? positions[0] : glm::dvec3(0), n > 0 ? positions[0] : glm::dvec3(0)},
      [&](const auto& r, Box b) {
        for (std::size_t j = r.begin(); j < r.end(); ++j)
          b = merge(b, {positions[j], positions[j]});
        return b;
      },
      merge);
  const glm::dvec3 extent = box.second - box.first;
  // The cell the grid of these positions would have, whose kMaxRings limit
  // the lists' answers must keep to.
  grid_cell_ = NeighbourGrid::widened_cell(extent, n, cell);
  double block = kBlockCells * cell;
  const double most = static_cast<double>(n) + 64;
  for (;;) {
    double blocks = 1;
    for (int a = 0; a < 3; ++a) blocks *= std::floor(extent[a] / block) + 1;
    if (blocks <= most) break;
    block *= std::max(1.01, std::cbrt(blocks / most));
  }
  block_ = block;
  inverse_block_ = 1 / block;
  block_origin_ = box.first;
  for (int a = 0; a < 3; ++a) block_dims_[a] = static_cast<int>(std::floor(extent[a] / block)) + 1;
  const std::size_t count =
      static_cast<std::size_t>(block_dims_[0]) * block_dims_[1] * block_dims_[2];
  // Each thread's boxes of its birds' moves, then merged.
  tbb::enumerable_thread_specific<std::vector<Block>> mine(count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
    std::vector<Block>& blocks = mine.local();
    for (std::size_t slot = r.begin(); slot < r.end(); ++slot) {
      const std::uint32_t j = order_[slot];  // the lists' order: a few blocks at a time
      std::size_t b = 0;
      for (int a = 0; a < 3; ++a) {
        const double x = std::floor((positions[j][a] - block_origin_[a]) * inverse_block_);
        b = b * static_cast<std::size_t>(block_dims_[a]) +
            static_cast<std::size_t>(std::clamp(x, 0.0, block_dims_[a] - 1.0));
      }
      const glm::dvec3 moved = positions[j] - made_at_[j];
      blocks[b].lo = glm::min(blocks[b].lo, moved), blocks[b].hi = glm::max(blocks[b].hi, moved);
    }
  });
  blocks_.assign(count, {});
  for (const std::vector<Block>& blocks : mine)
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t b) {
      blocks_[b].lo = glm::min(blocks_[b].lo, blocks[b].lo);
      blocks_[b].hi = glm::max(blocks_[b].hi, blocks[b].hi);
    });
  // Each block's box grown over its 26 neighbours: one axis at a time.
  around_ = blocks_;
  std::vector<Block> was(count);
  const std::array<std::size_t, 3> stride{static_cast<std::size_t>(block_dims_[1]) * block_dims_[2],
                                          static_cast<std::size_t>(block_dims_[2]), 1};
  for (int a = 0; a < 3; ++a) {
    was.swap(around_);
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t b) {
      Block grown = was[b];
      const int at = static_cast<int>(b / stride[a] % static_cast<std::size_t>(block_dims_[a]));
      if (at > 0)
        grown.lo = glm::min(grown.lo, was[b - stride[a]].lo),
        grown.hi = glm::max(grown.hi, was[b - stride[a]].hi);
      if (at + 1 < block_dims_[a])
        grown.lo = glm::min(grown.lo, was[b + stride[a]].lo),
        grown.hi = glm::max(grown.hi, was[b + stride[a]].hi);
      around_[b] = grown;
    });
  }
}

// The most bird i and any bird now within d of it can have moved apart
// since the lists were made: the farthest corner of the box of moves of the
// blocks the ball of radius d touches (all within one block of bird i's
// own when d is at most a block).
double NeighbourLists::drift_bound(std::uint32_t i, const glm::dvec3& p, double d) const {
  const glm::dvec3 moved = p - made_at_[i];
  // A little wider than d: the blocks of every bird within d, rounding and all.
  const double wide = d * (1 + 1e-12) + 1e-9;
  const auto block_of = [&](int a, double x) {
    const double b = std::floor((x - block_origin_[a]) * inverse_block_);
    return static_cast<int>(std::clamp(b, 0.0, block_dims_[a] - 1.0));
  };
  const auto index = [&](int x, int y, int z) {
    return (static_cast<std::size_t>(x) * block_dims_[1] + static_cast<std::size_t>(y)) *
               block_dims_[2] +
           static_cast<std::size_t>(z);
  };
  const auto far2 = [&](const Block& b) {
    if (b.lo.x > b.hi.x) return 0.0;  // no bird
    const glm::dvec3 far = glm::max(glm::abs(moved - b.lo), glm::abs(moved - b.hi));
    return glm::dot(far, far);
  };
  double bound2 = 0;
  if (wide <= block_) {
    bound2 = far2(around_[index(block_of(0, p.x), block_of(1, p.y), block_of(2, p.z))]);
  } else {
    std::array<int, 3> lo, hi;
    for (int a = 0; a < 3; ++a) lo[a] = block_of(a, p[a] - wide), hi[a] = block_of(a, p[a] + wide);
    for (int x = lo[0]; x <= hi[0]; ++x)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int z = lo[2]; z <= hi[2]; ++z)
          bound2 = std::max(bound2, far2(blocks_[index(x, y, z)]));
  }
  return std::sqrt(bound2) * (1 + 1e-12);
}

bool NeighbourLists::answer_from_list(std::uint32_t i, std::span<const glm::dvec3> positions,
                                      std::vector<Neighbour>& nearest,
                                      std::vector<Neighbour>& close) const {
  if (reach_[i] < 0) return false;
  close.clear();
  nearest.resize(k_);
  const auto key = [&](std::uint32_t j) { return tie_key_.empty() ? j : tie_key_[j]; };
  const auto before = [&](const Neighbour& a, const Neighbour& b) {
    return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && key(a.index) < key(b.index));
  };
  // The same arithmetic as the grid's, so the same bits.
  const glm::dvec3 p = positions[i];
  const double radius2 = radius_[i] * radius_[i];
  std::size_t have = 0;
  for (const std::uint32_t j : list_[i]) {
    const glm::dvec3 d = positions[j] - p;
    const Neighbour nb{d.x * d.x + d.y * d.y + d.z * d.z, j};
    if (nb.distance2 < radius2) close.push_back(nb);
    if (k_ == 0 || (have == k_ && !before(nb, nearest[k_ - 1]))) continue;
    // Insertion into the short sorted list: the list holds the k nearest
    // of its making first, so later birds rarely get in.
    std::size_t m = have < k_ ? have++ : k_ - 1;
    for (; m > 0 && before(nb, nearest[m - 1]); --m) nearest[m] = nearest[m - 1];
    nearest[m] = nb;
  }
  if (have < k_) return false;
  const double d = std::max(k_ > 0 ? std::sqrt(nearest.back().distance2) : 0.0, radius_[i]);
  // The grid stops at kMaxRings cells: beyond, its answer is not the true one.
  if (d > NeighbourGrid::kMaxRings * grid_cell_) return false;
  return d + drift_bound(i, p, d) + kSlack < reach_[i];
}

}  // namespace wingbeat::flock
