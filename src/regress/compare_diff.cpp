#include "regress/compare_diff.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "regress/compare_display.h"

namespace wingbeat::image {
namespace {

constexpr Rgb kNonfinite = {1.0f, 0.0f, 1.0f};

int channel_index(const std::vector<std::string>& channels, const char* name) {
  const auto it = std::find(channels.begin(), channels.end(), name);
  return it == channels.end() ? -1 : int(it - channels.begin());
}

float largest_finite(const std::vector<float>& values) {
  float m = 0;
  for (float v : values)
    if (std::isfinite(v)) m = std::max(m, v);
  return m;
}

void set(float* out, std::size_t i, const Rgb& c) {
  for (std::size_t k = 0; k < 3; ++k) out[i * 3 + k] = c[k];
}

// A handful of differing pixels is invisible in a thumbnail; ring each one.
void ring_few(const std::vector<float>& pixel_error, Canvas& canvas) {
  constexpr std::size_t kMost = 32;
  std::vector<Point> centres;
  for (std::size_t i = 0; i < pixel_error.size() && centres.size() <= kMost; ++i)
    if (pixel_error[i] > 0)
      centres.push_back({double(i % std::size_t(canvas.width())) + 0.5,
                         double(i / std::size_t(canvas.width())) + 0.5});
  if (centres.empty() || centres.size() > kMost) return;
  const double radius = std::max(5.0, std::min(canvas.width(), canvas.height()) / 20.0);
  const Rect all{0, 0, canvas.width(), canvas.height()};
  for (const Point& c : centres) {
    std::vector<Point> ring;
    for (int k = 0; k <= 32; ++k) {
      const double angle = 2.0 * 3.14159265358979 * k / 32.0;
      ring.push_back({c.x + radius * std::cos(angle), c.y + radius * std::sin(angle)});
    }
    canvas.polyline(ring, {1.0f, 1.0f, 1.0f}, 1.2, all);
  }
}

void draw_heat(const StoredImage& a, const Comparison& c, Canvas& canvas) {
  // A's own picture, dimmed and grey, shows where a difference sits.
  auto base = display_canvas(a);
  const auto* in = static_cast<const float*>(base->buffer().localpixels());
  auto* out = static_cast<float*>(canvas.buffer().localpixels());
  const float top = largest_finite(c.pixel_error);
  for (std::size_t i = 0; i < c.pixel_error.size(); ++i) {
    const float e = c.pixel_error[i];
    if (e > 0 && !std::isfinite(e)) {
      set(out, i, kNonfinite);
    } else if (e > 0) {
      set(out, i, heat_color(std::sqrt(e / top)));
    } else {
      const float luma = 0.2126f * in[i * 3] + 0.7152f * in[i * 3 + 1] + 0.0722f * in[i * 3 + 2];
      set(out, i, {0.3f * luma, 0.3f * luma, 0.3f * luma});
    }
  }
  ring_few(c.pixel_error, canvas);
}

void draw_abs(const StoredImage& a, const StoredImage& b, const Comparison& c,
              std::optional<float> scale, Canvas& canvas) {
  auto* out = static_cast<float*>(canvas.buffer().localpixels());
  const std::array<int, 3> rgb = {channel_index(a.channels, "R"), channel_index(a.channels, "G"),
                                  channel_index(a.channels, "B")};
  const bool colour = rgb[0] >= 0 && rgb[1] >= 0 && rgb[2] >= 0;
  const std::size_t n = c.pixel_error.size();
  std::vector<float> diff(n * 3, 0.0f);
  if (colour) {
    OIIO::ImageBuf reordered;
    const OIIO::ImageBuf& bb = in_channel_order(b, a.channels, reordered);
    const auto* pa = static_cast<const float*>(a.pixels.localpixels());
    const auto* pb = static_cast<const float*>(bb.localpixels());
    const std::size_t nc = a.channels.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t at = i * nc + std::size_t(rgb[k]);
        const float d = std::abs(pa[at] - pb[at]);
        diff[i * 3 + k] = std::isfinite(d) ? d : 0.0f;  // a mismatch is drawn magenta below
      }
  }
  // A difference only in channels without colour (alpha, depth, …) shows as
  // grey rather than as a black image that claims nothing changed.
  if (!colour || largest_finite(diff) == 0)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < 3; ++k) diff[i * 3 + k] = c.pixel_error[i];
  const float top = largest_finite(diff);
  const float s = scale ? *scale : (top > 0 ? 1.0f / top : 1.0f);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(c.pixel_error[i])) {
      set(out, i, kNonfinite);
      continue;
    }
    for (std::size_t k = 0; k < 3; ++k) {
      const float v = diff[i * 3 + k] * s;
      out[i * 3 + k] = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 1.0f;
    }
  }
}

}  // namespace

Rgb heat_color(float t) {
  // Blue, cyan, green, yellow, red: bright against the dimmed grey at every
  // step, so that the smallest difference still stands out.
  static constexpr std::array<Rgb, 5> stops = {Rgb{0.15f, 0.25f, 1.0f}, Rgb{0.0f, 0.85f, 1.0f},
                                               Rgb{0.25f, 1.0f, 0.3f}, Rgb{1.0f, 0.9f, 0.0f},
                                               Rgb{1.0f, 0.1f, 0.05f}};
  t = std::isfinite(t) ? std::clamp(t, 0.0f, 1.0f) : 1.0f;
  const float x = t * float(stops.size() - 1);
  const std::size_t i = std::min(std::size_t(x), stops.size() - 2);
  const float f = x - float(i);
  Rgb c;
  for (std::size_t k = 0; k < 3; ++k) c[k] = stops[i][k] + (stops[i + 1][k] - stops[i][k]) * f;
  return c;
}

std::unique_ptr<Canvas> difference_canvas(const StoredImage& a, const StoredImage& b,
                                          const Comparison& c, const DiffOptions& options) {
  auto canvas = std::make_unique<Canvas>(a.width(), a.height(), Rgb{0, 0, 0});
  if (options.style == DiffStyle::Heat)
    draw_heat(a, c, *canvas);
  else
    draw_abs(a, b, c, options.scale, *canvas);
  return canvas;
}

}  // namespace wingbeat::image
