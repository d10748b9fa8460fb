// Shields toml++ 3.3 (Debian 12's) from input that drives it into undefined
// behaviour: its is_non_ascii_horizontal_whitespace() reaches
// TOML_UNREACHABLE for many non-ASCII code points (U+00A1–U+0499 among them;
// upstream marzer/tomlplusplus#190 and #295), and the parser asks it about any
// character outside a string, and about the character after a backslash in a
// multi-line string. TOML 1.0 allows non-ASCII only inside strings and
// comments, so rejecting it elsewhere first loses no valid file; the one valid
// form refused is a non-ASCII character right after a line-ending backslash.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "scene/scene_desc.h"

namespace wingbeat::scene {

struct GuardProblem {
  SourcePos pos;  // line and column (in code points, as toml++ counts them)
  std::string message;
};

// `text` must already be valid UTF-8 (see text_check.h).
std::optional<GuardProblem> find_unsafe_toml(std::string_view text);

}  // namespace wingbeat::scene
