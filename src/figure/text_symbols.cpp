#include "figure/text_symbols.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace wingbeat::image {
namespace {

// DejaVu Sans proportions: the math axis (centre of − and →) sits at 0.33 em,
// strokes are about as heavy as the font's stems.
constexpr double kAxis = 0.33, kDash = 0.29, kWeight = 0.085;

const SymbolGlyph kDegree{0.50, {}, {{0.25, 0.60, 0.13}}};
const SymbolGlyph kMinus{0.838, {{0.13, kAxis, 0.708, kAxis}}, {}};
const SymbolGlyph kArrow{0.838,
                         {{0.10, kAxis, 0.74, kAxis},
                          {0.74, kAxis, 0.56, kAxis + 0.15},
                          {0.74, kAxis, 0.56, kAxis - 0.15}},
                         {}};
const SymbolGlyph kEmDash{1.0, {{0.05, kDash, 0.95, kDash}}, {}};
const SymbolGlyph kEnDash{0.5, {{0.04, kDash, 0.46, kDash}}, {}};
const SymbolGlyph kTimes{
    0.838, {{0.22, kAxis - 0.2, 0.62, kAxis + 0.2}, {0.22, kAxis + 0.2, 0.62, kAxis - 0.2}}, {}};

// Three dots on the baseline, each about as wide as the font's full stop.
const SymbolGlyph kEllipsis{
    1.0, {}, {{0.167, 0.07, 0.035}, {0.5, 0.07, 0.035}, {0.833, 0.07, 0.035}}};

double stroke_width(int size) {
  return std::max(1.0, kWeight * size);
}

double distance_to_segment(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay;
  const double length2 = dx * dx + dy * dy;
  const double t =
      length2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / length2, 0.0, 1.0) : 0;
  return std::hypot(ax + t * dx - px, ay + t * dy - py);
}

// A level stroke of whole-pixel thickness sits exactly on pixel rows, as
// hinted font stems do; otherwise a 1 px minus smears over two grey rows.
double snapped_y(double y, int size) {
  const int rows = int(std::lround(stroke_width(size)));
  return rows % 2 == 1 ? std::floor(y) + 0.5 : std::round(y);
}

}  // namespace

const SymbolGlyph* symbol_glyph(char32_t c) {
  // ° − → — – × …
  static const std::pair<char32_t, const SymbolGlyph*> kDrawn[] = {
      {U'\u00b0', &kDegree}, {U'\u2212', &kMinus}, {U'\u2192', &kArrow},   {U'\u2014', &kEmDash},
      {U'\u2013', &kEnDash}, {U'\u00d7', &kTimes}, {U'\u2026', &kEllipsis}};
  for (const auto& [code_point, glyph] : kDrawn)
    if (code_point == c) return glyph;
  return nullptr;
}

void blend_over(OIIO::ImageBuf& dst, int x, int y, const Rgb& color, float coverage,
                std::vector<float>& px) {
  const int nc = dst.nchannels();
  dst.getpixel(x, y, px.data(), nc);
  for (int c = 0; c < std::min(nc, 3); ++c)
    px[std::size_t(c)] = color[std::size_t(c)] * coverage + px[std::size_t(c)] * (1 - coverage);
  if (nc > 3) px[3] = coverage + px[3] * (1 - coverage);
  dst.setpixel(x, y, px.data(), nc);
}

int symbol_advance(const SymbolGlyph& glyph, int size) {
  return int(std::lround(glyph.advance * size));
}

TextExtent symbol_extent(const SymbolGlyph& glyph, int size) {
  double x0 = glyph.advance, x1 = 0, top = 0, bottom = 1;
  for (const auto& s : glyph.strokes) {
    x0 = std::min({x0, s.x0, s.x1});
    x1 = std::max({x1, s.x0, s.x1});
    top = std::max({top, s.y0, s.y1});
    bottom = std::min({bottom, s.y0, s.y1});
  }
  for (const auto& r : glyph.rings) {
    x0 = std::min(x0, r.cx - r.r);
    x1 = std::max(x1, r.cx + r.r);
    top = std::max(top, r.cy + r.r);
    bottom = std::min(bottom, r.cy - r.r);
  }
  const double half = stroke_width(size) / 2;
  return {int(std::floor(x0 * size - half)), int(std::floor(-top * size - half)),
          int(std::ceil(x1 * size + half)), int(std::ceil(-bottom * size + half))};
}

void draw_symbol(OIIO::ImageBuf& dst, const SymbolGlyph& glyph, int pen_x, int baseline, int size,
                 const Rgb& color) {
  const double half = stroke_width(size) / 2;
  // Geometry in pixels, y down.
  std::vector<SymbolGlyph::Stroke> strokes;
  for (const auto& s : glyph.strokes) {
    double y0 = baseline - s.y0 * size, y1 = baseline - s.y1 * size;
    if (s.y0 == s.y1) y0 = y1 = snapped_y(y0, size);
    strokes.push_back({pen_x + s.x0 * size, y0, pen_x + s.x1 * size, y1});
  }
  std::vector<SymbolGlyph::Ring> rings;
  for (const auto& r : glyph.rings)
    rings.push_back({pen_x + r.cx * size, baseline - r.cy * size, r.r * size});

  const TextExtent e = symbol_extent(glyph, size);
  const int nc = dst.nchannels();
  std::vector<float> px(static_cast<std::size_t>(nc));
  for (int y = baseline + e.y0 - 1; y <= baseline + e.y1 + 1; ++y)
    for (int x = pen_x + e.x0 - 1; x <= pen_x + e.x1 + 1; ++x) {
      if (x < dst.xbegin() || x >= dst.xend() || y < dst.ybegin() || y >= dst.yend()) continue;
      const double cx = x + 0.5, cy = y + 0.5;
      double d = 1e9;
      for (const auto& s : strokes)
        d = std::min(d, distance_to_segment(cx, cy, s.x0, s.y0, s.x1, s.y1));
      for (const auto& r : rings)
        d = std::min(d, std::fabs(std::hypot(cx - r.cx, cy - r.cy) - r.r));
      // Box-filtered coverage of an edge: a one-pixel ramp.
      const float coverage = float(std::clamp(half + 0.5 - d, 0.0, 1.0));
      if (coverage <= 0) continue;
      blend_over(dst, x, y, color, coverage, px);
    }
}

}  // namespace wingbeat::image
