#include "render/sample_rays.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "render/vector_libm.h"

namespace wingbeat::render {
namespace {

// Eight lanes of floats; GCC's vector extensions give + − × ÷ lane by lane,
// as two SSE instructions each or one AVX one. Everything here is inlined
// into rays_avx or rays_sse, so that F8 never crosses a call (its ABI
// differs with and without AVX).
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

// v / |v| per lane, as glm::normalize: v · (1 / sqrt(v · v)).
template <bool kAvx>
[[gnu::always_inline]] inline void normalize8(F8& a, F8& b, F8& c) {
  F8 root;
  sqrt8<kAvx>((a * a + b * b) + c * c, root);
  const F8 inv = 1.0f / root;
  a = a * inv, b = b * inv, c = c * inv;
}

// Camera::ray_between (or Camera::ray) in float, eight pixels at a time: the
// double version cost three dependent square roots and divisions a ray at
// four lanes (10 % of a frame). Float moves a direction by an ulp or two, far
// below a pixel's footprint (the ground is filtered over it).
// Lanes [i, i + 8) of a block from eight rays: each field one store of
// eight floats (i is 0 or 8); from 0 to 1e30, as Ray's defaults.
[[gnu::always_inline]] inline void store_rays8(const F8& ox, const F8& oy, const F8& oz,
                                               const F8& dx, const F8& dy, const F8& dz,
                                               const F8& t, int i, RayBlock& b) {
  const Ray defaults;
  const auto put = [i](float* field, const F8& v) { std::memcpy(field + i, &v, sizeof v); };
  put(b.org_x, ox), put(b.org_y, oy), put(b.org_z, oz), put(b.dir_x, dx), put(b.dir_y, dy);
  put(b.dir_z, dz), put(b.time, t);
  for (int l = 0; l < 8; ++l) {
    b.tnear[i + l] = defaults.tnear, b.tfar[i + l] = defaults.tfar;
    b.mask[i + l] = ~0u, b.id[i + l] = unsigned(i + l), b.flags[i + l] = 0;
  }
}

using D4 = double __attribute__((vector_size(32)));
using I8 = int __attribute__((vector_size(32)));

// PixelSampler's fract of (rotation + step) for eight pixels at once: the
// same double addition and truncation lane by lane (so the same bits as
// get2 and get1), the half-lanes in packed doubles.
template <bool kAvx>
[[gnu::always_inline]] inline void fract8(const F8& rotation, double step, F8& out) {
  for (int h = 0; h < 8; h += 4) {
    const D4 x = D4{double(rotation[h]), double(rotation[h + 1]), double(rotation[h + 2]),
                    double(rotation[h + 3])} +
                 step;
    D4 whole;
    if constexpr (kAvx) {
      asm("vroundpd $3, %1, %0" : "=x"(whole) : "x"(x));  // towards zero, as the int casts
    } else {
      for (int l = 0; l < 4; ++l) whole[l] = std::trunc(x[l]);
    }
    const D4 f = x - whole;
    for (int l = 0; l < 4; ++l) out[h + l] = static_cast<float>(f[l]);
  }
  out = out < 1.0f ? out : F8{};
}

// InverseFilter::offset of eight u at once (the two loads per lane stay
// scalar: AVX has no gather), plus the centre's 0.5 as filter_sample adds it.
template <bool kAvx>
[[gnu::always_inline]] inline void filter8(const InverseFilter& table, F8& u) {
  const F8 f = u * float(InverseFilter::kCells);
  const I8 k = __builtin_convertvector(f, I8);  // truncation, as static_cast<int>
  F8 v0, v1;
  for (int l = 0; l < 8; ++l) v0[l] = table.value[k[l]], v1[l] = table.value[k[l] + 1];
  u = 0.5f + (v0 + (v1 - v0) * (f - __builtin_convertvector(k, F8)));
}

template <bool kAvx>
[[gnu::always_inline]] inline void rays8(const ShutterCameras& cams, const IntegratorSettings& st,
                                         const PixelSampler* samplers, int x, const int* xs, int y,
                                         std::uint32_t s, int count, Ray* out, RayBlock* block) {
  const FloatCamera c(cams, st);
  const InverseFilter* filter = inverse_filter(st.filter);
  // PixelSampler::get2 and get1 at sample s: the step is the same for every pixel.
  const double n = s + 1;
  const double step_x = PixelSampler::kR2Step[0] * n, step_y = PixelSampler::kR2Step[1] * n,
               step_t = PixelSampler::kGoldenStep * n;
  for (int i = 0; i < count; i += 8) {
    F8 jx, jy, t, px;
    for (int l = 0; l < 8; ++l) {
      const int k = std::min(i + l, count - 1);  // lanes past the end repeat the last pixel
      jx[l] = samplers[k].rotation2(dim2::kPixel, 0);
      jy[l] = samplers[k].rotation2(dim2::kPixel, 1);
      t[l] = samplers[k].shutter_rotation();
      px[l] = float(2 * (xs ? xs[k] : x + k) - st.width);
    }
    fract8<kAvx>(jx, step_x, jx);
    fract8<kAvx>(jy, step_y, jy);
    if (st.motion_blur)
      fract8<kAvx>(t, step_t, t);
    else
      t = F8{} + 0.5f;
    if (filter) filter8<kAvx>(*filter, jx), filter8<kAvx>(*filter, jy);
    // (2·(x + j) / w − 1)·tan·aspect with the integer part exact.
    const F8 sx = (px + 2 * jx) * c.kx;
    const F8 sy = (float(st.height - 2 * y) - 2 * jy) * c.ky;
    F8 ox, oy, oz, fx, fy, fz, rx, ry, rz, ux, uy, uz;
    if (cams.moving) {
      // Camera::ray_between, in float.
      ox = c.p.x + c.dp.x * t, oy = c.p.y + c.dp.y * t, oz = c.p.z + c.dp.z * t;
      fx = c.f.x + c.df.x * t, fy = c.f.y + c.df.y * t, fz = c.f.z + c.df.z * t;
      normalize8<kAvx>(fx, fy, fz);
      const F8 vx = c.u.x + c.du.x * t, vy = c.u.y + c.du.y * t, vz = c.u.z + c.du.z * t;
      rx = fy * vz - vy * fz, ry = fz * vx - vz * fx, rz = fx * vy - vx * fy;
      normalize8<kAvx>(rx, ry, rz);
      ux = ry * fz - fy * rz, uy = rz * fx - fz * rx, uz = rx * fy - fx * ry;
    } else {
      const auto set = [](F8& a, F8& b, F8& d, const glm::vec3& v) {
        for (int l = 0; l < 8; ++l) a[l] = v.x, b[l] = v.y, d[l] = v.z;
      };
      set(ox, oy, oz, c.p);
      set(fx, fy, fz, c.f);
      set(rx, ry, rz, c.r);
      set(ux, uy, uz, c.u);
    }
    F8 dx = (fx + sx * rx) + sy * ux, dy = (fy + sx * ry) + sy * uy, dz = (fz + sx * rz) + sy * uz;
    normalize8<kAvx>(dx, dy, dz);
    if (block) store_rays8(ox, oy, oz, dx, dy, dz, t, i, *block);
    for (int l = 0; l < 8 && i + l < count; ++l) {
      Ray& r = out[i + l];
      r = Ray{};
      r.org = glm::vec3(ox[l], oy[l], oz[l]);
      r.dir = glm::vec3(dx[l], dy[l], dz[l]);
      r.time = t[l];
    }
  }
}

// AVX, not FMA: a fused multiply-add would round differently from the SSE
// path's separate multiply and add, and machines would disagree.
[[gnu::target("avx")]] void rays_avx(const ShutterCameras& cams, const IntegratorSettings& st,
                                     const PixelSampler* samplers, int x, const int* xs, int y,
                                     std::uint32_t s, int count, Ray* out, RayBlock* block) {
  rays8<true>(cams, st, samplers, x, xs, y, s, count, out, block);
}

void rays_sse(const ShutterCameras& cams, const IntegratorSettings& st,
              const PixelSampler* samplers, int x, const int* xs, int y, std::uint32_t s, int count,
              Ray* out, RayBlock* block) {
  rays8<false>(cams, st, samplers, x, xs, y, s, count, out, block);
}

}  // namespace

void primary_rays(const ShutterCameras& cams, const IntegratorSettings& st,
                  const PixelSampler* samplers, int x, int y, std::uint32_t s, int count, Ray* out,
                  const int* xs, RayBlock* block) {
  static const bool avx = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx") != 0;
  }();
  (avx ? rays_avx : rays_sse)(cams, st, samplers, x, xs, y, s, count, out, block);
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

// Four rays into lanes [lane0, lane0 + 4) of a block (lane0 a multiple of
// four, so each field is one aligned store), from 0 to infinity, every mask
// bit set.
[[gnu::always_inline]] inline void store_rays4(F4 ox, F4 oy, F4 oz, F4 dx, F4 dy, F4 dz, F4 t,
                                               int lane0, RayBlock& b) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const auto put = [lane0](float* field, F4 v) { _mm_store_ps(field + lane0, v); };
  put(b.org_x, ox), put(b.org_y, oy), put(b.org_z, oz), put(b.tnear, F4{0, 0, 0, 0});
  put(b.dir_x, dx), put(b.dir_y, dy), put(b.dir_z, dz), put(b.time, t);
  put(b.tfar, F4{kInf, kInf, kInf, kInf});
  for (int l = 0; l < 4; ++l)
    b.mask[lane0 + l] = ~0u, b.id[lane0 + l] = unsigned(lane0 + l), b.flags[lane0 + l] = 0;
}

}  // namespace

void shadow_rays4(const Environment& env, const Lane* const* lane,
                  const PixelSampler* const* sampler, const std::uint32_t* s, const float* time,
                  int n, RayBlock& sun, RayBlock& sky, int lane0) {
  constexpr float kTwoPi = 2 * std::numbers::pi_v<float>;
  F4 px, py, pz, nx, ny, nz, u1x, u1y, u2x, u2y, t;
  for (int l = 0; l < 4; ++l) {
    const int k = std::min(l, n - 1);  // lanes past the end repeat the last one
    const Lane& a = *lane[k];
    px[l] = a.position.x, py[l] = a.position.y, pz[l] = a.position.z;
    nx[l] = a.surface.normal.x, ny[l] = a.surface.normal.y, nz[l] = a.surface.normal.z;
    const glm::vec2 u1 = sampler[k]->get2(s[k], dim2::kSun),
                    u2 = sampler[k]->get2(s[k], dim2::kSky);
    u1x[l] = u1.x, u1y[l] = u1.y, u2x[l] = u2.x, u2y[l] = u2.y;
    t[l] = time[k];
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
  store_rays4(ox, oy, oz, sx, sy, sz, t, lane0, sun);
  store_rays4(ox, oy, oz, hx, hy, hz, t, lane0, sky);
}

void shadow_rays4(const Environment& env, const Lane* const* lane,
                  const PixelSampler* const* sampler, const std::uint32_t* s, const float* time,
                  int n, Ray* sun, Ray* sky) {
  RayBlock sun4, sky4;
  shadow_rays4(env, lane, sampler, s, time, n, sun4, sky4, 0);
  const auto ray = [](const RayBlock& b, int l) {
    return Ray{{b.org_x[l], b.org_y[l], b.org_z[l]},
               {b.dir_x[l], b.dir_y[l], b.dir_z[l]},
               b.tnear[l],
               b.tfar[l],
               b.time[l]};
  };
  for (int l = 0; l < n; ++l) sun[l] = ray(sun4, l), sky[l] = ray(sky4, l);
}

}  // namespace wingbeat::render
