// libpng reports a damaged PNG (a truncated IDAT, a bad CRC) through its
// default error handler, which OIIO's PNG reader keeps: it fprintf's
// "libpng error: ..." straight to stderr before OIIO turns the failure into
// an error of its own. Reading a frame inside a CapturedStderr keeps those
// lines off the user's terminal so wingbeat can say it in its own words.
#pragma once

#include <string>

namespace wingbeat::image {

// While alive, file descriptor 2 goes to a temporary file. Not for use while
// other threads may print. If redirecting fails, nothing is captured.
class CapturedStderr {
 public:
  CapturedStderr();
  CapturedStderr(const CapturedStderr&) = delete;
  CapturedStderr& operator=(const CapturedStderr&) = delete;
  ~CapturedStderr();

  // Restores stderr (once) and returns what was written to it meanwhile.
  std::string release();

 private:
  int saved_ = -1;  // the real stderr
  int file_ = -1;   // the temporary it went to
};

// The libpng lines of `captured` without their "libpng error: " prefix,
// joined with "; " (empty when there are none).
std::string libpng_errors(const std::string& captured);

}  // namespace wingbeat::image
