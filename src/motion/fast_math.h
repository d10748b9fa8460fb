// Sine, cosine and arc tangent for motion::pose, inline. glibc's versions
// are correctly rounded and take 100-400 instructions a call (atan2 most);
// a pose makes about ten such calls, which were a third of its time. These
// use fdlibm's polynomials (Sun's, as in FreeBSD's libm) without its
// refinement steps: within 2 ulp of the exact value for the angles a pose
// meets (|x| < 1e5 rad), so poses move by ~1e-16 relative, far below the
// 1e-9 the tests and the scene format care about.
#pragma once

#include <cmath>
#include <numbers>

namespace wingbeat::motion::fast {

namespace detail {

// sin and cos on [-π/4, π/4] (fdlibm __kernel_sin, __kernel_cos).
inline double kernel_sin(double x) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = x * x;
  const double r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  return x + x * z * (S1 + z * r);
}

inline double kernel_cos(double x) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x;
  const double r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  // 1 − z/2 + z·r, with the subtraction split so that the large part stays exact.
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  return w + (((1.0 - w) - hz) + z * r);
}

// t·(s1 + s2) of fdlibm s_atan, so that atan(t) ≈ t − atan_poly(t) for |t| < 7/16.
inline double atan_poly(double t) {
  constexpr double aT[] = {
      3.33333333333329318027e-01,  -1.99999999998764832476e-01, 1.42857142725034663711e-01,
      -1.11111104054623557880e-01, 9.09088713343650656196e-02,  -7.69187620504482999495e-02,
      6.66107313738753120669e-02,  -5.83357013379057348645e-02, 4.97687799461593236017e-02,
      -3.65315727442169155270e-02, 1.62858201153657823623e-02};
  const double z = t * t, w = z * z;
  const double s1 =
      z * (aT[0] + w * (aT[2] + w * (aT[4] + w * (aT[6] + w * (aT[8] + w * aT[10])))));
  const double s2 = w * (aT[1] + w * (aT[3] + w * (aT[5] + w * (aT[7] + w * aT[9]))));
  return t * (s1 + s2);
}

}  // namespace detail

// x = k·π/2 + r with |r| ≤ π/4, for |x| < 1e5, reduced in two parts
// (Cody–Waite): k·π/2's leading part is exact for such k. Returns k mod 4.
inline int reduce(double x, double& r) {
  constexpr double kTwoOverPi = 2 / std::numbers::pi;
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // first 33 bits of π/2
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // π/2 − kPio2Hi
  // Round to nearest (ties to even, as nearbyint in the default rounding
  // mode) by adding and removing 1.5·2⁵², without a call into libm.
  constexpr double kShift = 6755399441055744.0;
  const double k = (x * kTwoOverPi + kShift) - kShift;
  r = (x - k * kPio2Hi) - k * kPio2Lo;
  return static_cast<int>(static_cast<long long>(k) & 3);
}

inline void sincos(double x, double& s, double& c) {
  double r;
  const int quadrant = reduce(x, r);
  const double sr = detail::kernel_sin(r), cr = detail::kernel_cos(r);
  switch (quadrant) {
    case 0:
      s = sr, c = cr;
      break;
    case 1:
      s = cr, c = -sr;
      break;
    case 2:
      s = -sr, c = -cr;
      break;
    default:
      s = -cr, c = sr;
      break;
  }
}

inline double sin(double x) {
  double r;
  const int quadrant = reduce(x, r);
  const double v = quadrant & 1 ? detail::kernel_cos(r) : detail::kernel_sin(r);
  return quadrant & 2 ? -v : v;
}

inline double cos(double x) {
  double r;
  const int quadrant = reduce(x, r);
  const double v = quadrant & 1 ? detail::kernel_sin(r) : detail::kernel_cos(r);
  return (quadrant + 1) & 2 ? -v : v;
}

// atan(x) for any finite x (fdlibm s_atan's argument reduction).
inline double atan(double x) {
  constexpr double atanhi[] = {4.63647609000806093515e-01, 7.85398163397448278999e-01,
                               9.82793723247329054082e-01, 1.57079632679489655800e+00};
  constexpr double atanlo[] = {2.26987774529616870924e-17, 3.06161699786838301793e-17,
                               1.39033110312309984516e-17, 6.12323399573676603587e-17};
  const double a = std::abs(x);
  double r;
  if (a < 0.4375) {
    r = a - detail::atan_poly(a);
  } else {
    int id;
    double t;
    if (a < 0.6875) {
      id = 0, t = (2.0 * a - 1.0) / (2.0 + a);
    } else if (a < 1.1875) {
      id = 1, t = (a - 1.0) / (a + 1.0);
    } else if (a < 2.4375) {
      id = 2, t = (a - 1.5) / (1.0 + 1.5 * a);
    } else {
      id = 3, t = -1.0 / a;
    }
    // atan(a) = atan(c) + atan(t) for the interval's centre c, in parts.
    r = atanhi[id] - ((detail::atan_poly(t) - atanlo[id]) - t);
  }
  return x < 0 ? -r : r;
}

// atan2(y, x) for finite arguments, the signs of both choosing the quadrant.
inline double atan2(double y, double x) {
  constexpr double kPi = std::numbers::pi, kHalfPi = std::numbers::pi / 2;
  if (x == 0) {
    if (y == 0) return std::signbit(x) ? std::copysign(kPi, y) : y;
    return y > 0 ? kHalfPi : -kHalfPi;
  }
  if (y == 0) return std::signbit(x) ? std::copysign(kPi, y) : y;
  const double a = atan(std::abs(y / x));
  if (x > 0) return y > 0 ? a : -a;
  return y > 0 ? kPi - a : a - kPi;
}

// asin(x) for |x| ≤ 1.
inline double asin(double x) {
  return atan2(x, std::sqrt((1 - x) * (1 + x)));
}

}  // namespace wingbeat::motion::fast
