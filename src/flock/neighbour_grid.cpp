#include "flock/neighbour_grid.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace wingbeat::flock {
namespace {

// 21 bits a coordinate, offset so that negative cells pack too: ±10⁶ cells,
// far more than the scene's ±10⁶ m at any cell edge of a metre or more.
constexpr std::int64_t kBias = 1 << 20;

std::uint64_t hash_key(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  return k ^ (k >> 33);
}

}  // namespace

std::uint64_t NeighbourGrid::pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  const auto c = [](std::int64_t v) {
    return static_cast<std::uint64_t>(std::clamp<std::int64_t>(v + kBias, 0, 2 * kBias - 1));
  };
  return c(x) << 42 | c(y) << 21 | c(z);
}

NeighbourGrid::Key NeighbourGrid::key_of(const glm::dvec3& p) const {
  return {static_cast<std::int64_t>(std::floor(p.x * inverse_cell_)),
          static_cast<std::int64_t>(std::floor(p.y * inverse_cell_)),
          static_cast<std::int64_t>(std::floor(p.z * inverse_cell_))};
}

NeighbourGrid::NeighbourGrid(std::span<const glm::dvec3> positions, double cell)
    : positions_(positions), inverse_cell_(1 / cell) {
  const auto n = static_cast<std::uint32_t>(positions.size());
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const Key k = key_of(positions[i]);
    keyed[i] = {pack(k.x, k.y, k.z), i};
  }
  std::sort(keyed.begin(), keyed.end());
  order_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) order_[i] = keyed[i].second;

  slots_.assign(std::bit_ceil(std::max<std::size_t>(2 * n, 16)), Slot{});
  mask_ = slots_.size() - 1;
  for (std::uint32_t b = 0; b < n;) {
    std::uint32_t e = b;
    while (e < n && keyed[e].first == keyed[b].first) ++e;
    std::uint64_t s = hash_key(keyed[b].first) & mask_;
    while (slots_[s].key != kEmpty) s = (s + 1) & mask_;
    slots_[s] = {keyed[b].first, b, e};
    b = e;
  }
}

std::span<const std::uint32_t> NeighbourGrid::cell_birds(std::uint64_t key) const {
  for (std::uint64_t s = hash_key(key) & mask_;; s = (s + 1) & mask_) {
    const Slot& slot = slots_[s];
    if (slot.key == key) return {order_.data() + slot.begin, slot.end - slot.begin};
    if (slot.key == kEmpty) return {};
  }
}

void NeighbourGrid::k_nearest(std::uint32_t i, int k, std::vector<Neighbour>& out) const {
  out.clear();
  if (k <= 0) return;
  const glm::dvec3& p = positions_[i];
  const Key c = key_of(p);
  const auto size = static_cast<std::size_t>(k);
  const auto before = [](const Neighbour& a, const Neighbour& b) {
    return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.index < b.index);
  };
  const double cell = 1 / inverse_cell_;
  for (int r = 0; r <= kMaxRings; ++r) {
    // The cells at Chebyshev distance r from bird i's cell: a shell.
    for (int dx = -r; dx <= r; ++dx)
      for (int dy = -r; dy <= r; ++dy)
        for (int dz = -r; dz <= r; ++dz) {
          if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;
          for (std::uint32_t j : cell_birds(pack(c.x + dx, c.y + dy, c.z + dz))) {
            if (j == i) continue;
            const glm::dvec3 d = positions_[j] - p;
            const Neighbour nb{d.x * d.x + d.y * d.y + d.z * d.z, j};
            if (out.size() == size && !before(nb, out.back())) continue;
            // Insertion into the short sorted list (k is about 7).
            if (out.size() == size) out.pop_back();
            out.insert(std::upper_bound(out.begin(), out.end(), nb, before), nb);
          }
        }
    // Every bird of shell r + 1 is at least r cells from bird i.
    const double reach = r * cell;
    if (out.size() == size && out.back().distance2 <= reach * reach) return;
  }
}

}  // namespace wingbeat::flock
