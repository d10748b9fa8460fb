// sin, cos and pow four floats at a time from glibc's libmvec (the vector
// variants GCC calls for `#pragma omp simd` loops; -lmvec), instead of four
// scalar libm calls: the shadow-ray set-up and shade4 called sincosf and
// powf once per lane, 9 % of a frame in perf. libmvec is within 4 ulp where
// scalar libm is within 1, so pixels may move in their last bits; each is a
// pure function of its input, so threads and runs still give the same bytes.
#pragma once

#include <xmmintrin.h>

extern "C" {
// glibc's vector ABI names (x86_64 "b" = SSE, N4 = four lanes, v = vector argument).
__m128 _ZGVbN4v_sinf(__m128 x);
__m128 _ZGVbN4v_cosf(__m128 x);
__m128 _ZGVbN4vv_powf(__m128 x, __m128 y);
}

namespace wingbeat::render {

inline __m128 sin4(__m128 x) {
  return _ZGVbN4v_sinf(x);
}
inline __m128 cos4(__m128 x) {
  return _ZGVbN4v_cosf(x);
}
inline __m128 pow4(__m128 x, __m128 y) {
  return _ZGVbN4vv_powf(x, y);
}

}  // namespace wingbeat::render
