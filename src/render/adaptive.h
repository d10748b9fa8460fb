// Adaptive sampling's stopping rule, as Cycles' adaptive sampling uses it: a
// pixel stops taking samples once its estimated error falls below the
// scene's noise_threshold. Decided per pixel from that pixel's own samples
// only, so the image stays independent of tiles and threads.
#pragma once

#include <algorithm>
#include <cmath>

namespace wingbeat::render {

// The running sums of one pixel's sample luminances.
struct SampleMoments {
  double sum = 0, sum_sq = 0;
  int n = 0;
  void add(double v) { sum += v, sum_sq += v * v, ++n; }
  void merge(const SampleMoments& o) { sum += o.sum, sum_sq += o.sum_sq, n += o.n; }
};

// The relative standard error of the pixel's mean: √(s²/n) / mean, with the
// sample variance s² (Bessel-corrected) and the mean floored at 1/1000 so
// that a black pixel is not divided by zero. Treats the samples as
// independent; the stratified sampler's true error is smaller, so the rule
// errs on the side of more samples.
inline double relative_error(const SampleMoments& m) {
  if (m.n < 2) return 1e30;
  const double mean = m.sum / m.n;
  const double var = std::max(0.0, (m.sum_sq - m.sum * mean) / (m.n - 1));
  return std::sqrt(var / m.n) / std::max(mean, 1e-3);
}

// How many samples a pixel takes first, before any is allowed to stop, and
// then between two checks: min_spp (0: 16), never more than spp.
inline int adaptive_batch(int min_spp, int spp) {
  return std::clamp(min_spp > 0 ? min_spp : 16, 1, spp);
}

}  // namespace wingbeat::render
