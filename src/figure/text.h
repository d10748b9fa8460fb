// Label drawing shared by stills and plots: one font, measured before it is
// drawn so that labels can be placed where they do not collide.
#pragma once

#include <OpenImageIO/imagebuf.h>

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

namespace wingbeat::image {

struct FontError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using Rgb = std::array<float, 3>;

// DejaVu Sans (Debian: fonts-dejavu-core), or the file $WINGBEAT_FONT names.
// Throws FontError when the file is missing: OIIO would otherwise fall back
// to another font or draw nothing, and a plot without labels looks finished.
std::string font_path();

// Extent of drawn text in pixels, relative to the left end of its baseline,
// y pointing down (so y0 < 0 above the baseline).
struct TextExtent {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};
TextExtent measure_text(std::string_view text, int size);

// Height of digits and capitals above the baseline: labels are centred on it
// so that "−30°" and "0" sit level whatever their descenders.
int cap_height(int size);

enum class Align { Left, Center, Right };
enum class Anchor { Baseline, Middle };  // y is the baseline, or the middle of the capitals

// Draws `text` (UTF-8) in RGB or RGBA `dst`, anti-aliased, "over" what is there.
void draw_text(OIIO::ImageBuf& dst, int x, int y, std::string_view text, int size, const Rgb& color,
               Align align = Align::Left, Anchor anchor = Anchor::Baseline);

// The same on a filled box `padding` pixels larger than the text, sized by the
// font rather than the string so that a row of labels gets boxes of one height.
void draw_label(OIIO::ImageBuf& dst, int x, int y, std::string_view text, int size,
                const Rgb& color, const Rgb& background, int padding = 3, Align align = Align::Left,
                Anchor anchor = Anchor::Baseline);

// Text turned a quarter left (reading bottom to top), centred on (x, y): the
// label of a vertical axis.
void draw_vertical_text(OIIO::ImageBuf& dst, int x, int y, std::string_view text, int size,
                        const Rgb& color);

}  // namespace wingbeat::image
