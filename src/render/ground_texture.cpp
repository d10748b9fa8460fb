#include "render/ground_texture.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>

namespace wingbeat::render {
PixelFootprint pixel_footprint(const Camera& camera, int width, int height) {
  PixelFootprint fp;
  fp.enabled = true;
  // Half a pixel either side: every sample sees the checker averaged over
  // one pixel's footprint around it. pbrt-v4 scales the differentials by
  // max(1/8, 1/√spp) instead, which keeps most of the aliasing noise at 16 spp
  // (fig5_2_natural frame 20, ground band below the horizon: RMS 0.0055
  // against 1024 spp, 0.0020 with this half-pixel box; docs/image-quality.md).
  constexpr double scale = 0.5;
  const double sx = 2 * camera.tan_half_fov * camera.aspect / width * scale;
  const double sy = 2 * camera.tan_half_fov / height * scale;
  fp.forward = glm::vec3(camera.forward);
  fp.step_x = glm::vec3(camera.right * sx);
  fp.step_y = glm::vec3(-camera.up * sy);  // film y grows downwards
  return fp;
}

namespace {

// Four lanes of floats and of doubles (GCC's vector extensions: + − × ÷
// lane by lane; a D4 is one AVX register or two SSE2 ones). Everything on
// them is inlined into ground4_avx or ground4_sse, so that a D4 never
// crosses a call (its ABI differs with and without AVX).
using F4 = float __attribute__((vector_size(16)));
using D4 = double __attribute__((vector_size(32)));
using M4 = long long __attribute__((vector_size(32)));  // a D4 comparison's lanes

// Helpers take and give D4 by reference: by value it would change the ABI
// between the AVX and SSE builds (-Wpsabi), as sample_rays.cpp's F8.
template <bool kAvx>
[[gnu::always_inline]] inline void floor4(const D4& v, D4& out) {
  if constexpr (kAvx) {
    // _mm256_floor_pd will not inline into a template: the instruction itself.
    asm("vroundpd $1, %1, %0" : "=x"(out) : "x"(v));
  } else {
    for (int i = 0; i < 4; ++i) out[i] = std::floor(v[i]);  // exact either way
  }
}

// |a − b| lane by lane: the sign bit cleared, as fabs.
[[gnu::always_inline]] inline void abs_diff4(const D4& a, const D4& b, D4& out) {
  out = D4(M4(a - b) & (M4{} + 0x7fffffffffffffffll));
}

// ∫₀ˣ odd(t) dt, odd(t) = floor(t) mod 2: pbrt's BUMPINT, one unit per two
// cells plus the part of an odd cell already crossed; lane by lane, with
// std::max(e, 0) as (e < 0) ? 0 : e.
template <bool kAvx>
[[gnu::always_inline]] inline void odd_integral4(const D4& x, D4& out) {
  const D4 half = x * 0.5;
  D4 h;
  floor4<kAvx>(half, h);
  const D4 e = half - h - 0.5;
  out = h + 2 * (e < 0.0 ? D4{} : e);
}

// odd_fraction (ground_texture.h) lane by lane, without branches: both
// cases computed, one kept. Inside one cell floor(x) is floor(x − r)
// (x − r ≤ x ≤ x + r survive rounding), and lo − 2·floor(lo / 2) is its
// parity, (long long)lo & 1, exactly.
template <bool kAvx>
[[gnu::always_inline]] inline void odd_fraction4(const D4& x, const D4& r, D4& out) {
  D4 lo, hi, half_lo, above, below;
  floor4<kAvx>(x - r, lo);
  floor4<kAvx>(x + r, hi);
  floor4<kAvx>(lo * 0.5, half_lo);
  const D4 parity = lo - 2 * half_lo;
  odd_integral4<kAvx>(x + r, above);
  odd_integral4<kAvx>(x - r, below);
  const D4 mixed = (above - below) / (2 * r);
  const D4 f = lo == hi ? parity : mixed;
  out = r < 1e6 ? f : D4{} + 0.5;
}

// The fraction of odd squares in each lane's footprint (0.5 where it
// reaches the horizon). Lane i: the ray from (ox, oy, oz) along (dx, dy,
// dz) meeting the ground at x, z.
template <bool kAvx>
[[gnu::always_inline]] inline void odd_share4(const Environment& env, const PixelFootprint& fp,
                                              const F4 (&o)[3], const F4 (&d)[3], F4 x, F4 z,
                                              double* odd) {
  const glm::vec3 &f = fp.forward, &sx = fp.step_x, &sy = fp.step_y;
  const F4 along = (d[0] * f.x + d[1] * f.y) + d[2] * f.z;
  const F4 inv = 1.0f / along;
  const F4 fx = d[0] * inv, fy = d[1] * inv, fz = d[2] * inv;  // the film ray, forward 1
  const F4 ay = fy + sx.y, by = fy + sy.y;
  const M4 valid = __builtin_convertvector(along > 0 && ay < 0 && by < 0, M4);
#define WIDE(v) __builtin_convertvector(v, D4)
  // Where the two neighbouring film rays meet the plane y = h.
  const D4 ox = WIDE(o[0]), oz = WIDE(o[2]), rise = double(env.ground_height) - WIDE(o[1]);
  const D4 ta = rise / WIDE(ay), tb = rise / WIDE(by);
  const D4 xa = ox + ta * WIDE(fx + sx.x), za = oz + ta * WIDE(fz + sx.z);
  const D4 xb = ox + tb * WIDE(fx + sy.x), zb = oz + tb * WIDE(fz + sy.z);
  const D4 px = WIDE(x), pz = WIDE(z), inv_size = D4{} + 1.0 / env.checker_size;
#undef WIDE
  D4 ea, eb, ga, gb, fu, fv;
  abs_diff4(xa, px, ea), abs_diff4(xb, px, eb), abs_diff4(za, pz, ga), abs_diff4(zb, pz, gb);
  // std::max(a, b) is (a < b) ? b : a.
  const D4 ru = (ea < eb ? eb : ea) * inv_size, rv = (ga < gb ? gb : ga) * inv_size;
  // A square is odd when exactly one of its two cell indices is odd.
  odd_fraction4<kAvx>(px * inv_size, ru, fu);
  odd_fraction4<kAvx>(pz * inv_size, rv, fv);
  const D4 share = valid ? fu + fv - 2 * fu * fv : D4{} + 0.5;
  for (int i = 0; i < 4; ++i) odd[i] = share[i];
}

template <bool kAvx>
[[gnu::always_inline]] inline void ground4(const Environment& env, const PixelFootprint& fp,
                                           const Ray* const* prim, const glm::vec3* const* p, int n,
                                           glm::vec3* const* out) {
  F4 o[3], d[3], x, z;
  for (int i = 0; i < 4; ++i) {
    const int k = std::min(i, n - 1);  // lanes past the end repeat the last one
    for (int c = 0; c < 3; ++c) o[c][i] = prim[k]->org[c], d[c][i] = prim[k]->dir[c];
    x[i] = p[k]->x, z[i] = p[k]->z;
  }
  double odd[4];
  odd_share4<kAvx>(env, fp, o, d, x, z, odd);
  for (int i = 0; i < n; ++i) {
    const glm::vec3 mix =
        env.ground_color + (env.ground_color2 - env.ground_color) * static_cast<float>(odd[i]);
    *out[i] = odd[i] == 0 ? env.ground_color : odd[i] == 1 ? env.ground_color2 : mix;
  }
}

// ground4 over arrays: contiguous loads instead of gathers, groups of four
// without a ground lane skipped.
template <bool kAvx>
[[gnu::always_inline]] inline void ground_lanes(const Environment& env, const PixelFootprint& fp,
                                                const GroundLanes& g) {
  for (size_t i = 0; i < g.count; i += 4) {
    if (!(g.ground[i] | g.ground[i + 1] | g.ground[i + 2] | g.ground[i + 3])) continue;
    const auto load = [i](const float* from, F4& v) { std::memcpy(&v, from + i, sizeof v); };
    F4 o[3], w[3], x, z;
    load(g.ox, o[0]), load(g.oy, o[1]), load(g.oz, o[2]);
    load(g.wx, w[0]), load(g.wy, w[1]), load(g.wz, w[2]);
    load(g.x, x), load(g.z, z);
    const F4 d[3] = {-w[0], -w[1], -w[2]};  // exact: the ray's own direction
    double odd[4];
    odd_share4<kAvx>(env, fp, o, d, x, z, odd);
    for (int l = 0; l < 4; ++l) {
      if (!g.ground[i + l]) continue;
      const glm::vec3 mix =
          env.ground_color + (env.ground_color2 - env.ground_color) * static_cast<float>(odd[l]);
      const glm::vec3 a = odd[l] == 0 ? env.ground_color : odd[l] == 1 ? env.ground_color2 : mix;
      g.r[i + l] = a.x, g.g[i + l] = a.y, g.b[i + l] = a.z;
    }
  }
}

[[gnu::target("avx")]] void ground_lanes_avx(const Environment& env, const PixelFootprint& fp,
                                             const GroundLanes& g) {
  ground_lanes<true>(env, fp, g);
}

void ground_lanes_sse(const Environment& env, const PixelFootprint& fp, const GroundLanes& g) {
  ground_lanes<false>(env, fp, g);
}

// AVX, not FMA: a fused multiply-add would round differently from the SSE
// path's separate multiply and add, and machines would disagree.
[[gnu::target("avx")]] void ground4_avx(const Environment& env, const PixelFootprint& fp,
                                        const Ray* const* prim, const glm::vec3* const* p, int n,
                                        glm::vec3* const* out) {
  ground4<true>(env, fp, prim, p, n, out);
}

void ground4_sse(const Environment& env, const PixelFootprint& fp, const Ray* const* prim,
                 const glm::vec3* const* p, int n, glm::vec3* const* out) {
  ground4<false>(env, fp, prim, p, n, out);
}

}  // namespace

double odd_fraction(double x, double r) {
  D4 f;
  odd_fraction4<false>(D4{} + x, D4{} + r, f);
  return f[0];
}

// The footprint and checker of four points at once in packed doubles,
// without branches: both of odd_fraction's cases and both ray-plane
// meetings computed in every lane and one kept (the one-lane version, with
// its unpredictable "inside one square" branch, was 8 % of a frame).
// Divisions by the checker size and by `along` are multiplications by a
// reciprocal: positions move in their last bits, far below a footprint.
void filtered_ground_albedo4(const Environment& env, const PixelFootprint& fp,
                             const Ray* const* prim, const glm::vec3* const* p, int n,
                             glm::vec3* const* out) {
  if (!env.checker || !fp.enabled) {
    for (int i = 0; i < n; ++i) *out[i] = env.ground_albedo(*p[i]);
    return;
  }
  static const bool avx = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx") != 0;
  }();
  (avx ? ground4_avx : ground4_sse)(env, fp, prim, p, n, out);
}

void filtered_ground_albedos(const Environment& env, const PixelFootprint& fp,
                             const GroundLanes& lanes) {
  if (!env.checker || !fp.enabled) {
    for (size_t i = 0; i < lanes.count; ++i) {
      if (!lanes.ground[i]) continue;
      const glm::vec3 a = env.ground_albedo({lanes.x[i], 0, lanes.z[i]});
      lanes.r[i] = a.x, lanes.g[i] = a.y, lanes.b[i] = a.z;
    }
    return;
  }
  static const bool avx = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx") != 0;
  }();
  (avx ? ground_lanes_avx : ground_lanes_sse)(env, fp, lanes);
}

glm::vec3 filtered_ground_albedo(const Environment& env, const PixelFootprint& fp, const Ray& prim,
                                 const glm::vec3& p) {
  const Ray* r = &prim;
  const glm::vec3* q = &p;
  glm::vec3 albedo, *out = &albedo;
  filtered_ground_albedo4(env, fp, &r, &q, 1, &out);
  return albedo;
}

}  // namespace wingbeat::render
