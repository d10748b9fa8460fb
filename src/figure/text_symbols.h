// The few non-ASCII symbols labels need (° − → — – × …), drawn as strokes.
// OIIO 2.4.7's render_text decodes UTF-8 wrongly (Strutil::utf8_to_unicode
// resets the code point at every byte, so "°" comes out as "0"); builds that
// decode correctly draw these from the font instead (see text.cpp).
#pragma once

#include <OpenImageIO/imagebuf.h>

#include <vector>

#include "figure/text.h"

namespace wingbeat::image {

// Geometry in ems: x from the pen position, y up from the baseline.
struct SymbolGlyph {
  struct Stroke {
    double x0, y0, x1, y1;
  };
  struct Ring {
    double cx, cy, r;  // r to the middle of the stroke
  };
  double advance = 0;
  std::vector<Stroke> strokes;
  std::vector<Ring> rings;
};

// nullptr for a code point not drawn as strokes.
const SymbolGlyph* symbol_glyph(char32_t code_point);

// Ink extent in pixels relative to the pen position on the baseline (y down),
// and how far the pen moves on.
TextExtent symbol_extent(const SymbolGlyph& glyph, int size);
int symbol_advance(const SymbolGlyph& glyph, int size);

// `color` over dst's pixel (x, y) by `coverage` (0-1), its alpha too when it
// has one; `px` is scratch space of dst's channel count.
void blend_over(OIIO::ImageBuf& dst, int x, int y, const Rgb& color, float coverage,
                std::vector<float>& px);

// Anti-aliased, "over" whatever `dst` holds (RGB or RGBA).
void draw_symbol(OIIO::ImageBuf& dst, const SymbolGlyph& glyph, int pen_x, int baseline, int size,
                 const Rgb& color);

}  // namespace wingbeat::image
