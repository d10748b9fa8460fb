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

// A film position inside [−r, 1 + r)² relative to the pixel's top-left
// corner, distributed as the filter around the centre (0.5, 0.5), for a
// uniform u in [0, 1)². The box returns u itself, to the bit.
glm::vec2 filter_sample(FilterKind kind, glm::vec2 u);

}  // namespace wingbeat::render
