// Eight floats in GCC's vector extension (+ − × ÷ lane by lane: one AVX
// instruction, or two SSE ones) and the square root the AVX and SSE kernels
// of sample_rays.cpp and integrator.cpp share. Everything here is inlined
// into those kernels, so an F8 never crosses a real call (its ABI differs
// with and without AVX).
#pragma once

#include <xmmintrin.h>

namespace wingbeat::render::simd8 {

using F8 = float __attribute__((vector_size(32)));

template <bool kAvx>
[[gnu::always_inline]] inline void sqrt8(const F8& v, F8& root) {
  if constexpr (kAvx) {
    // _mm256_sqrt_ps will not inline into a template: the instruction itself.
    asm("vsqrtps %1, %0" : "=x"(root) : "x"(v));
  } else {
    const __m128 lo = _mm_sqrt_ps(__m128{v[0], v[1], v[2], v[3]}),
                 hi = _mm_sqrt_ps(__m128{v[4], v[5], v[6], v[7]});
    root = F8{lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]};
  }
}

}  // namespace wingbeat::render::simd8
