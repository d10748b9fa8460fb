// How the motion modes look behind a plot's curves: one soft shade each,
// light enough for the curves to stay the strongest thing on the page, and a
// darker ink of the same hue for the mode's name.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "figure/text.h"

namespace wingbeat::image {

struct ModeStyle {
  Rgb shade;
  Rgb ink;
};

// level, ascent, descent, keyframe; anything else gets a neutral grey.
ModeStyle mode_style(std::string_view mode);

// "level→ascent" (or "level->ascent") -> {"level", "ascent"}; nullopt for a
// single mode.
std::optional<std::pair<std::string, std::string>> split_blend(std::string_view mode);

}  // namespace wingbeat::image
