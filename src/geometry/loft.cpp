#include "geometry/loft.h"

#include <cassert>
#include <cmath>
#include <numbers>

namespace wingbeat::geometry {

void add_tube(MeshBuilder& b, std::span<const TubeRing> rings, const glm::vec3& back_pole,
              const glm::vec3& front_pole, int segments) {
  const uint32_t back = b.add_vertex(back_pole, {0, 0});
  std::vector<uint32_t> prev, cur;
  for (size_t r = 0; r < rings.size(); ++r) {
    const TubeRing& ring = rings[r];
    cur.clear();
    for (int j = 0; j < segments; ++j) {
      const float u = static_cast<float>(j) / static_cast<float>(segments);
      const double a = 2 * std::numbers::pi * u;
      const double e = 2.0 / ring.squareness;
      const double cx = std::copysign(std::pow(std::abs(std::cos(a)), e), std::cos(a));
      const double cy = std::copysign(std::pow(std::abs(std::sin(a)), e), std::sin(a));
      const glm::vec3 p = ring.centre + glm::vec3(ring.rx * static_cast<float>(cx),
                                                  ring.ry * static_cast<float>(cy), 0);
      cur.push_back(b.add_vertex(p, {ring.t, u}));
    }
    for (int j = 0; j < segments; ++j) {
      const int k = (j + 1) % segments;
      if (r == 0) {
        b.add_triangle(back, cur[k], cur[j]);
      } else {
        // Ring angle runs anticlockwise seen from the front (+Z), so this
        // order faces outward.
        b.add_triangle(prev[j], prev[k], cur[k]);
        b.add_triangle(prev[j], cur[k], cur[j]);
      }
    }
    std::swap(prev, cur);
  }
  const uint32_t front = b.add_vertex(front_pole, {1, 0});
  for (int j = 0; j < segments; ++j) b.add_triangle(front, prev[j], prev[(j + 1) % segments]);
}

namespace {

[[maybe_unused]] bool is_flat(const SlabRing& r) {  // only asserted
  for (size_t i = 0; i < r.upper.size(); ++i)
    if (r.upper[i] != r.lower[i]) return false;
  return true;
}

}  // namespace

void add_slab(MeshBuilder& b, std::span<const SlabRing> rings) {
  assert(rings.size() >= 2 && is_flat(rings.front()) && is_flat(rings.back()));
  const size_t n = rings.front().upper.size();  // chord nodes
  // Loop slots: the upper surface LE → TE, then the lower surface back from
  // the TE to the node after the LE (the LE point is shared).
  const size_t loop = 2 * n - 1;
  auto node = [&](size_t k) { return k < n ? k : loop - k; };
  auto on_lower = [&](size_t k) { return k >= n; };
  std::vector<uint32_t> prev(loop), cur(loop);
  for (size_t ri = 0; ri < rings.size(); ++ri) {
    const SlabRing& ring = rings[ri];
    for (size_t k = 0; k < loop; ++k) {
      const size_t i = node(k);
      const glm::vec3 p = on_lower(k) ? ring.lower[i] : ring.upper[i];
      if (on_lower(k) && p == ring.upper[i]) {
        cur[k] = cur[i];  // the surfaces meet here (a flat ring, a sharp edge): one vertex
      } else if (ri > 0 && b.mesh.positions[prev[k]] == p) {
        cur[k] = prev[k];  // a joint cap pinches to the leading edge: share, don't stack
      } else {
        cur[k] = b.add_vertex(p, ring.uv[i]);
      }
    }
    if (ri > 0) {
      // Quads whose corners coincide lose their degenerate half (add_triangle).
      for (size_t k = 0; k < loop; ++k) {
        const size_t k1 = (k + 1) % loop;
        b.add_triangle(prev[k], cur[k], cur[k1]);
        b.add_triangle(prev[k], cur[k1], prev[k1]);
      }
    }
    std::swap(prev, cur);
  }
}

SlabRing slab_ring(const SlabSection& s, float cap, float side) {
  // Exact zero at the cap's tip, so that ring is flat bit for bit.
  const float cap_cos = cap >= 1 ? 0.0f : std::cos(cap * std::numbers::pi_v<float> / 2);
  const float cap_sin = cap >= 1 ? 1.0f : std::sin(cap * std::numbers::pi_v<float> / 2);
  SlabRing ring;
  ring.uv = s.uv;
  for (size_t i = 0; i < s.mid.size(); ++i) {
    const float reach = s.half[i] + (s.reach.empty() ? 0.0f : s.reach[i]);
    const glm::vec3 base = s.mid[i] + s.span_dir * (side * reach * cap_sin);
    const glm::vec3 h = s.up * (s.half[i] * cap_cos);
    ring.upper.push_back(base + h);
    ring.lower.push_back(base - h);
  }
  return ring;
}

void add_cap(std::vector<SlabRing>& rings, const SlabSection& s, float side, int steps) {
  for (int i = 1; i <= steps; ++i) {
    const int step = side > 0 ? i : steps + 1 - i;
    rings.push_back(slab_ring(s, static_cast<float>(step) / static_cast<float>(steps), side));
  }
}

}  // namespace wingbeat::geometry
