// The pixel filter, by filter importance sampling (pbrt-v4's FilterSampler,
// Cycles' filter table): each pixel's sample positions are drawn from the
// filter's own distribution, reaching into the neighbouring pixels, and every
// sample counts the same. A pixel is still the mean of its own samples, so a
// tile never needs another tile's samples and 1 and 2 threads give the same
// bytes (splatting across tile borders would need both; docs/image-quality.md).
#pragma once

#include <glm/vec2.hpp>

#include "scene/scene_desc.h"

namespace wingbeat::render {

using FilterKind = scene::RenderDesc::Filter;

// The filter's radius in pixels (0.5 for the box: the pixel itself).
double filter_radius(FilterKind kind);

// The filter's value at offset x (pixels) from the pixel centre, one axis,
// unnormalised (the filters are separable: f(x, y) = f(x)·f(y)).
double filter_value(FilterKind kind, double x);

// One axis of a filter's inverse cumulative distribution, tabulated at
// kCells + 1 evenly spaced u and linear between them: an offset is a
// multiply, two neighbouring loads and a multiply-add, with no search and
// no branch (the binary search, then a guide table walk, over a CDF
// tabulated in x cost 6–7 % of a frame). 8 KB, so that it stays in the
// L1 cache beside Embree's data (a 32 KB table missed it visibly).
struct InverseFilter {
  static constexpr int kCells = 2048;  // a power of two: u · kCells is exact
  float value[kCells + 1];             // the offset at u = k / kCells
  // The offset in [−r, r) for u in [0, 1).
  float offset(float u) const {
    const float f = u * float(kCells);
    const int k = static_cast<int>(f);
    return value[k] + (value[k + 1] - value[k]) * (f - float(k));
  }
};

// The kind's table, made once; nullptr for the box, which needs none.
const InverseFilter* inverse_filter(FilterKind kind);

// A film position inside [−r, 1 + r)² relative to the pixel's top-left
// corner, distributed as the filter around the centre (0.5, 0.5), for a
// uniform u in [0, 1)²; `table` is inverse_filter(kind). The box (nullptr)
// returns u itself, to the bit. Inline: once per camera ray.
inline glm::vec2 filter_sample(const InverseFilter* table, glm::vec2 u) {
  if (!table) return u;
  return {0.5f + table->offset(u.x), 0.5f + table->offset(u.y)};
}
inline glm::vec2 filter_sample(FilterKind kind, glm::vec2 u) {
  return filter_sample(inverse_filter(kind), u);
}

}  // namespace wingbeat::render
