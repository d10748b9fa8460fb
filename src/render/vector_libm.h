// sin and cos of a turn and pow, on GCC vector types of any width (F4 for
// SSE, F8 for AVX or pairs of SSE), from polynomials written out in plain
// multiplies and adds: the same operations in the same order at every width
// and on every x86-64, so lanes give the same bits wherever they run.
// These replaced glibc's libmvec calls (four lanes per call, 5 % of a frame
// in perf: the call, its range reduction for any argument, and the
// shuffles to and from an eight-lane register; issue 15), which are within
// 4 ulp; these are within a few float ulps of the true values on the
// ranges the renderer uses (tests/render_test.cpp checks them).
#pragma once

#include <numbers>

// Everything here is inlined into the AVX and SSE kernels, never called
// across a real call, so GCC's note that an F8's ABI differs with and
// without AVX does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace wingbeat::render::vmath {

// sin(2π·u) and cos(2π·u) for u in [0, 1]: the turn cut into quarters
// (4u − k exact, k the nearest quarter), the angle θ = (4u − k)·π/2 within
// ±π/4, Taylor series to θ¹¹ and θ¹² (truncation below 2e-9), then rotated
// by k quarters.
// Integer work stays in float lanes (whole numbers, exact) and bit masks:
// AVX without AVX2 has no eight-lane integer compare, shift or add, and GCC
// would take those one lane at a time.
template <class V>
using MaskOf = decltype(V{} < V{});

// sin(2π·u) and cos(2π·u) for u in [0, 1]: the turn cut into quarters
// (4u − k exact, k the nearest quarter), the angle θ = (4u − k)·π/2 within
// ±π/4, Taylor series to θ¹¹ and θ¹² (truncation below 2e-9), then rotated
// by k quarters.
template <class V>
[[gnu::always_inline]] inline void sincos_turn(const V& u, V& s, V& c) {
  using I = MaskOf<V>;
  const V q = u * 4.0f;
  // q ≥ 0: truncation of q + ½ rounds to the nearest quarter, 0 … 4.
  const V k = __builtin_convertvector(__builtin_convertvector(q + 0.5f, I), V);
  const V t = (q - k) * (std::numbers::pi_v<float> / 2);
  const V t2 = t * t;
  // Horner's form of the series; x · (1 / n) keeps divisions out.
  const auto step = [&t2](float inv_n, const V& rest) { return 1.0f - t2 * inv_n * rest; };
  const V one = V{} + 1.0f;
  const V sin_t =
      t * step(1.0f / 6, step(1.0f / 20, step(1.0f / 42, step(1.0f / 72, step(1.0f / 110, one)))));
  const V cos_t =
      step(1.0f / 2, step(1.0f / 12, step(1.0f / 30, step(1.0f / 56, step(1.0f / 90, one)))));
  // k = 1: (cos, −sin); 2: (−sin, −cos); 3: (−cos, sin); 4 as 0.
  const I k1 = k == 1.0f, k2 = k == 2.0f, k3 = k == 3.0f;
  const I odd = k1 | k3;
  const V sa = odd ? cos_t : sin_t, ca = odd ? sin_t : cos_t;
  s = (k2 | k3) ? -sa : sa;
  c = (k1 | k2) ? -ca : ca;
}

// x^y for x in [0, 1] (up to a rounding above) and y ≥ 0 (the Blinn–Phong
// lobe: a clamped cosine to a shininess), as exp2(y·log2 x): log2 from the
// exponent bits and the series of ln((1 + s)/(1 − s)) on the mantissa in
// [√½, √2) (to s¹¹: below 2e-11), exp2 of the fraction by its Taylor series
// (to g⁸: below 3e-10) and the exponent bits back. pow(x, 0) = 1,
// pow(0, y > 0) = 0, results below 2^−126 flush to 0 as the render's FTZ does.
template <class V>
[[gnu::always_inline]] inline V pow_nonneg(const V& x, const V& y) {
  using I = MaskOf<V>;
  const I bits = I(x);
  // The exponent field as a whole float (a multiple of 2^23, exact), the mantissa in [1, 2).
  V e = __builtin_convertvector(bits & 0x7f800000, V) * (1.0f / 8388608) - 127.0f;
  V m = V((bits & 0x7fffff) | 0x3f800000);
  const I high = m > std::numbers::sqrt2_v<float>;
  m = high ? m * 0.5f : m;
  e = high ? e + 1.0f : e;
  const V s = (m - 1.0f) / (m + 1.0f), s2 = s * s;
  const V ln_m =
      2.0f * s *
      (1.0f +
       s2 * (1.0f / 3 + s2 * (1.0f / 5 + s2 * (1.0f / 7 + s2 * (1.0f / 9 + s2 * (1.0f / 11))))));
  V z = y * (e + ln_m * std::numbers::log2e_v<float>);  // ≤ 0 for x ≤ 1
  z = z < -126.0f ? V{} - 126.0f : z;
  z = z > 0.5f ? V{} + 0.5f : z;  // x is at most a rounding above 1
  // n = the whole number nearest z (0.5 − z ≥ 0, so truncation is floor), z − n in [−½, ½].
  const V n = -__builtin_convertvector(__builtin_convertvector(0.5f - z, I), V);
  const V g = (z - n) * std::numbers::ln2_v<float>;
  // 1 + g(1 + g/2(1 + g/3(…))), x · (1 / k) for x / k.
  V exp_g = V{} + 1.0f;
  for (int k = 8; k >= 1; --k) exp_g = 1.0f + g * (1.0f / static_cast<float>(k)) * exp_g;
  // 2^n from its exponent field, (n + 127)·2^23 as an integer (exact).
  const V two_n = V(__builtin_convertvector((n + 127.0f) * 8388608.0f, I));
  const V p = x > 0 ? (z > -126.0f ? exp_g * two_n : V{}) : V{};
  return y == 0 ? V{} + 1.0f : p;
}

}  // namespace wingbeat::render::vmath

#pragma GCC diagnostic pop
