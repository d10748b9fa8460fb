#include "render/sample_rays.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "render/vector_libm.h"

namespace wingbeat::render {
namespace {

// Four lanes of doubles; GCC's vector extensions give + − × ÷ lane by lane,
// as two SSE2 instructions each or one AVX one.
using D4 = double __attribute__((vector_size(32)));

// v / |v| per lane, as glm::normalize: v · (1 / sqrt(v · v)). Everything
// here is inlined into rays_avx or rays_sse2, so that D4 never crosses a
// call (its ABI differs with and without AVX).
template <bool kAvx>
[[gnu::always_inline]] inline void normalize4(D4& a, D4& b, D4& c) {
  const D4 d = (a * a + b * b) + c * c;
  D4 root;
  if constexpr (kAvx) {
    // _mm256_sqrt_pd will not inline into a template: the instruction itself.
    asm("vsqrtpd %1, %0" : "=x"(root) : "x"(d));
  } else {
    const __m128d lo = _mm_sqrt_pd(__m128d{d[0], d[1]}), hi = _mm_sqrt_pd(__m128d{d[2], d[3]});
    root = D4{lo[0], lo[1], hi[0], hi[1]};
  }
  const D4 inv = 1.0 / root;
  a = a * inv, b = b * inv, c = c * inv;
}

template <bool kAvx>
[[gnu::always_inline]] inline void rays4(const ShutterCameras& cams, const IntegratorSettings& st,
                                         const PixelSampler* samplers, int x, const int* xs, int y,
                                         std::uint32_t s, int count, Ray* out) {
  const Camera& ca = cams.open;
  const Camera& cb = cams.close;
  const double w = st.width, h = st.height;
  const glm::dvec3 dp = cb.position - ca.position, df = cb.forward - ca.forward, du = cb.up - ca.up;
  for (int i = 0; i < count; i += 4) {
    D4 px, py, t;
    float tf[4];
    for (int l = 0; l < 4; ++l) {
      const int k = std::min(i + l, count - 1);  // lanes past the end repeat the last pixel
      const glm::vec2 j = filter_sample(st.filter, samplers[k].get2(s, dim2::kPixel));
      tf[l] = st.motion_blur ? samplers[k].get1(s, dim1::kShutter) : 0.5f;
      px[l] = double(xs ? xs[k] : x + k) + j.x;
      py[l] = double(y) + j.y;
      t[l] = double(tf[l]);
    }
    D4 ox, oy, oz, fx, fy, fz, rx, ry, rz, ux, uy, uz;
    if (cams.moving) {
      // Camera::ray_between, operation for operation.
      ox = ca.position.x + dp.x * t;
      oy = ca.position.y + dp.y * t;
      oz = ca.position.z + dp.z * t;
      fx = ca.forward.x + df.x * t;
      fy = ca.forward.y + df.y * t;
      fz = ca.forward.z + df.z * t;
      normalize4<kAvx>(fx, fy, fz);
      const D4 vx = ca.up.x + du.x * t, vy = ca.up.y + du.y * t, vz = ca.up.z + du.z * t;
      rx = fy * vz - vy * fz, ry = fz * vx - vz * fx, rz = fx * vy - vx * fy;
      normalize4<kAvx>(rx, ry, rz);
      ux = ry * fz - fy * rz, uy = rz * fx - fz * rx, uz = rx * fy - fx * ry;
    } else {
      const auto set = [](D4& a, D4& b, D4& c, const glm::dvec3& v) {
        a = D4{v.x, v.x, v.x, v.x}, b = D4{v.y, v.y, v.y, v.y}, c = D4{v.z, v.z, v.z, v.z};
      };
      set(ox, oy, oz, ca.position);
      set(fx, fy, fz, ca.forward);
      set(rx, ry, rz, ca.right);
      set(ux, uy, uz, ca.up);
    }
    const D4 sx = (2.0 * px / w - 1.0) * ca.tan_half_fov * ca.aspect;
    const D4 sy = (1.0 - 2.0 * py / h) * ca.tan_half_fov;
    D4 dx = (fx + sx * rx) + sy * ux, dy = (fy + sx * ry) + sy * uy, dz = (fz + sx * rz) + sy * uz;
    normalize4<kAvx>(dx, dy, dz);
    for (int l = 0; l < 4 && i + l < count; ++l) {
      Ray& r = out[i + l];
      r = Ray{};
      r.org = glm::vec3(float(ox[l]), float(oy[l]), float(oz[l]));
      r.dir = glm::vec3(float(dx[l]), float(dy[l]), float(dz[l]));
      r.time = tf[l];
    }
  }
}

// AVX, not FMA: a fused multiply-add would round differently from
// primary_ray's separate multiply and add.
[[gnu::target("avx")]] void rays_avx(const ShutterCameras& cams, const IntegratorSettings& st,
                                     const PixelSampler* samplers, int x, const int* xs, int y,
                                     std::uint32_t s, int count, Ray* out) {
  rays4<true>(cams, st, samplers, x, xs, y, s, count, out);
}

void rays_sse2(const ShutterCameras& cams, const IntegratorSettings& st,
               const PixelSampler* samplers, int x, const int* xs, int y, std::uint32_t s,
               int count, Ray* out) {
  rays4<false>(cams, st, samplers, x, xs, y, s, count, out);
}

}  // namespace

void primary_rays(const ShutterCameras& cams, const IntegratorSettings& st,
                  const PixelSampler* samplers, int x, int y, std::uint32_t s, int count, Ray* out,
                  const int* xs) {
  static const bool avx = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx") != 0;
  }();
  (avx ? rays_avx : rays_sse2)(cams, st, samplers, x, xs, y, s, count, out);
}

namespace {

using F4 = float __attribute__((vector_size(16)));  // __m128, with + − × ÷

[[gnu::always_inline]] inline F4 sqrt_ps(F4 v) {
  return _mm_sqrt_ps(v);
}
// std::max(a, b) is (a < b) ? b : a, which is maxps(b, a).
[[gnu::always_inline]] inline F4 max_of(F4 a, F4 b) {
  return _mm_max_ps(b, a);
}
// glm::normalize: v · (1 / sqrt(v · v)).
[[gnu::always_inline]] inline void normalize4f(F4& x, F4& y, F4& z) {
  const F4 inv = 1.0f / sqrt_ps((x * x + y * y) + z * z);
  x = x * inv, y = y * inv, z = z * inv;
}

}  // namespace

void shadow_rays4(const Environment& env, const Lane* const* lane,
                  const PixelSampler* const* sampler, const std::uint32_t* s, const float* time,
                  int n, Ray* sun, Ray* sky) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  constexpr float kTwoPi = 2 * std::numbers::pi_v<float>;
  F4 px, py, pz, nx, ny, nz, u1x, u1y, u2x, u2y;
  for (int l = 0; l < 4; ++l) {
    const int k = std::min(l, n - 1);  // lanes past the end repeat the last one
    const Lane& a = *lane[k];
    px[l] = a.position.x, py[l] = a.position.y, pz[l] = a.position.z;
    nx[l] = a.surface.normal.x, ny[l] = a.surface.normal.y, nz[l] = a.surface.normal.z;
    const glm::vec2 u1 = sampler[k]->get2(s[k], dim2::kSun),
                    u2 = sampler[k]->get2(s[k], dim2::kSky);
    u1x[l] = u1.x, u1y[l] = u1.y, u2x[l] = u2.x, u2y[l] = u2.y;
  }
  const F4 zero = {0, 0, 0, 0}, one = {1, 1, 1, 1};
  // offset_scale and the origin.
  const auto fabs4 = [](F4 v) { return F4(_mm_andnot_ps(F4{-0.0f, -0.0f, -0.0f, -0.0f}, v)); };
  const F4 m = max_of(max_of(fabs4(px), fabs4(py)), fabs4(pz));
  const F4 off = 1e-4f * max_of(one, m * 0.1f);
  const F4 ox = px + nx * off, oy = py + ny * off, oz = pz + nz * off;
  // Environment::sample_sun.
  const F4 cos_t = 1.0f - u1x * (1.0f - env.sun_cos_radius);
  const F4 sin_t = sqrt_ps(max_of(zero, 1.0f - cos_t * cos_t));
  const F4 phi1 = kTwoPi * u1y, phi2 = kTwoPi * u2y;
  const F4 c1 = cos4(phi1), s1 = sin4(phi1), c2 = cos4(phi2), s2 = sin4(phi2);
  const glm::vec3 &sd = env.sun_direction, &st = env.sun_tangent, &sb = env.sun_bitangent;
  F4 sx = sd.x * cos_t + (st.x * c1 + sb.x * s1) * sin_t;
  F4 sy = sd.y * cos_t + (st.y * c1 + sb.y * s1) * sin_t;
  F4 sz = sd.z * cos_t + (st.z * c1 + sb.z * s1) * sin_t;
  normalize4f(sx, sy, sz);
  // sample_cosine_hemisphere, with basis().
  const F4 r = sqrt_ps(u2x);
  const F4 sign = F4(_mm_or_ps(_mm_and_ps(F4{-0.0f, -0.0f, -0.0f, -0.0f}, nz), one));
  const F4 a = -1.0f / (sign + nz);
  const F4 c = nx * ny * a;
  const F4 tx = 1.0f + sign * nx * nx * a, ty = sign * c, tz = -sign * nx;
  const F4 bx = c, by = sign + ny * ny * a, bz = -ny;
  const F4 z = sqrt_ps(max_of(zero, 1.0f - u2x));
  const F4 rc = r * c2, rs = r * s2;
  F4 hx = (tx * rc + bx * rs) + nx * z;
  F4 hy = (ty * rc + by * rs) + ny * z;
  F4 hz = (tz * rc + bz * rs) + nz * z;
  normalize4f(hx, hy, hz);
  for (int l = 0; l < n; ++l) {
    const glm::vec3 org(ox[l], oy[l], oz[l]);
    sun[l] = {org, glm::vec3(sx[l], sy[l], sz[l]), 0, kInf, time[l]};
    sky[l] = {org, glm::vec3(hx[l], hy[l], hz[l]), 0, kInf, time[l]};
  }
}

}  // namespace wingbeat::render
