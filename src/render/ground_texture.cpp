#include "render/ground_texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/geometric.hpp>

#include "render/simd8.h"

// F8 goes in and out of helpers inlined into the AVX and the SSE kernels,
// never across a real call (see simd8.h).
#pragma GCC diagnostic ignored "-Wpsabi"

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

// Eight lanes of floats (render/simd8.h: one AVX register or two SSE ones).
// Everything on them is inlined into ground_lanes_avx or ground_lanes_sse,
// so that an F8 never crosses a call (its ABI differs with and without AVX).
using simd8::F8;
using I8 = int __attribute__((vector_size(32)));  // an F8 comparison's lanes

// floor, exactly, on either path: AVX's vroundps, or (SSE2 has no rounding
// instruction) truncation through an integer and one down where that went
// up; floats of 2^23 and more are whole already.
template <bool kAvx>
[[gnu::always_inline]] inline void floor8(const F8& v, F8& out) {
  if constexpr (kAvx) {
    // _mm256_floor_ps will not inline into a template: the instruction itself.
    asm("vroundps $1, %1, %0" : "=x"(out) : "x"(v));
  } else {
    const F8 t = __builtin_convertvector(__builtin_convertvector(v, I8), F8);
    const F8 down = t > v ? t - 1.0f : t;
    const F8 magnitude = F8(I8(v) & (I8{} + 0x7fffffff));
    out = magnitude < 8388608.0f ? down : v;
  }
}

// ∫₀ˣ odd(t) dt, odd(t) = floor(t) mod 2: pbrt's BUMPINT, one unit per two
// cells plus the part of an odd cell already crossed; lane by lane, with
// std::max(e, 0) as (e < 0) ? 0 : e.
template <bool kAvx>
[[gnu::always_inline]] inline void odd_integral8(const F8& x, F8& out) {
  const F8 half = x * 0.5f;
  F8 h;
  floor8<kAvx>(half, h);
  const F8 e = (half - h) - 0.5f;
  out = h + 2 * (e < 0.0f ? F8{} : e);
}

// odd_fraction (ground_texture.h) lane by lane, without branches: both
// cases computed, one kept. x is first moved by an even number of cells
// (parity and the integral's differences unchanged, the shift exact) into
// [0, 2], so that float keeps its precision for the footprint's ends
// however far the point lies. Inside one cell floor(x) is floor(x − r), and
// lo − 2·floor(lo / 2) is its parity exactly.
template <bool kAvx>
[[gnu::always_inline]] inline void odd_fraction8(const F8& cells, const F8& r, F8& out) {
  F8 even, lo, hi, half_lo, above, below;
  floor8<kAvx>(cells * 0.5f, even);
  const F8 x = cells - 2 * even;
  floor8<kAvx>(x - r, lo);
  floor8<kAvx>(x + r, hi);
  floor8<kAvx>(lo * 0.5f, half_lo);
  const F8 parity = lo - 2 * half_lo;
  odd_integral8<kAvx>(x + r, above);
  odd_integral8<kAvx>(x - r, below);
  const F8 mixed = (above - below) / (2 * r);
  const F8 f = lo == hi ? parity : mixed;
  out = r < 1e6f ? f : F8{} + 0.5f;
}

// |a − b| lane by lane: the sign bit cleared, as fabs.
[[gnu::always_inline]] inline F8 abs_diff8(const F8& a, const F8& b) {
  return F8(I8(a - b) & (I8{} + 0x7fffffff));
}

// The fraction of odd squares in each lane's footprint (0.5 where it
// reaches the horizon). Lane i: the ray from (ox, oy, oz) along (dx, dy,
// dz) meeting the ground at x, z. In float: the checker in doubles was 5 %
// of a frame (issue 15); float moves a footprint's ends in their last bits
// (a sample at a square's edge may see the neighbour's share change by
// ~1e-6), far below the footprint itself.
template <bool kAvx>
[[gnu::always_inline]] inline void odd_share8(const Environment& env, const PixelFootprint& fp,
                                              const F8 (&o)[3], const F8 (&d)[3], const F8& x,
                                              const F8& z, F8& share) {
  const glm::vec3 &f = fp.forward, &sx = fp.step_x, &sy = fp.step_y;
  const F8 along = (d[0] * f.x + d[1] * f.y) + d[2] * f.z;
  const F8 inv = 1.0f / along;
  const F8 fx = d[0] * inv, fy = d[1] * inv, fz = d[2] * inv;  // the film ray, forward 1
  const F8 ay = fy + sx.y, by = fy + sy.y;
  const I8 valid = (along > 0) & (ay < 0) & (by < 0);
  // Where the two neighbouring film rays meet the plane y = h.
  const F8 rise = env.ground_height - o[1];
  const F8 ta = rise / ay, tb = rise / by;
  const F8 xa = o[0] + ta * (fx + sx.x), za = o[2] + ta * (fz + sx.z);
  const F8 xb = o[0] + tb * (fx + sy.x), zb = o[2] + tb * (fz + sy.z);
  const float inv_size = 1.0f / env.checker_size;
  const F8 ea = abs_diff8(xa, x), eb = abs_diff8(xb, x), ga = abs_diff8(za, z),
           gb = abs_diff8(zb, z);
  // std::max(a, b) is (a < b) ? b : a.
  const F8 ru = (ea < eb ? eb : ea) * inv_size, rv = (ga < gb ? gb : ga) * inv_size;
  F8 fu, fv;
  odd_fraction8<kAvx>(x * inv_size, ru, fu);
  odd_fraction8<kAvx>(z * inv_size, rv, fv);
  // A square is odd when exactly one of its two cell indices is odd.
  share = valid ? (fu + fv) - 2 * fu * fv : F8{} + 0.5f;
}

// The ground's albedo of eight lanes at index i of the arrays, written
// where ground[i + l]: its two colours where the share is 0 or 1 exactly,
// else their mix.
template <bool kAvx>
[[gnu::always_inline]] inline void ground8(const Environment& env, const PixelFootprint& fp,
                                           const GroundLanes& g, size_t i) {
  const auto load = [i](const float* from, F8& v) { std::memcpy(&v, from + i, sizeof v); };
  F8 o[3], w[3], x, z, share;
  load(g.ox, o[0]), load(g.oy, o[1]), load(g.oz, o[2]);
  load(g.wx, w[0]), load(g.wy, w[1]), load(g.wz, w[2]);
  load(g.x, x), load(g.z, z);
  const F8 d[3] = {-w[0], -w[1], -w[2]};  // exact: the ray's own direction
  odd_share8<kAvx>(env, fp, o, d, x, z, share);
  I8 ground;
  for (int l = 0; l < 8; ++l) ground[l] = g.ground[i + l] ? -1 : 0;
  const I8 even = share == 0.0f, odd = share == 1.0f;
  const glm::vec3 &c1 = env.ground_color, &c2 = env.ground_color2;
  const auto put = [&](float* to, float a, float b) {
    F8 old;
    std::memcpy(&old, to + i, sizeof old);
    const F8 mix = a + (b - a) * share;
    const F8 v = even ? F8{} + a : odd ? F8{} + b : mix;
    const F8 out = ground ? v : old;
    std::memcpy(to + i, &out, sizeof out);
  };
  put(g.r, c1.x, c2.x), put(g.g, c1.y, c2.y), put(g.b, c1.z, c2.z);
}

// Over the arrays, eight lanes a step; groups without a ground lane skipped.
template <bool kAvx>
[[gnu::always_inline]] inline void ground_lanes(const Environment& env, const PixelFootprint& fp,
                                                const GroundLanes& g) {
  for (size_t i = 0; i < g.count; i += 8) {
    std::uint64_t any;
    std::memcpy(&any, g.ground + i, sizeof any);
    if (any) ground8<kAvx>(env, fp, g, i);
  }
}

// AVX, not FMA: a fused multiply-add would round differently from the SSE
// path's separate multiply and add, and machines would disagree.
[[gnu::target("avx")]] void ground_lanes_avx(const Environment& env, const PixelFootprint& fp,
                                             const GroundLanes& g) {
  ground_lanes<true>(env, fp, g);
}

void ground_lanes_sse(const Environment& env, const PixelFootprint& fp, const GroundLanes& g) {
  ground_lanes<false>(env, fp, g);
}

template <bool kAvx>
[[gnu::always_inline]] inline void odd_fraction_one(float x, float r, float& out) {
  F8 f;
  odd_fraction8<kAvx>(F8{} + x, F8{} + r, f);
  out = f[0];
}

}  // namespace

double odd_fraction(double x, double r) {
  float f;
  odd_fraction_one<false>(static_cast<float>(x), static_cast<float>(r), f);
  return f;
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

// n ≤ 4 lanes gathered into arrays of eight (the rest copies of the last)
// and filtered by filtered_ground_albedos.
void filtered_ground_albedo4(const Environment& env, const PixelFootprint& fp,
                             const Ray* const* prim, const glm::vec3* const* p, int n,
                             glm::vec3* const* out) {
  float f[11][8];
  unsigned char ground[8];
  for (int l = 0; l < 8; ++l) {
    const int k = std::min(l, n - 1);
    const float v[8] = {prim[k]->org.x,  prim[k]->org.y,  prim[k]->org.z, -prim[k]->dir.x,
                        -prim[k]->dir.y, -prim[k]->dir.z, p[k]->x,        p[k]->z};
    for (int c = 0; c < 8; ++c) f[c][l] = v[c];
    ground[l] = 1;
  }
  const GroundLanes lanes{8,    f[0], f[1],   f[2], f[3], f[4], f[5],
                          f[6], f[7], ground, f[8], f[9], f[10]};
  filtered_ground_albedos(env, fp, lanes);
  for (int i = 0; i < n; ++i) *out[i] = {f[8][i], f[9][i], f[10][i]};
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
