// Difference images: where and by how much two compared images differ, for
// `compare --diff` and the HTML report.
#pragma once

#include <memory>
#include <optional>

#include "figure/canvas.h"
#include "regress/compare.h"

namespace wingbeat::image {

enum class DiffStyle {
  // Every pixel that differs, coloured by its largest channel difference
  // (blue small … red largest, square-root scale so that small differences
  // still show) over a dimmed grey copy of A for orientation. NaN or
  // infinity in one image only is magenta. When at most 32 pixels differ,
  // each is ringed in white so that it can be found.
  Heat,
  // |A − B| of the colour channels times a scale: what changed, in colour.
  Abs,
};

struct DiffOptions {
  DiffStyle style = DiffStyle::Heat;
  // Abs only; unset: the largest difference becomes full white.
  std::optional<float> scale;
};

// A and B must have been compared without a mismatch (`c.stats` set).
std::unique_ptr<Canvas> difference_canvas(const StoredImage& a, const StoredImage& b,
                                          const Comparison& c, const DiffOptions& options);

// The heat map's colour for t in [0, 1]; the report draws its legend with it.
Rgb heat_color(float t);

}  // namespace wingbeat::image
