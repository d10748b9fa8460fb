// Is a scene file text at all? Checked before TOML parsing so that a binary
// or wrongly encoded file gets one plain message instead of a syntax error
// somewhere in the middle of it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace wingbeat::scene {

// Length of the valid UTF-8 sequence at the start of `text` (1–4), or 0 when
// it does not start with one (overlong forms, surrogates and code points past
// U+10FFFF are invalid, as RFC 3629 says).
std::size_t utf8_sequence_length(std::string_view text);

// Why `text` is not a text file ("contains a NUL byte at offset 12"), or
// nothing when it is valid UTF-8 without NUL bytes.
std::optional<std::string> text_problem(std::string_view text);

}  // namespace wingbeat::scene
