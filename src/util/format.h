// printf-style formatting into a std::string, for the places that need a C
// format (fixed decimals, %g, zero padding): GCC 12 has no std::format.
// Five files each had their own copy.
#pragma once

#include <cstdio>
#include <string>

namespace wingbeat::util {

// Output longer than 511 characters is cut there (every use is one short
// number or label).
template <class... Args>
std::string format(const char* fmt, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

}  // namespace wingbeat::util
