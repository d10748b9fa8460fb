#include "frames/captured_stderr.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace wingbeat::image {

CapturedStderr::CapturedStderr() {
  std::fflush(stderr);
  std::FILE* tmp = std::tmpfile();
  if (!tmp) return;
  file_ = ::dup(::fileno(tmp));
  std::fclose(tmp);  // the dup keeps the (already unlinked) file open
  if (file_ < 0) return;
  saved_ = ::dup(STDERR_FILENO);
  if (saved_ < 0 || ::dup2(file_, STDERR_FILENO) < 0) {
    if (saved_ >= 0) ::close(saved_);
    ::close(file_);
    saved_ = file_ = -1;
  }
}

CapturedStderr::~CapturedStderr() {
  release();
}

std::string CapturedStderr::release() {
  if (saved_ < 0) return "";
  std::fflush(stderr);
  ::dup2(saved_, STDERR_FILENO);
  ::close(saved_);
  saved_ = -1;
  std::string text;
  if (::lseek(file_, 0, SEEK_SET) == 0) {
    char buf[4096];
    for (ssize_t n; (n = ::read(file_, buf, sizeof buf)) > 0 && text.size() < (1u << 16);)
      text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(file_);
  file_ = -1;
  return text;
}

std::string libpng_errors(const std::string& captured) {
  constexpr std::string_view kPrefix = "libpng error: ";
  std::string out;
  std::string_view rest = captured;
  while (!rest.empty()) {
    const std::size_t end = std::min(rest.find('\n'), rest.size());
    std::string_view line = rest.substr(0, end);
    rest.remove_prefix(std::min(end + 1, rest.size()));
    if (line.substr(0, kPrefix.size()) != kPrefix) continue;
    line.remove_prefix(kPrefix.size());
    if (!out.empty()) out += "; ";
    out += line;
  }
  return out;
}

}  // namespace wingbeat::image
