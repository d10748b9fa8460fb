#include "frames/frame_pattern.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>

namespace wingbeat::image {
namespace {

// Length of a printf frame placeholder ("%d", "%04d") starting at `i`, and its
// padding; 0 if there is none.
std::size_t printf_placeholder(const std::string& s, std::size_t i, int& width) {
  if (s[i] != '%') return 0;
  std::size_t j = i + 1;
  width = 0;
  while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) {
    width = std::min(width * 10 + (s[j] - '0'), 32);
    ++j;
  }
  if (j < s.size() && s[j] == 'd') return j + 1 - i;
  return 0;
}

bool has_placeholder(const std::string& pattern) {
  int width = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i)
    if (pattern[i] == '#' || printf_placeholder(pattern, i, width) > 0) return true;
  return false;
}

std::string padded(int frame, int width) {
  const bool negative = frame < 0;
  // Via long long so that INT_MIN has an absolute value.
  std::string digits = std::to_string(negative ? -static_cast<long long>(frame) : frame);
  if (int(digits.size()) < width) digits.insert(0, std::size_t(width) - digits.size(), '0');
  return negative ? "-" + digits : digits;
}

}  // namespace

std::string with_frame_placeholder(const std::string& pattern) {
  if (has_placeholder(pattern)) return pattern;
  const std::filesystem::path path(pattern);
  const std::string ext = path.extension().string();
  return pattern.substr(0, pattern.size() - ext.size()) + ".####" + ext;
}

std::string expand_pattern(const std::string& pattern, int frame) {
  const std::string p = with_frame_placeholder(pattern);
  std::string out;
  for (std::size_t i = 0; i < p.size();) {
    if (p[i] == '#') {
      std::size_t j = i;
      while (j < p.size() && p[j] == '#') ++j;
      out += padded(frame, int(j - i));
      i = j;
      continue;
    }
    int width = 0;
    if (const std::size_t n = printf_placeholder(p, i, width)) {
      out += padded(frame, width);
      i += n;
      continue;
    }
    out += p[i++];
  }
  return out;
}

std::optional<std::string> output_format(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".exr") return "exr";
  if (ext == ".png") return "png";
  if (ext == ".tif" || ext == ".tiff") return "tif";
  if (ext == ".jpg" || ext == ".jpeg") return "jpg";
  return std::nullopt;
}

namespace {

// Reads one frame spec left to right; every error quotes the whole spec.
class SpecReader {
 public:
  SpecReader(const std::string& spec, int first, int last)
      : spec_(spec), first_(first), last_(last) {}

  std::vector<int> read() {
    std::vector<int> frames;
    if (spec_.find_first_not_of(" \t") == std::string::npos) error("it is empty");
    while (true) {
      item(frames);
      skip_space();
      if (at_end()) break;
      if (spec_[pos_] != ',') error("unexpected '" + std::string(1, spec_[pos_]) + "'");
      ++pos_;
    }
    std::sort(frames.begin(), frames.end());
    frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
    return frames;
  }

 private:
  [[noreturn]] void error(const std::string& why) const {
    throw FrameSpecError("frame spec \"" + spec_ + "\": " + why);
  }
  bool at_end() const { return pos_ >= spec_.size(); }
  void skip_space() {
    while (!at_end() && (spec_[pos_] == ' ' || spec_[pos_] == '\t')) ++pos_;
  }

  int number(const char* what) {
    std::size_t start = pos_;
    if (!at_end() && spec_[pos_] == '-') ++pos_;
    while (!at_end() && std::isdigit(static_cast<unsigned char>(spec_[pos_]))) ++pos_;
    const std::string text = spec_.substr(start, pos_ - start);
    if (text.empty() || text == "-") {
      pos_ = start;
      error(at_end() ? std::string("expected ") + what + " at the end"
                     : std::string("expected ") + what + " at '" + spec_.substr(start) + "'");
    }
    int value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec == std::errc::result_out_of_range) error(text + " is too large a number");
    if (ec != std::errc() || end != text.data() + text.size()) error("bad number '" + text + "'");
    return value;
  }

  void check_inside(int frame) const {
    if (frame < first_ || frame > last_)
      error("frame " + std::to_string(frame) + " is outside the clip's frames " +
            std::to_string(first_) + "-" + std::to_string(last_));
  }

  void item(std::vector<int>& frames) {
    skip_space();
    if (at_end() || spec_[pos_] == ',') error("an item is empty (two commas, or one at an end)");
    const int a = number("a frame number");
    if (at_end() || spec_[pos_] != '-') {
      if (!at_end() && (spec_[pos_] == 'x' || spec_[pos_] == 'X'))
        error("a step needs a range, as in 1-120x4");
      check_inside(a);
      frames.push_back(a);
      return;
    }
    ++pos_;
    const int b = number("the range's last frame");
    int step = 1;
    if (!at_end() && (spec_[pos_] == 'x' || spec_[pos_] == 'X')) {
      ++pos_;
      step = number("a step");
      if (step <= 0) error("the step must be at least 1, not " + std::to_string(step));
    }
    if (b < a)
      error("range " + std::to_string(a) + "-" + std::to_string(b) + " runs backwards; write " +
            std::to_string(b) + "-" + std::to_string(a));
    check_inside(a);
    check_inside(b);
    // 64-bit so that a step past INT_MAX - b cannot wrap around.
    for (long long f = a; f <= b; f += step) frames.push_back(int(f));
  }

  const std::string& spec_;
  int first_, last_;
  std::size_t pos_ = 0;
};

}  // namespace

std::vector<int> parse_frame_spec(const std::string& spec, int first, int last) {
  if (first > last)
    throw FrameSpecError("frame spec \"" + spec + "\": the clip's frames " + std::to_string(first) +
                         "-" + std::to_string(last) + " are empty");
  return SpecReader(spec, first, last).read();
}

}  // namespace wingbeat::image
