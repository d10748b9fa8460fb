// Per-pixel random numbers hashed from (seed, frame, pixel, sample), never
// from a thread or tile, so an image does not depend on how it was split.
#pragma once

#include <cstdint>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <glm/vec2.hpp>

namespace wingbeat::render {

// A 32-bit integer hash with good avalanche (Wellons' lowbias32).
inline std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

inline std::uint32_t hash_combine(std::uint32_t h, std::uint32_t v) {
  return hash32(h ^ (v + 0x9e3779b9U + (h << 6) + (h >> 2)));
}

inline float to_unit_float(std::uint32_t x) {
  return static_cast<float>(x >> 8) * (1.0f / 16777216.0f);  // [0, 1) with 24 bits
}

// The sampler's dimensions, one name per decision a sample makes: pairs for
// get2 and single dimensions for get1. A new decision takes a new number so
// that it does not correlate with the others.
namespace dim2 {
inline constexpr std::uint32_t kPixel = 0;  // position inside the pixel (jitter)
inline constexpr std::uint32_t kSun = 1;    // a direction inside the sun's disc
inline constexpr std::uint32_t kSky = 2;    // a cosine-weighted sky direction
inline constexpr std::uint32_t kCount = 3;  // pairs whose rotations are precomputed
}  // namespace dim2
namespace dim1 {
inline constexpr std::uint32_t kShutter = 0;  // time inside the shutter interval
}  // namespace dim1

// Samples of one pixel: an R2 low-discrepancy sequence over the sample index
// (well stratified for any sample count), rotated per pixel and per dimension
// by a hash (Cranley–Patterson), so neighbouring pixels do not correlate.
class PixelSampler {
 public:
  PixelSampler(std::uint32_t seed, std::uint32_t frame, std::uint32_t px, std::uint32_t py)
      : key_(hash_combine(hash_combine(hash_combine(hash32(seed), frame), px), py)) {
    // The rotations depend on the pixel and dimension only: hashed once
    // here, not at every sample.
    for (std::uint32_t pair = 0; pair < kPairs; ++pair) {
      const std::uint32_t r = hash_combine(key_, 2 * pair + 1);
      offset2_[pair][0] = to_unit_float(r);
      offset2_[pair][1] = to_unit_float(hash32(r));
    }
    offset1_ = to_unit_float(hash_combine(key_, 2 * dim1::kShutter + 1000));
  }

  // `pair` is a dim2 name, `dim` a dim1 name.
  glm::vec2 get2(std::uint32_t sample, std::uint32_t pair) const {
    constexpr double a1 = kR2Step[0], a2 = kR2Step[1];  // R2 (plastic number)
    double ox, oy;
    if (pair < kPairs) {
      ox = offset2_[pair][0], oy = offset2_[pair][1];
    } else {
      const std::uint32_t r = hash_combine(key_, 2 * pair + 1);
      ox = to_unit_float(r), oy = to_unit_float(hash32(r));
    }
#ifdef __SSE2__
    // Both dimensions in one SSE2 register. fract's int64 truncation is the
    // int32 one here: 0 ≤ ox + a·n < 2³¹ for n < 2³⁰.
    if (sample < (1u << 30)) {
      const double n = sample + 1;
      const __m128d x = _mm_set_pd(oy + a2 * n, ox + a1 * n);
      const __m128 f = _mm_cvtpd_ps(_mm_sub_pd(x, _mm_cvtepi32_pd(_mm_cvttpd_epi32(x))));
      const float fx = _mm_cvtss_f32(f), fy = _mm_cvtss_f32(_mm_shuffle_ps(f, f, 1));
      return {fx < 1.0f ? fx : 0.0f, fy < 1.0f ? fy : 0.0f};
    }
#endif
    return {fract(ox + a1 * (sample + 1)), fract(oy + a2 * (sample + 1))};
  }
  // The pixel's rotation of a dim2 pair (axis 0 or 1) and of the shutter:
  // get2 and get1 of many pixels at one sample are these plus one step each,
  // which sample_rays.cpp computes eight pixels at a time.
  float rotation2(std::uint32_t pair, int axis) const {
    return offset2_[pair][axis];
  }
  float shutter_rotation() const {
    return offset1_;
  }
  static constexpr double kR2Step[2] = {0.7548776662466927, 0.5698402909980532};
  static constexpr double kGoldenStep = 0.6180339887498949;

  float get1(std::uint32_t sample, std::uint32_t dim) const {
    constexpr double golden = kGoldenStep;
    const double o =
        dim == dim1::kShutter ? offset1_ : to_unit_float(hash_combine(key_, 2 * dim + 1000));
    return fract(o + golden * (sample + 1));
  }

 private:
  static constexpr std::uint32_t kPairs = dim2::kCount;
  static float fract(double x) {
    const float f = static_cast<float>(x - static_cast<double>(static_cast<std::int64_t>(x)));
    return f < 1.0f ? f : 0.0f;
  }
  std::uint32_t key_;
  float offset2_[kPairs][2];
  float offset1_;
};

}  // namespace wingbeat::render
