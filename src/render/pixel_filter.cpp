#include "render/pixel_filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace wingbeat::render {
namespace {

constexpr double kRadius = 1.5;  // pbrt-v4's Gaussian default, ~Cycles' 1.5 px
constexpr double kSigma = 0.5;   // pbrt-v4's Gaussian default
constexpr int kBins = 512;       // of the tabulated 1D distribution over [−r, r]
constexpr int kGuide = 2048;     // guide-table cells over u ∈ [0, 1), a power of two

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
    make_guide();
  }
  // guide[c]: the bin holding u = c / kGuide (Devroye's guide table), where
  // the search for any u in [c, c + 1) / kGuide starts.
  std::array<int, kGuide> guide{};
  void make_guide() {
    for (int c = 0; c < kGuide; ++c) guide[c] = bin_by_search(double(c) / kGuide);
  }
  // The last i with cdf[i] ≤ u, within [0, kBins − 1] (binary search).
  int bin_by_search(double u) const {
    const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
    return std::clamp(static_cast<int>(it - cdf.begin()) - 1, 0, kBins - 1);
  }
  // The same bin from the guide and a step or two forward: the binary
  // search's ten unpredictable branches were a visible part of every camera
  // ray. kGuide is a power of two, so c / kGuide ≤ u holds exactly and the
  // walk starts at or before the bin.
  int bin(double u) const {
    int i = guide[std::clamp(static_cast<int>(u * kGuide), 0, kGuide - 1)];
    while (i < kBins - 1 && cdf[i + 1] <= u) ++i;
    return i;
  }
  // An offset in [−r, r) for u in [0, 1): the bin, then linear inside it.
  double sample(double u) const {
    const int i = bin(u);
    const double width = cdf[i + 1] - cdf[i];
    const double f = width > 0 ? (u - cdf[i]) / width : 0.5;
    return -kRadius + 2 * kRadius * (i + f) / kBins;
  }
};

const Table& table(FilterKind kind) {
  static const Table gauss(FilterKind::Gaussian), bh(FilterKind::BlackmanHarris);
  return kind == FilterKind::Gaussian ? gauss : bh;
}

}  // namespace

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

glm::vec2 filter_sample(FilterKind kind, glm::vec2 u) {
  if (kind == FilterKind::Box) return u;
  const Table& t = table(kind);
  return {static_cast<float>(0.5 + t.sample(u.x)), static_cast<float>(0.5 + t.sample(u.y))};
}

}  // namespace wingbeat::render
