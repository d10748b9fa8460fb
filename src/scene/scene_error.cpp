#include "scene/scene_error.h"

#include <cstdio>

#include "scene/text_check.h"

namespace wingbeat::scene {

std::string printable(std::string_view text, std::size_t max_bytes) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (out.size() >= max_bytes) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x80) {
      // Keep whole valid UTF-8 sequences (names in other scripts stay
      // readable); escape stray bytes.
      const std::size_t n = utf8_sequence_length(text.substr(i));
      if (n > 0) {
        out.append(text.substr(i, n));
        i += n;
        continue;
      }
    }
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f || c >= 0x80) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
    ++i;
  }
  return out;
}

std::string format_error(std::string_view file, SourcePos pos, std::string_view key,
                         std::string_view message) {
  std::string out = printable(file, 4096);
  if (pos.known()) {
    out += ':' + std::to_string(pos.line) + ':' + std::to_string(pos.column);
  }
  out += ": error: ";
  if (!key.empty()) {
    out += printable(key, 256);
    out += ": ";
  }
  out += printable(message, 1024);
  return out;
}

}  // namespace wingbeat::scene
