// Text put into an HTML page (the compare report, the glTF export's page):
// the four characters that would otherwise open a tag, an entity or end an
// attribute value.
#pragma once

#include <string>
#include <string_view>

namespace wingbeat::util {

inline std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace wingbeat::util
