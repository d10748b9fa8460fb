#include "scene/output_pattern.h"

#include "scene/scene_error.h"

namespace wingbeat::scene {

std::string pattern_problem(std::string_view pattern) {
  const auto first = pattern.find('#');
  if (first == std::string_view::npos)
    return "needs a run of '#' for the frame number, e.g. \"out/clip/frame.####.png\"";
  const auto found_end = pattern.find_first_not_of('#', first);
  const auto end = found_end == std::string_view::npos ? pattern.size() : found_end;
  if (pattern.find('#', end) != std::string_view::npos)
    return "needs exactly one run of '#' for the frame number, found \"" + printable(pattern) +
           "\"";
  // Frame numbers have at most 7 digits; more padding is a typo.
  if (end - first > 9) return "at most 9 '#' (frame numbers have at most 7 digits)";
  return "";
}

}  // namespace wingbeat::scene
