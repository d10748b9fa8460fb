// The two pieces every JSON writer here needs: strings escaped as JSON
// requires, and numbers with non-finite values as null (JSON has no
// infinity or NaN). Used by `compare --json` and `bench --json`.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace wingbeat::image {

inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

// `digits` significant digits: 9 keep a double's measured value, 7 a float's.
inline std::string json_number(double v, int digits = 9) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace wingbeat::image
