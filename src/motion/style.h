// What a bird's wings are doing beyond the paper's three modes (issue 14,
// docs/motion-beyond.md): the record's `style` column.
#pragma once

#include <string_view>

namespace wingbeat::motion {

// Flap: the paper's wing beats and their modes (spec §3–§7), the only style
// the paper knows.
enum class Style { Flap, Glide, Bound, Soar, Takeoff, Landing };

inline std::string_view style_name(Style style) {
  switch (style) {
    case Style::Flap:
      return "flap";
    case Style::Glide:
      return "glide";
    case Style::Bound:
      return "bound";
    case Style::Soar:
      return "soar";
    case Style::Takeoff:
      return "takeoff";
    case Style::Landing:
      return "landing";
  }
  return "?";
}

}  // namespace wingbeat::motion
