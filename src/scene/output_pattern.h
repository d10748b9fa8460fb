// The one rule for frame file patterns, in a scene's output.pattern and on
// the command line (render --out) alike: a path with exactly one run of 1-9
// '#' that the frame number fills.
#pragma once

#include <string>
#include <string_view>

namespace wingbeat::scene {

// "" for a usable pattern; otherwise what is wrong with it, ready to follow
// "output.pattern: " or "--out: ".
std::string pattern_problem(std::string_view pattern);

}  // namespace wingbeat::scene
