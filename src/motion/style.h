// What a bird's wings are doing beyond the paper's three modes (issue 14,
// docs/motion-beyond.md): the record's `style` column.
#pragma once

#include <string_view>

#include "motion/names.h"

namespace wingbeat::motion {

// Flap: the paper's wing beats and their modes (spec §3–§7), the only style
// the paper knows. Glide, Bound (wings folded) and Soar hold the wings still.
enum class Style { Flap, Glide, Bound, Soar, Takeoff, Landing };

inline constexpr NameTable<Style, 6> kStyleNames = {{{Style::Flap, "flap"},
                                                     {Style::Glide, "glide"},
                                                     {Style::Bound, "bound"},
                                                     {Style::Soar, "soar"},
                                                     {Style::Takeoff, "takeoff"},
                                                     {Style::Landing, "landing"}}};

inline std::string_view style_name(Style style) {
  return name_in(kStyleNames, style);
}

}  // namespace wingbeat::motion
