#include "render/sample_rays.h"

#include <immintrin.h>

#include <algorithm>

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
                                         const PixelSampler* samplers, int x, int y,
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
      const glm::vec2 j = samplers[k].get2(s, 0);
      tf[l] = st.motion_blur ? samplers[k].get1(s, 0) : 0.5f;
      px[l] = double(x + k) + j.x;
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
                                     const PixelSampler* samplers, int x, int y, std::uint32_t s,
                                     int count, Ray* out) {
  rays4<true>(cams, st, samplers, x, y, s, count, out);
}

void rays_sse2(const ShutterCameras& cams, const IntegratorSettings& st,
               const PixelSampler* samplers, int x, int y, std::uint32_t s, int count, Ray* out) {
  rays4<false>(cams, st, samplers, x, y, s, count, out);
}

}  // namespace

void primary_rays(const ShutterCameras& cams, const IntegratorSettings& st,
                  const PixelSampler* samplers, int x, int y, std::uint32_t s, int count,
                  Ray* out) {
  static const bool avx = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx") != 0;
  }();
  (avx ? rays_avx : rays_sse2)(cams, st, samplers, x, y, s, count, out);
}

}  // namespace wingbeat::render
