#include "render/sample_rays.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "render/simd8.h"
#include "render/vector_libm.h"

// F8 (eight floats, one AVX register) goes in and out of helpers that are
// inlined into the AVX and the SSE kernels, never across a real call, so
// GCC's note that its ABI differs with and without AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace wingbeat::render {
namespace {

// Eight lanes of floats (render/simd8.h). Everything here is inlined
// into rays_avx or rays_sse, so that F8 never crosses a call (its ABI
// differs with and without AVX).
using simd8::F8;
using simd8::sqrt8;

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
                                         std::uint32_t s, int count, Ray* out, RayBlock* block,
                                         const PrimaryArrays* arrays) {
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
      if (xs) px[l] = float(2 * xs[k] - st.width);
    }
    // 2x − w of pixels x + i … x + i + 7: whole numbers, exact in float (lanes
    // past the end are other pixels, never read).
    if (!xs) px = float(2 * (x + i) - st.width) + F8{0, 2, 4, 6, 8, 10, 12, 14};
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
    if (arrays) {
      const auto put = [i](float* field, const F8& v) { std::memcpy(field + i, &v, sizeof v); };
      put(arrays->ox, ox), put(arrays->oy, oy), put(arrays->oz, oz), put(arrays->dx, dx);
      put(arrays->dy, dy), put(arrays->dz, dz), put(arrays->time, t);
    }
    for (int l = 0; l < 8 && out && i + l < count; ++l) {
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
                                     std::uint32_t s, int count, Ray* out, RayBlock* block,
                                     const PrimaryArrays* arrays) {
  rays8<true>(cams, st, samplers, x, xs, y, s, count, out, block, arrays);
}

void rays_sse(const ShutterCameras& cams, const IntegratorSettings& st,
              const PixelSampler* samplers, int x, const int* xs, int y, std::uint32_t s, int count,
              Ray* out, RayBlock* block, const PrimaryArrays* arrays) {
  rays8<false>(cams, st, samplers, x, xs, y, s, count, out, block, arrays);
}

}  // namespace

void primary_rays(const ShutterCameras& cams, const IntegratorSettings& st,
                  const PixelSampler* samplers, int x, int y, std::uint32_t s, int count, Ray* out,
                  const int* xs, RayBlock* block, const PrimaryArrays* arrays) {
  static const bool avx = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx") != 0;
  }();
  (avx ? rays_avx : rays_sse)(cams, st, samplers, x, xs, y, s, count, out, block, arrays);
}

namespace {

using F4 = float __attribute__((vector_size(16)));  // __m128, with + − × ÷
using I4 = int __attribute__((vector_size(16)));

// The shadow-ray set-up on V = F4 (four lanes, SSE) or F8 (eight, AVX or
// pairs of SSE): the same IEEE float operations in the same order at either
// width, so both give the same bits. Helpers take V by reference (by value
// an F8 would change the ABI between the AVX and SSE builds, -Wpsabi).
template <bool kAvx>
[[gnu::always_inline]] inline void sqrt_v(const F4& v, F4& root) {
  root = _mm_sqrt_ps(v);
}
template <bool kAvx>
[[gnu::always_inline]] inline void sqrt_v(const F8& v, F8& root) {
  sqrt8<kAvx>(v, root);
}
// std::max(a, b), lane by lane: (a < b) ? b : a.
template <class V>
[[gnu::always_inline]] inline V max_v(const V& a, const V& b) {
  return a < b ? b : a;
}
// fabs: the sign bit cleared.
template <class V>
[[gnu::always_inline]] inline V fabs_v(const V& v) {
  using M = decltype(v < v);
  return V(M(v) & (M{} + 0x7fffffff));
}
// copysign(1, v).
template <class V>
[[gnu::always_inline]] inline V sign_v(const V& v) {
  using M = decltype(v < v);
  return V((M(v) & (M{} + int(0x80000000u))) | M(V{} + 1.0f));
}
// glm::normalize: v · (1 / sqrt(v · v)).
template <bool kAvx, class V>
[[gnu::always_inline]] inline void normalize_v(V& x, V& y, V& z) {
  V root;
  sqrt_v<kAvx>((x * x + y * y) + z * z, root);
  const V inv = 1.0f / root;
  x = x * inv, y = y * inv, z = z * inv;
}

// What shadow_rays makes of one surface point, lanes at once: the common
// origin (o), the sun direction (sd) and the cosine-weighted sky one (h).
template <bool kAvx, class V>
[[gnu::always_inline]] inline void shadow_math(const Environment& env, const V (&p)[3],
                                               const V (&n)[3], const V (&u1)[2], const V (&u2)[2],
                                               V (&o)[3], V (&sd)[3], V (&h)[3]) {
  const V zero{}, one = V{} + 1.0f;
  const V &nx = n[0], &ny = n[1], &nz = n[2];
  // offset_scale and the origin.
  const V m = max_v(max_v(fabs_v(p[0]), fabs_v(p[1])), fabs_v(p[2]));
  const V off = 1e-4f * max_v(one, m * 0.1f);
  o[0] = p[0] + nx * off, o[1] = p[1] + ny * off, o[2] = p[2] + nz * off;
  // Environment::sample_sun.
  const V cos_t = 1.0f - u1[0] * (1.0f - env.sun_cos_radius);
  V sin_t;
  sqrt_v<kAvx>(max_v(zero, 1.0f - cos_t * cos_t), sin_t);
  V c1, s1, c2, s2;
  vmath::sincos_turn(u1[1], s1, c1);  // of 2π·u (vector_libm.h)
  vmath::sincos_turn(u2[1], s2, c2);
  const glm::vec3 &sun = env.sun_direction, &st = env.sun_tangent, &sb = env.sun_bitangent;
  sd[0] = sun.x * cos_t + (st.x * c1 + sb.x * s1) * sin_t;
  sd[1] = sun.y * cos_t + (st.y * c1 + sb.y * s1) * sin_t;
  sd[2] = sun.z * cos_t + (st.z * c1 + sb.z * s1) * sin_t;
  normalize_v<kAvx>(sd[0], sd[1], sd[2]);
  // sample_cosine_hemisphere, with basis().
  V r, z;
  sqrt_v<kAvx>(u2[0], r);
  const V sign = sign_v(nz);
  const V a = -1.0f / (sign + nz);
  const V c = nx * ny * a;
  const V tx = 1.0f + sign * nx * nx * a, ty = sign * c, tz = -sign * nx;
  const V bx = c, by = sign + ny * ny * a, bz = -ny;
  sqrt_v<kAvx>(max_v(zero, 1.0f - u2[0]), z);
  const V rc = r * c2, rs = r * s2;
  h[0] = (tx * rc + bx * rs) + nx * z;
  h[1] = (ty * rc + by * rs) + ny * z;
  h[2] = (tz * rc + bz * rs) + nz * z;
  normalize_v<kAvx>(h[0], h[1], h[2]);
}

// Rays into lanes [lane0, lane0 + width of V) of a block, from 0 to
// infinity, every mask bit set: each field one store.
template <class V>
[[gnu::always_inline]] inline void store_rays_v(const V (&o)[3], const V (&d)[3], const V& t,
                                                int lane0, RayBlock& b) {
  constexpr int kWidth = sizeof(V) / sizeof(float);
  const auto put = [lane0](float* field, const V& v) { std::memcpy(field + lane0, &v, sizeof v); };
  put(b.org_x, o[0]), put(b.org_y, o[1]), put(b.org_z, o[2]), put(b.tnear, V{});
  put(b.dir_x, d[0]), put(b.dir_y, d[1]), put(b.dir_z, d[2]), put(b.time, t);
  put(b.tfar, V{} + std::numeric_limits<float>::infinity());
  for (int l = 0; l < kWidth; ++l)
    b.mask[lane0 + l] = ~0u, b.id[lane0 + l] = unsigned(lane0 + l), b.flags[lane0 + l] = 0;
}

// Eight lit samples [first, first + 8) of `lit` into lanes first % 16 … of
// the two blocks: contiguous loads, no gather.
template <bool kAvx>
[[gnu::always_inline]] inline void shadow_rays8(const Environment& env, const LitSamples& lit,
                                                size_t first, RayBlock& sun, RayBlock& sky) {
  F8 p[3], n[3], u1[2], u2[2], t;
  const auto load = [first](const std::vector<float>& field, F8& v) {
    std::memcpy(&v, field.data() + first, sizeof v);
  };
  load(lit.px, p[0]), load(lit.py, p[1]), load(lit.pz, p[2]);
  load(lit.nx, n[0]), load(lit.ny, n[1]), load(lit.nz, n[2]);
  load(lit.u1x, u1[0]), load(lit.u1y, u1[1]), load(lit.u2x, u2[0]), load(lit.u2y, u2[1]);
  load(lit.time, t);
  F8 o[3], sd[3], h[3];
  shadow_math<kAvx>(env, p, n, u1, u2, o, sd, h);
  const int lane0 = static_cast<int>(first % RayBlock::kLanes);
  store_rays_v(o, sd, t, lane0, sun);
  store_rays_v(o, h, t, lane0, sky);
}

// AVX, not FMA: a fused multiply-add would round differently from the SSE
// path's separate multiply and add, and machines would disagree.
[[gnu::target("avx")]] void shadows_avx(const Environment& env, const LitSamples& lit,
                                        RayBlock* sun, RayBlock* sky) {
  for (size_t r = 0; r < lit.count; r += LitSamples::kWidth)
    shadow_rays8<true>(env, lit, r, sun[r / RayBlock::kLanes], sky[r / RayBlock::kLanes]);
}

void shadows_sse(const Environment& env, const LitSamples& lit, RayBlock* sun, RayBlock* sky) {
  for (size_t r = 0; r < lit.count; r += LitSamples::kWidth)
    shadow_rays8<false>(env, lit, r, sun[r / RayBlock::kLanes], sky[r / RayBlock::kLanes]);
}

}  // namespace

void LitSamples::resize(size_t n) {
  const size_t room = (n + kWidth - 1) / kWidth * kWidth;
  for (std::vector<float>* f :
       {&px, &py, &pz, &nx,       &ny,        &nz, &u1x, &u1y, &u2x, &u2y, &time, &t,
        &ax, &ay, &az, &specular, &roughness, &wx, &wy,  &wz,  &ox,  &oy,  &oz})
    f->resize(room);
  ground.resize(room);
  item.resize(room);
}

void LitSamples::pad() {
  if (count == 0) return;
  const size_t last = count - 1, end = (count + kWidth - 1) / kWidth * kWidth;
  for (std::vector<float>* f :
       {&px, &py, &pz, &nx,       &ny,        &nz, &u1x, &u1y, &u2x, &u2y, &time, &t,
        &ax, &ay, &az, &specular, &roughness, &wx, &wy,  &wz,  &ox,  &oy,  &oz})
    std::fill(f->begin() + static_cast<std::ptrdiff_t>(count),
              f->begin() + static_cast<std::ptrdiff_t>(end), (*f)[last]);
}

void shadow_rays(const Environment& env, const LitSamples& lit, RayBlock* sun, RayBlock* sky) {
  static const bool avx = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx") != 0;
  }();
  (avx ? shadows_avx : shadows_sse)(env, lit, sun, sky);
}

void shadow_rays4(const Environment& env, const Lane* const* lane,
                  const PixelSampler* const* sampler, const std::uint32_t* s, const float* time,
                  int n, RayBlock& sun, RayBlock& sky, int lane0) {
  F4 p[3], nrm[3], u1[2], u2[2], t;
  for (int l = 0; l < 4; ++l) {
    const int k = std::min(l, n - 1);  // lanes past the end repeat the last one
    const Lane& a = *lane[k];
    for (int c = 0; c < 3; ++c) p[c][l] = a.position[c], nrm[c][l] = a.surface.normal[c];
    const glm::vec2 v1 = sampler[k]->get2(s[k], dim2::kSun),
                    v2 = sampler[k]->get2(s[k], dim2::kSky);
    u1[0][l] = v1.x, u1[1][l] = v1.y, u2[0][l] = v2.x, u2[1][l] = v2.y;
    t[l] = time[k];
  }
  F4 o[3], sd[3], h[3];
  shadow_math<false>(env, p, nrm, u1, u2, o, sd, h);
  store_rays_v(o, sd, t, lane0, sun);
  store_rays_v(o, h, t, lane0, sky);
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
