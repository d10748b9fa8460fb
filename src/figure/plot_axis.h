// Axis scales for function-curve plots: round tick steps a reader can count
// in, placed so that labels never crowd.
#pragma once

#include <string>
#include <vector>

namespace wingbeat::image {

enum class StepLadder {
  Decimal,  // 1, 2, 5 × 10^k: seconds
  Degrees,  // 1, 2, 5, 10, 15, 30, 45, 90, 180...: angles, whose natural marks are
            // fractions of a right angle
};

struct AxisTicks {
  double step = 1;
  std::vector<double> values;  // the ticks inside [lo, hi], ascending
  int decimals = 0;            // digits after the point that every label needs
};

// The smallest step of `ladder` whose ticks are at least `min_pixels` apart
// when [lo, hi] spans `pixels`.
AxisTicks nice_ticks(double lo, double hi, double pixels, double min_pixels, StepLadder ladder);

// "−30", "0.5": a typographic minus, and -0 printed as 0.
std::string tick_label(double value, int decimals);

}  // namespace wingbeat::image
