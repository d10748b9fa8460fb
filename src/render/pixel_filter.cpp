#include "render/pixel_filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace wingbeat::render {
namespace {

constexpr double kRadius = 1.5;  // pbrt-v4's Gaussian default, ~Cycles' 1.5 px
constexpr double kSigma = 0.5;   // pbrt-v4's Gaussian default
constexpr int kBins = 4096;      // of the tabulated 1D distribution over [−r, r]

double gaussian(double x) {
  return std::exp(-x * x / (2 * kSigma * kSigma));
}

// One axis of the filter as a piecewise-constant density over kBins bins:
// its cumulative sums, from which a uniform number is turned into an offset
// (pbrt-v4's PiecewiseConstant2D, one axis, since the filters are separable).
struct Table {
  std::array<double, kBins + 1> cdf{};
  explicit Table(FilterKind kind) {
    for (int i = 0; i < kBins; ++i) {
      // Each bin's mass by the midpoint rule on 16 sub-steps.
      double mass = 0;
      for (int k = 0; k < 16; ++k) {
        const double x = -kRadius + 2 * kRadius * (i + (k + 0.5) / 16) / kBins;
        mass += filter_value(kind, x);
      }
      cdf[i + 1] = cdf[i] + mass;
    }
    for (double& c : cdf) c /= cdf[kBins];
  }
  // The last i with cdf[i] ≤ u, within [0, kBins − 1].
  int bin(double u) const {
    const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
    return std::clamp(static_cast<int>(it - cdf.begin()) - 1, 0, kBins - 1);
  }
  // The exact inverse of the piecewise-linear CDF at u ∈ [0, 1]: an
  // offset in [−r, r].
  double sample(double u) const {
    const int i = bin(u);
    const double width = cdf[i + 1] - cdf[i];
    const double f = width > 0 ? std::min(1.0, (u - cdf[i]) / width) : 0.5;
    return -kRadius + 2 * kRadius * (i + f) / kBins;
  }
};

// Table::sample at kCells + 1 even steps of u. The table in x is finer
// than the cells in u (4096 bins over 3 px), so the cells' straight lines
// follow the inverse closely where samples are dense.
InverseFilter make_inverse(FilterKind kind) {
  const Table t(kind);
  InverseFilter inv{};
  constexpr int n = InverseFilter::kCells;
  for (int k = 0; k < n; ++k) inv.value[k] = static_cast<float>(t.sample(double(k) / n));
  // u < 1 has 24 bits, so u · kCells stops 2⁻¹³ short of the last cell's
  // end: offsets stay below r by far more than a float's rounding.
  inv.value[n] = static_cast<float>(kRadius);
  return inv;
}

}  // namespace

const InverseFilter* inverse_filter(FilterKind kind) {
  static const InverseFilter gauss = make_inverse(FilterKind::Gaussian),
                             bh = make_inverse(FilterKind::BlackmanHarris);
  if (kind == FilterKind::Box) return nullptr;
  return kind == FilterKind::Gaussian ? &gauss : &bh;
}

double filter_radius(FilterKind kind) {
  return kind == FilterKind::Box ? 0.5 : kRadius;
}

double filter_value(FilterKind kind, double x) {
  const double a = std::abs(x);
  switch (kind) {
    case FilterKind::Box:
      return a <= 0.5 ? 1 : 0;
    case FilterKind::Gaussian:
      // pbrt-v4: the Gaussian less its value at the radius, so it meets 0 there.
      return a < kRadius ? std::max(0.0, gaussian(a) - gaussian(kRadius)) : 0;
    case FilterKind::BlackmanHarris: {
      // The 4-term Blackman–Harris window (Harris 1978) centred on 0, over [−r, r].
      if (a >= kRadius) return 0;
      const double t = std::numbers::pi * a / kRadius;
      return 0.35875 + 0.48829 * std::cos(t) + 0.14128 * std::cos(2 * t) +
             0.01168 * std::cos(3 * t);
    }
  }
  return 0;
}

}  // namespace wingbeat::render
