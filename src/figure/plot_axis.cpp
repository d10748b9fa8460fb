#include "figure/plot_axis.h"

#include <cmath>
#include <cstdio>

namespace wingbeat::image {
namespace {

// The ladder's steps from `k`-th rung up; rung 0 is the smallest step the
// ladder ever uses.
double ladder_step(StepLadder ladder, int k) {
  static constexpr double decimal[] = {1, 2, 5};
  static constexpr double degrees[] = {10, 15, 30, 45, 90, 180, 360};
  if (ladder == StepLadder::Degrees && k >= 12) {
    const int i = k - 12;
    if (i < 7) return degrees[i];
    return 360.0 * std::pow(2.0, i - 6);
  }
  // 1-2-5 from 0.001 up; below 10° the degree ladder is decimal too.
  return decimal[k % 3] * std::pow(10.0, k / 3 - 3);
}

int decimals_for(double step) {
  for (int d = 0; d < 6; ++d) {
    const double scaled = step * std::pow(10.0, d);
    if (std::fabs(scaled - std::round(scaled)) < 1e-6) return d;
  }
  return 6;
}

}  // namespace

AxisTicks nice_ticks(double lo, double hi, double pixels, double min_pixels, StepLadder ladder) {
  AxisTicks ticks;
  if (!(hi > lo) || !(pixels > 0)) return ticks;
  const double per_unit = pixels / (hi - lo);
  for (int k = 0; k < 200; ++k) {
    ticks.step = ladder_step(ladder, k);
    if (ticks.step * per_unit >= min_pixels) break;
  }
  ticks.decimals = decimals_for(ticks.step);
  // Ticks are counted from 0 in whole steps, so 0 is always one of them.
  const double first = std::ceil(lo / ticks.step - 1e-9);
  const double last = std::floor(hi / ticks.step + 1e-9);
  for (double i = first; i <= last; ++i) ticks.values.push_back(i * ticks.step);
  return ticks;
}

std::string tick_label(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::fabs(value));
  std::string text = buf;
  // A value that prints as zero is zero, whatever its sign.
  const bool zero = text.find_first_not_of("0.") == std::string::npos;
  return (value < 0 && !zero) ? "\u2212" + text : text;
}

}  // namespace wingbeat::image
