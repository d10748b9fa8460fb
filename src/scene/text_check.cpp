#include "scene/text_check.h"

#include <cstdio>

namespace wingbeat::scene {

std::size_t utf8_sequence_length(std::string_view text) {
  if (text.empty()) return 0;
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char b0 = byte(0);
  if (b0 < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;  // allowed range of the second byte
  if (b0 >= 0xc2 && b0 <= 0xdf) {
    n = 2;
  } else if (b0 >= 0xe0 && b0 <= 0xef) {
    n = 3;
    if (b0 == 0xe0) lo = 0xa0;  // overlong
    if (b0 == 0xed) hi = 0x9f;  // UTF-16 surrogates
  } else if (b0 >= 0xf0 && b0 <= 0xf4) {
    n = 4;
    if (b0 == 0xf0) lo = 0x90;  // overlong
    if (b0 == 0xf4) hi = 0x8f;  // past U+10FFFF
  } else {
    return 0;
  }
  if (text.size() < n) return 0;
  if (byte(1) < lo || byte(1) > hi) return 0;
  for (std::size_t i = 2; i < n; ++i) {
    if (byte(i) < 0x80 || byte(i) > 0xbf) return 0;
  }
  return n;
}

std::optional<std::string> text_problem(std::string_view text) {
  std::size_t i = 0, line = 1;
  // The line helps find the byte in an editor; the message keeps the file-level
  // form (no line:column) because the file is not read as TOML at all.
  const auto where = [&] {
    return " at offset " + std::to_string(i) + " (line " + std::to_string(line) + ")";
  };
  while (i < text.size()) {
    if (text[i] == '\0') return "not a text file: contains a NUL byte" + where();
    const std::size_t n = utf8_sequence_length(text.substr(i));
    if (n == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(text[i]));
      return "not valid UTF-8: byte " + std::string(hex) + where();
    }
    if (text[i] == '\n') ++line;
    i += n;
  }
  return std::nullopt;
}

}  // namespace wingbeat::scene
