#include "flock/neighbour_grid.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>

namespace wingbeat::flock {
namespace {

// Cells a bird at most (plus a few for tiny flocks): a flock with a far
// outlier gets wider cells instead of a mostly empty grid.
constexpr double kCellsPerBird = 8, kMinCells = 64;

}  // namespace

NeighbourGrid::NeighbourGrid(std::span<const glm::dvec3> positions, double cell,
                             std::span<const std::uint32_t> tie_key)
    : tie_key_(tie_key) {
  const auto n = static_cast<std::uint32_t>(positions.size());
  glm::dvec3 lo(0), hi(0);
  if (n > 0) lo = hi = positions[0];
  for (const glm::dvec3& p : positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  origin_ = lo;
  const glm::dvec3 extent = hi - lo;
  cell_ = widened_cell(extent, n, cell);
  inverse_cell_ = 1 / cell_;
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>(std::floor(extent[a] / cell_)) + 1;

  // Counting sort by cell; birds of one cell stay in index order.
  const auto cells = static_cast<std::size_t>(dims_[0]) * static_cast<std::size_t>(dims_[1]) *
                     static_cast<std::size_t>(dims_[2]);
  std::vector<std::uint32_t> cell_of_bird(n);
  start_.assign(cells + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    const Cell c = cell_of(positions[i]);
    cell_of_bird[i] = static_cast<std::uint32_t>(
        (static_cast<std::size_t>(c[0]) * static_cast<std::size_t>(dims_[1]) +
         static_cast<std::size_t>(c[1])) *
            static_cast<std::size_t>(dims_[2]) +
        static_cast<std::size_t>(c[2]));
    ++start_[cell_of_bird[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  order_.resize(n);
  sorted_.resize(n);
  slot_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t s = fill[cell_of_bird[i]]++;
    order_[s] = i;
    sorted_[s] = positions[i];
    slot_[i] = s;
  }
}

double NeighbourGrid::widened_cell(const glm::dvec3& extent, std::size_t n, double cell) {
  for (;;) {
    double cells = 1;
    for (int a = 0; a < 3; ++a) cells *= std::floor(extent[a] / cell) + 1;
    const double most = kCellsPerBird * static_cast<double>(n) + kMinCells;
    if (cells <= most) return cell;
    cell *= std::max(1.01, std::cbrt(cells / most));
  }
}

NeighbourGrid::Cell NeighbourGrid::cell_of(const glm::dvec3& p) const {
  Cell c;
  for (int a = 0; a < 3; ++a) {
    const double x = std::floor((p[a] - origin_[a]) * inverse_cell_);
    c[a] = static_cast<int>(std::clamp(x, 0.0, static_cast<double>(dims_[a] - 1)));
  }
  return c;
}

double NeighbourGrid::box_distance2(const glm::dvec3& p, int x, int y, int z0, int z1) const {
  const auto gap = [&](int a, int lo, int hi) {
    const double below = origin_[a] + lo * cell_ - p[a],
                 above = p[a] - origin_[a] - (hi + 1) * cell_;
    const double g = std::max({below, above, 0.0});
    return g * g;
  };
  return gap(0, x, x) + gap(1, y, y) + gap(2, z0, z1);
}

template <class F>
bool NeighbourGrid::shell(const Cell& c, int r, F&& f) const {
  const auto lo = [&](int a) { return std::max(0, c[a] - r); };
  const auto hi = [&](int a) { return std::min(dims_[a] - 1, c[a] + r); };
  bool inside = false;
  const auto row = [&](int x, int y, int z0, int z1) {
    const std::size_t base = (static_cast<std::size_t>(x) * static_cast<std::size_t>(dims_[1]) +
                              static_cast<std::size_t>(y)) *
                             static_cast<std::size_t>(dims_[2]);
    f(x, y, z0, z1, start_[base + static_cast<std::size_t>(z0)],
      start_[base + static_cast<std::size_t>(z1) + 1]);
    inside = true;
  };
  for (int x = lo(0); x <= hi(0); ++x)
    for (int y = lo(1); y <= hi(1); ++y) {
      if (std::abs(x - c[0]) == r || std::abs(y - c[1]) == r) {
        row(x, y, lo(2), hi(2));  // on a face of the shell: the whole row of cells
      } else {
        if (c[2] - r >= 0) row(x, y, c[2] - r, c[2] - r);  // only the row's two ends
        if (r > 0 && c[2] + r < dims_[2]) row(x, y, c[2] + r, c[2] + r);
      }
    }
  // No cell of the shell in the grid: every cell lies nearer, all are seen.
  return inside;
}

void NeighbourGrid::k_nearest(std::uint32_t i, int k, std::vector<Neighbour>& out) const {
  std::vector<Neighbour> none;
  k_nearest_and_close(i, k, 0, out, none);
}

void NeighbourGrid::k_nearest_and_close(std::uint32_t i, int k, double radius,
                                        std::vector<Neighbour>& nearest,
                                        std::vector<Neighbour>& close) const {
  nearest.clear();
  close.clear();
  const auto size = static_cast<std::size_t>(std::max(k, 0));
  const auto key = [&](std::uint32_t j) { return tie_key_.empty() ? j : tie_key_[j]; };
  const auto before = [&](const Neighbour& a, const Neighbour& b) {
    return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && key(a.index) < key(b.index));
  };
  const glm::dvec3 p = sorted_[slot_[i]];
  const Cell c = cell_of(p);
  const double radius2 = radius * radius;
  for (int r = 0; r <= kMaxRings; ++r) {
    const bool more =
        shell(c, r, [&](int x, int y, int z0, int z1, std::uint32_t begin, std::uint32_t end) {
          // Cells beyond both the close radius and the k-th so far hold no answer.
          const double bound2 = std::max(
              radius2, size > 0 && nearest.size() == size ? nearest.back().distance2 : 1e300);
          if (begin == end || box_distance2(p, x, y, z0, z1) > bound2) return;
          for (std::uint32_t s = begin; s < end; ++s) {
            const std::uint32_t j = order_[s];
            if (j == i) continue;
            const glm::dvec3 d = sorted_[s] - p;
            const Neighbour nb{d.x * d.x + d.y * d.y + d.z * d.z, j};
            if (nb.distance2 < radius2) close.push_back(nb);
            if (size == 0 || (nearest.size() == size && !before(nb, nearest.back()))) continue;
            // Insertion into the short sorted list (k is about 7).
            if (nearest.size() == size) nearest.pop_back();
            nearest.insert(std::upper_bound(nearest.begin(), nearest.end(), nb, before), nb);
          }
        });
    if (!more) return;
    // Every bird of shell r + 1 is at least r cells from bird i: done when
    // the k-th and the close radius lie within that.
    const double reach = r * cell_;
    if (radius <= reach && nearest.size() == size &&
        (size == 0 || nearest.back().distance2 <= reach * reach))
      return;
  }
}

bool NeighbourGrid::within(std::uint32_t i, double reach, std::vector<Neighbour>& out) const {
  out.clear();
  const double rings = std::ceil(reach * inverse_cell_);
  if (!(rings <= kMaxRings)) return false;
  const int m = static_cast<int>(rings);
  const glm::dvec3 p = sorted_[slot_[i]];
  const Cell c = cell_of(p);
  const double reach2 = reach * reach;
  // The squared gap from p along axis a to cell x's slab.
  const auto gap2 = [&](int a, int x) {
    const double g =
        std::max({origin_[a] + x * cell_ - p[a], p[a] - origin_[a] - (x + 1) * cell_, 0.0});
    return g * g;
  };
  for (int x = std::max(0, c[0] - m); x <= std::min(dims_[0] - 1, c[0] + m); ++x) {
    const double gx = gap2(0, x);
    if (gx >= reach2) continue;
    for (int y = std::max(0, c[1] - m); y <= std::min(dims_[1] - 1, c[1] + m); ++y) {
      const double gxy = gx + gap2(1, y);
      if (gxy >= reach2) continue;
      // The row's cells that the ball reaches at this gap.
      const double half = std::sqrt(reach2 - gxy);
      const auto z_of = [&](double z) {
        return static_cast<int>(std::clamp(std::floor((z - origin_[2]) * inverse_cell_), 0.0,
                                           static_cast<double>(dims_[2] - 1)));
      };
      const int z0 = std::max(c[2] - m, z_of(p.z - half)),
                z1 = std::min(c[2] + m, z_of(p.z + half));
      if (z0 > z1) continue;
      const std::size_t base = (static_cast<std::size_t>(x) * static_cast<std::size_t>(dims_[1]) +
                                static_cast<std::size_t>(y)) *
                               static_cast<std::size_t>(dims_[2]);
      const std::uint32_t end = start_[base + static_cast<std::size_t>(z1) + 1];
      for (std::uint32_t s = start_[base + static_cast<std::size_t>(z0)]; s < end; ++s) {
        const glm::dvec3 d = sorted_[s] - p;
        const double d2 = d.x * d.x + d.y * d.y + d.z * d.z;
        if (d2 < reach2 && order_[s] != i) out.push_back({d2, order_[s]});
      }
    }
  }
  return true;
}

}  // namespace wingbeat::flock
