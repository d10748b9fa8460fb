// A display-referred RGB drawing surface for plots and overlays: values are
// sRGB-encoded [0, 1], the space people pick colours in and in which
// anti-aliased edges look as thick as they were asked to be. OIIO's
// algorithms (text) and our own rasterising share the same pixels.
#pragma once

#include <OpenImageIO/imagebuf.h>

#include <span>
#include <vector>

#include "figure/text.h"
#include "frames/frame_image.h"

namespace wingbeat::image {

struct Point {
  double x = 0, y = 0;  // pixel coordinates; pixel (i, j) covers [i, i+1) x [j, j+1)
};

// Pixel rectangle [x0, x1) x [y0, y1).
struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

class Canvas {
 public:
  Canvas(int width, int height, const Rgb& background);
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  // For text and other OIIO drawing; it shares this canvas's pixels.
  OIIO::ImageBuf& buffer() { return buffer_; }

  Rgb pixel(int x, int y) const;
  void fill(const Rect& r, const Rgb& color);
  // Left-to-right gradient from `left` to `right`, for blends between colours.
  void fill_gradient(const Rect& r, const Rgb& left, const Rgb& right);
  // `color` over the rectangle with the given opacity: grid lines that darken
  // whatever shade lies beneath them.
  void blend(const Rect& r, const Rgb& color, float opacity);

  // An anti-aliased line of constant `width` through `points`, clipped to
  // `clip`. Joins are seamless: each pixel takes the polyline's largest
  // coverage, never the sum of its segments'. A non-finite point breaks the
  // line.
  void polyline(std::span<const Point> points, const Rgb& color, double width, const Rect& clip);

  // Linear, premultiplied, opaque: ready for write_frame.
  FrameImage to_frame_image() const;

 private:
  float* at(int x, int y) {
    return &pixels_[(std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3];
  }
  Rect clipped(const Rect& r) const;

  int width_, height_;
  std::vector<float> pixels_;
  OIIO::ImageBuf buffer_;
};

}  // namespace wingbeat::image
