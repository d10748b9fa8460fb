#include "figure/text.h"

#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "figure/text_symbols.h"

namespace wingbeat::image {
namespace {

constexpr const char* kDefaultFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// The colour with as many channels as `dst`, opaque where there is alpha.
std::vector<float> color_for(const OIIO::ImageBuf& dst, const Rgb& rgb) {
  std::vector<float> c(std::size_t(std::max(dst.nchannels(), 1)), 1.0f);
  for (std::size_t i = 0; i < std::min<std::size_t>(c.size(), 3); ++i) c[i] = rgb[i];
  return c;
}

int left_of(int x, const TextExtent& e, Align align) {
  switch (align) {
    case Align::Left:
      return x;
    case Align::Center:
      return x - (e.x0 + e.x1) / 2;
    case Align::Right:
      return x - e.x1;
  }
  return x;
}

int baseline_of(int y, int size, Anchor anchor) {
  return anchor == Anchor::Middle ? y + cap_height(size) / 2 : y;
}

// Whether this OIIO turns UTF-8 into the right code points (2.4.7 does not).
bool oiio_decodes_utf8() {
  static const bool ok = [] {
    std::vector<std::uint32_t> decoded;
    OIIO::Strutil::utf8_to_unicode("\u00b0\u2192", decoded);
    return decoded == std::vector<std::uint32_t>{0xb0, 0x2192};
  }();
  return ok;
}

// A label split into what OIIO draws (runs its decoder handles) and the
// symbols drawn as strokes; other characters OIIO cannot decode become "?".
struct Piece {
  std::string run;
  const SymbolGlyph* symbol = nullptr;
};

std::vector<Piece> split(std::string_view text) {
  if (oiio_decodes_utf8()) return {Piece{std::string(text)}};
  std::vector<Piece> pieces(1);
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte < 0x80) {
      pieces.back().run += char(byte);
      ++i;
      continue;
    }
    const int length = byte >= 0xf0 ? 4 : byte >= 0xe0 ? 3 : byte >= 0xc0 ? 2 : 1;
    char32_t c = length == 4 ? byte & 0x07u : length == 3 ? byte & 0x0fu : byte & 0x1fu;
    for (int k = 1; k < length && i + std::size_t(k) < text.size(); ++k)
      c = (c << 6) | (static_cast<unsigned char>(text[i + std::size_t(k)]) & 0x3fu);
    i += std::size_t(length);
    if (const SymbolGlyph* glyph = length > 1 ? symbol_glyph(c) : nullptr) {
      pieces.push_back(Piece{"", glyph});
      pieces.emplace_back();
    } else {
      pieces.back().run += '?';
    }
  }
  return pieces;
}

OIIO::ROI run_size(const std::string& run, int size, const std::string& font) {
  const OIIO::ROI roi = OIIO::ImageBufAlgo::text_size(run, size, font);
  if (!roi.defined())
    throw FontError("cannot measure text with font " + font + ": " + OIIO::geterror());
  return roi;
}

// How far the pen moves over `run`: text_size gives ink, not advance, so
// measure the run followed by a reference glyph and take the glyph away.
int run_advance(const std::string& run, int size, const std::string& font) {
  return run_size(run + "l", size, font).xend - run_size("l", size, font).xend;
}

// Each piece's pen position, and the extent of them all.
struct Layout {
  std::vector<int> pen;
  TextExtent extent;
};

Layout layout(const std::vector<Piece>& pieces, int size, const std::string& font) {
  Layout l;
  int pen = 0;
  TextExtent& e = l.extent;
  e = {INT_MAX, INT_MAX, INT_MIN, INT_MIN};
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Piece& piece = pieces[i];
    l.pen.push_back(pen);
    TextExtent ink;
    if (piece.symbol) {
      ink = symbol_extent(*piece.symbol, size);
    } else if (!piece.run.empty()) {
      const OIIO::ROI roi = run_size(piece.run, size, font);
      ink = {roi.xbegin, roi.ybegin, roi.xend, roi.yend};
    } else {
      continue;
    }
    e = {std::min(e.x0, pen + ink.x0), std::min(e.y0, ink.y0), std::max(e.x1, pen + ink.x1),
         std::max(e.y1, ink.y1)};
    if (i + 1 < pieces.size())
      pen +=
          piece.symbol ? symbol_advance(*piece.symbol, size) : run_advance(piece.run, size, font);
  }
  if (e.x0 > e.x1) e = {};
  return l;
}

}  // namespace

std::string font_path() {
  const char* override_path = std::getenv("WINGBEAT_FONT");
  const std::string path = override_path && *override_path ? override_path : kDefaultFont;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw FontError("font " + path +
                    " not found: labels cannot be drawn (Debian: apt-get install "
                    "fonts-dejavu-core, or set WINGBEAT_FONT to a .ttf file)");
  return path;
}

TextExtent measure_text(std::string_view text, int size) {
  if (text.empty()) return {};
  return layout(split(text), size, font_path()).extent;
}

int cap_height(int size) {
  return -measure_text("0", size).y0;
}

void draw_text(OIIO::ImageBuf& dst, int x, int y, std::string_view text, int size, const Rgb& color,
               Align align, Anchor anchor) {
  if (text.empty()) return;
  const std::string font = font_path();
  const std::vector<Piece> pieces = split(text);
  const Layout l = layout(pieces, size, font);
  const int left = left_of(x, l.extent, align), baseline = baseline_of(y, size, anchor);
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (pieces[i].symbol) {
      draw_symbol(dst, *pieces[i].symbol, left + l.pen[i], baseline, size, color);
    } else if (!pieces[i].run.empty() &&
               !OIIO::ImageBufAlgo::render_text(dst, left + l.pen[i], baseline, pieces[i].run, size,
                                                font, color_for(dst, color))) {
      throw FontError("cannot draw text \"" + std::string(text) + "\": " + dst.geterror());
    }
  }
}

void draw_label(OIIO::ImageBuf& dst, int x, int y, std::string_view text, int size,
                const Rgb& color, const Rgb& background, int padding, Align align, Anchor anchor) {
  if (text.empty()) return;
  const TextExtent e = measure_text(text, size);
  // Capitals above, descenders below: the same box height for every label.
  const TextExtent font_box = measure_text("Hg", size);
  const int left = left_of(x, e, align);
  const int baseline = baseline_of(y, size, anchor);
  const OIIO::ROI box(left + e.x0 - padding, left + e.x1 + padding,
                      baseline + font_box.y0 - padding, baseline + font_box.y1 + padding);
  OIIO::ImageBufAlgo::fill(dst, color_for(dst, background), OIIO::roi_intersection(box, dst.roi()));
  draw_text(dst, left, baseline, text, size, color, Align::Left, Anchor::Baseline);
}

void draw_vertical_text(OIIO::ImageBuf& dst, int x, int y, std::string_view text, int size,
                        const Rgb& color) {
  if (text.empty()) return;
  const TextExtent e = measure_text(text, size);
  // Drawn level into its own transparent buffer, then turned; render_text
  // cannot draw rotated.
  OIIO::ImageBuf level(OIIO::ImageSpec(e.width(), e.height(), 4, OIIO::TypeDesc::FLOAT));
  OIIO::ImageBufAlgo::zero(level);
  draw_text(level, -e.x0, -e.y0, text, size, {1, 1, 1});
  const OIIO::ImageBuf turned = OIIO::ImageBufAlgo::rotate270(level);

  // Composite by the text's coverage (its alpha) in the caller's colour.
  const int w = turned.spec().width, h = turned.spec().height;
  const int left = x - w / 2, top = y - h / 2;
  const int nc = dst.nchannels();
  std::vector<float> src(4);
  std::vector<float> px(static_cast<std::size_t>(nc));
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const int dx = left + i, dy = top + j;
      if (dx < dst.xbegin() || dx >= dst.xend() || dy < dst.ybegin() || dy >= dst.yend()) continue;
      turned.getpixel(turned.xbegin() + i, turned.ybegin() + j, src.data(), 4);
      const float coverage = src[3];
      if (coverage <= 0.0f) continue;
      blend_over(dst, dx, dy, color, coverage, px);
    }
}

}  // namespace wingbeat::image
