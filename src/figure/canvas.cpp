#include "figure/canvas.h"

#include <algorithm>
#include <cmath>

#include "frames/srgb.h"

namespace wingbeat::image {
namespace {

double distance_to_segment(double px, double py, const Point& a, const Point& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double length2 = dx * dx + dy * dy;
  double t = length2 > 0 ? ((px - a.x) * dx + (py - a.y) * dy) / length2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = a.x + t * dx - px, ey = a.y + t * dy - py;
  return std::sqrt(ex * ex + ey * ey);
}

bool finite(const Point& p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

}  // namespace

Canvas::Canvas(int width, int height, const Rgb& background)
    : width_(width),
      height_(height),
      pixels_(std::size_t(width) * std::size_t(height) * 3),
      buffer_(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT), pixels_.data()) {
  fill({0, 0, width, height}, background);
}

Rect Canvas::clipped(const Rect& r) const {
  return {std::max(r.x0, 0), std::max(r.y0, 0), std::min(r.x1, width_), std::min(r.y1, height_)};
}

Rgb Canvas::pixel(int x, int y) const {
  const float* p = &pixels_[(std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3];
  return {p[0], p[1], p[2]};
}

void Canvas::fill(const Rect& r, const Rgb& color) {
  blend(r, color, 1.0f);
}

void Canvas::fill_gradient(const Rect& r, const Rgb& left, const Rgb& right) {
  const Rect c = clipped(r);
  for (int x = c.x0; x < c.x1; ++x) {
    const float t = r.width() > 1 ? float(x - r.x0) / float(r.width() - 1) : 0.0f;
    Rgb color;
    for (std::size_t k = 0; k < 3; ++k) color[k] = left[k] + (right[k] - left[k]) * t;
    fill({x, c.y0, x + 1, c.y1}, color);
  }
}

void Canvas::blend(const Rect& r, const Rgb& color, float opacity) {
  const Rect c = clipped(r);
  for (int y = c.y0; y < c.y1; ++y)
    for (int x = c.x0; x < c.x1; ++x) {
      float* p = at(x, y);
      for (std::size_t k = 0; k < 3; ++k) p[k] = color[k] * opacity + p[k] * (1 - opacity);
    }
}

void Canvas::polyline(std::span<const Point> points, const Rgb& color, double width,
                      const Rect& clip) {
  const Rect c = clipped(clip);
  if (c.width() <= 0 || c.height() <= 0) return;
  // Coverage of the whole line, kept apart from the pixels until the end so
  // that overlapping segment ends do not darken the joins.
  std::vector<float> coverage(std::size_t(c.width()) * std::size_t(c.height()), 0.0f);
  const double half = width / 2;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Point& a = points[i - 1];
    const Point& b = points[i];
    if (!finite(a) || !finite(b)) continue;
    const int x0 = std::max(c.x0, int(std::floor(std::min(a.x, b.x) - half - 1)));
    const int x1 = std::min(c.x1, int(std::ceil(std::max(a.x, b.x) + half + 1)));
    const int y0 = std::max(c.y0, int(std::floor(std::min(a.y, b.y) - half - 1)));
    const int y1 = std::min(c.y1, int(std::ceil(std::max(a.y, b.y) + half + 1)));
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        // Distance from the pixel centre; a one-pixel ramp at the edge is
        // the box-filtered coverage of a straight edge.
        const double d = distance_to_segment(x + 0.5, y + 0.5, a, b);
        const float cov = float(std::clamp(half + 0.5 - d, 0.0, 1.0));
        float& slot =
            coverage[std::size_t(y - c.y0) * std::size_t(c.width()) + std::size_t(x - c.x0)];
        slot = std::max(slot, cov);
      }
  }
  for (int y = c.y0; y < c.y1; ++y)
    for (int x = c.x0; x < c.x1; ++x) {
      const float cov =
          coverage[std::size_t(y - c.y0) * std::size_t(c.width()) + std::size_t(x - c.x0)];
      if (cov <= 0) continue;
      float* p = at(x, y);
      for (std::size_t k = 0; k < 3; ++k) p[k] = color[k] * cov + p[k] * (1 - cov);
    }
}

FrameImage Canvas::to_frame_image() const {
  FrameImage image;
  image.width = width_;
  image.height = height_;
  image.rgba.resize(image.pixel_count() * 4);
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) image.rgba[4 * i + k] = srgb_decode(pixels_[3 * i + k]);
    image.rgba[4 * i + 3] = 1.0f;
  }
  return image;
}

}  // namespace wingbeat::image
