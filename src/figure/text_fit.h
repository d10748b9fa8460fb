// Labels that must stay inside their box: sized to the image they label and
// cut short, with an ellipsis, where they would run into the next panel.
#pragma once

#include <string>
#include <string_view>

namespace wingbeat::image {

// `text` when it is at most `max_width` px wide at `size`; otherwise its
// longest start (cut between characters, trailing spaces dropped) that fits
// with "…" after it; "" when not even the ellipsis fits.
std::string fit_text(std::string_view text, int size, int max_width);

// Label and title sizes for panels (or a still) `width` px wide: the full
// sizes from 300 and 528 px up, smaller below so that a caption of a small
// panel keeps most of its words, never below 9 px.
int label_size_for(int panel_width);
int title_size_for(int image_width);

}  // namespace wingbeat::image
