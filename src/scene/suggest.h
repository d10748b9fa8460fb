// "did you mean" for misspelt keys, tables and names.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace wingbeat::scene {

// Optimal-string-alignment distance (Levenshtein plus adjacent
// transpositions, since "sepd" for "speed" is one slip, not two), ignoring
// ASCII case.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word`, if it is close enough to be a likely typo:
// within 2 edits for candidates of 4 or more characters, 1 for shorter ones
// (so "x" does not suggest "up").
std::optional<std::string_view> closest(std::string_view word,
                                        std::span<const std::string_view> candidates);

// "; did you mean 'speed'?" or "" — ready to append to a message.
std::string did_you_mean(std::string_view word, std::span<const std::string_view> candidates);

// "a, b, c" — for "known species: ..." lists.
std::string join(std::span<const std::string_view> words, std::string_view separator = ", ");

}  // namespace wingbeat::scene
