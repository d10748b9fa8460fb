#include "figure/text_fit.h"

#include <algorithm>
#include <vector>

#include "figure/panel_grid.h"
#include "figure/text.h"

namespace wingbeat::image {

std::string fit_text(std::string_view text, int size, int max_width) {
  if (measure_text(text, size).x1 <= max_width) return std::string(text);
  static constexpr std::string_view kEllipsis = "\u2026";
  // Where a cut may go: before each UTF-8 lead byte (never inside a character).
  std::vector<std::size_t> cuts;
  for (std::size_t i = 0; i < text.size(); ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) cuts.push_back(i);
  const auto candidate = [&](std::size_t cut) {
    std::string_view head = text.substr(0, cut);
    while (!head.empty() && head.back() == ' ') head.remove_suffix(1);
    return std::string(head) + std::string(kEllipsis);
  };
  // Widths grow with the cut: the longest that fits, by bisection.
  std::size_t lo = 0, hi = cuts.size();  // cuts[0..lo) fit; cuts[hi..) do not
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (measure_text(candidate(cuts[mid]), size).x1 <= max_width)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo == 0) return "";
  return candidate(cuts[lo - 1]);
}

int label_size_for(int panel_width) {
  return std::clamp(panel_width / 20, 9, kLabelSize);
}

int title_size_for(int image_width) {
  return std::clamp(image_width / 24, 9, kTitleSize);
}

}  // namespace wingbeat::image
