// The rays one camera sample traces: the primary ray, the surface it sees
// (bird, route or ground) and the sun and sky shadow rays from there. Shared
// by the integrator and by the benchmark's Embree-limit measurement, so that
// the limit is measured on exactly the rays a render traces.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "render/environment.h"
#include "render/ground_texture.h"
#include "render/integrator.h"
#include "render/pixel_filter.h"
#include "render/sampler.h"
#include "render/world.h"

namespace wingbeat::render {

// What a primary ray found, in the shading's terms.
struct Lane {
  bool hit = false;
  bool ground = false;
  SurfaceHit surface;
  glm::vec3 position{0};
};

// The shutter cameras' frame in float: position, forward, right, up at
// shutter open, their change to shutter close, and the film scale.
struct FloatCamera {
  glm::vec3 p, f, r, u, dp, df, du;
  float kx, ky;  // film position (2x − w, h − 2y) in pixels to the screen plane
  FloatCamera(const ShutterCameras& cams, const IntegratorSettings& st)
      : p(cams.open.position),
        f(cams.open.forward),
        r(cams.open.right),
        u(cams.open.up),
        dp(cams.close.position - cams.open.position),
        df(cams.close.forward - cams.open.forward),
        du(cams.close.up - cams.open.up),
        kx(float(cams.open.tan_half_fov * cams.open.aspect / st.width)),
        ky(float(cams.open.tan_half_fov / st.height)) {}
};

// Sample `s` of pixel (x, y): placed by the pixel filter's distribution
// around the pixel (pixel_filter.h; the box: jittered inside it) and, with motion
// blur, at its own time inside the shutter. Camera::ray_between (or
// Camera::ray) in float: a direction moves by an ulp or two from the double
// one, far below a pixel's footprint (the ground is filtered over it).
inline Ray primary_ray(const ShutterCameras& cams, const IntegratorSettings& st,
                       const PixelSampler& sampler, int x, int y, std::uint32_t s) {
  const FloatCamera c(cams, st);
  const glm::vec2 j = filter_sample(st.filter, sampler.get2(s, dim2::kPixel));
  const float t = st.motion_blur ? sampler.get1(s, dim1::kShutter) : 0.5f;
  // (2·(x + j) / w − 1)·tan·aspect with the integer part exact.
  const float sx = (float(2 * x - st.width) + 2 * j.x) * c.kx;
  const float sy = (float(st.height - 2 * y) - 2 * j.y) * c.ky;
  glm::vec3 o = c.p, f = c.f, r = c.r, u = c.u;
  if (cams.moving) {
    o = c.p + c.dp * t;
    f = glm::normalize(c.f + c.df * t);
    r = glm::normalize(glm::cross(f, c.u + c.du * t));
    u = glm::cross(r, f);
  }
  return {o, glm::normalize((f + sx * r) + sy * u), 0, 1e30f, t};
}

// Sample `s` of the `count` (≤ 16) pixels x, x + 1, … of row y, sampler[i]
// being pixel x + i's: primary_ray of each, to the bit (the same IEEE float
// operations in the same order, no fused multiply-add), eight pixels at a
// time in packed floats (AVX where the CPU has it, else pairs of SSE). A
// moving camera's ray costs three square roots and divisions in a dependent
// chain, which scalar code pays one pixel after the other.
// With `xs`, pixel i is (xs[i], y) instead (adaptive sampling's active
// pixels) and x is not read. With `block`, ray i also goes to its lane i,
// eight lanes per store (World::intersect_block).
// With `arrays`, ray i's origin, direction and time also go to element i
// of its arrays, eight lanes per store: count rounded up to eight elements
// are written (the arrays need room for up to seven past the last ray).
// `out` may then be nullptr.
struct PrimaryArrays {
  float *ox, *oy, *oz, *dx, *dy, *dz, *time;
};
void primary_rays(const ShutterCameras& cams, const IntegratorSettings& st,
                  const PixelSampler* samplers, int x, int y, std::uint32_t s, int count, Ray* out,
                  const int* xs = nullptr, RayBlock* block = nullptr,
                  const PrimaryArrays* arrays = nullptr);

// The surface `prim` sees: the scene's hit or the analytic ground plane,
// whichever is nearer. False where it sees the sky. The ground's albedo is
// left to the caller (l.ground), who filters it for many lanes at once.
inline bool find_surface(const Environment& env, const Ray& prim, const SurfaceHit& hit, Lane& l) {
  l = Lane{};
  const float tg = env.intersect_ground(prim.org, prim.dir);
  const bool scene = hit.kind != SurfaceHit::Kind::None;
  if (scene && (tg < 0 || hit.t < tg)) {
    l.hit = true;
    l.surface = hit;
  } else if (tg >= 0) {
    l.hit = l.ground = true;
    l.surface.t = tg;
    l.surface.normal = {0, 1, 0};
    l.surface.specular = 0.02f;
    l.surface.roughness = 0.8f;
  }
  if (!l.hit) return false;
  l.position = prim.org + l.surface.t * prim.dir;
  return true;
}

// find_surface with the ground's albedo: its checker filtered over `fp`
// (ground_texture.h); the default is a point sample.
inline bool visible_surface(const Environment& env, const Ray& prim, const SurfaceHit& hit, Lane& l,
                            const PixelFootprint& fp = {}) {
  if (!find_surface(env, prim, hit, l)) return false;
  if (l.ground) l.surface.albedo = filtered_ground_albedo(env, fp, prim, l.position);
  return true;
}

// Far enough off a surface that its own shadow ray does not hit it again.
inline float offset_scale(const glm::vec3& p) {
  const float m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return 1e-4f * std::max(1.0f, m * 0.1f);
}

// The sun and sky shadow rays of a lit lane, at the primary ray's time.
inline void shadow_rays(const Environment& env, const Lane& l, const PixelSampler& sampler,
                        std::uint32_t s, float time, Ray& sun, Ray& sky) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const glm::vec3 org = l.position + l.surface.normal * offset_scale(l.position);
  sun = {org, env.sample_sun(sampler.get2(s, dim2::kSun)), 0, kInf, time};
  sky = {org, sample_cosine_hemisphere(l.surface.normal, sampler.get2(s, dim2::kSky)), 0, kInf,
         time};
}

// A row's lit samples as structures of arrays, index r: what their shadow
// rays and their shading read, eight lanes per load instead of gathered
// from Lane structs. Arrays hold a multiple of kWidth; pad() makes the lanes
// past `count` copies of the last, so that full-width operations stay finite.
struct LitSamples {
  static constexpr size_t kWidth = 8;
  size_t count = 0;
  std::vector<float> px, py, pz;                       // the surface point
  std::vector<float> nx, ny, nz;                       // its shading normal
  std::vector<float> u1x, u1y, u2x, u2y;               // the sampler's sun and sky pairs
  std::vector<float> time, t;                          // the primary ray's time and distance
  std::vector<float> ax, ay, az, specular, roughness;  // the surface's material
  std::vector<float> wx, wy, wz;                       // towards the eye: −dir
  std::vector<float> ox, oy, oz;                       // the primary ray's origin
  std::vector<unsigned char> ground;                   // 1 on the ground plane
  std::vector<std::uint32_t> item;                     // the row's item
  void resize(size_t n);                               // room for n samples (count is not changed)
  void pad();
};

// shadow_rays of every sample of `lit` (padded), eight lanes per AVX
// instruction (or pairs of SSE ones) and the same float operations in the
// same order as shadow_rays4, so the same bits: sample r's rays go to lane
// r % 16 of sun[r / 16] and sky[r / 16].
void shadow_rays(const Environment& env, const LitSamples& lit, RayBlock* sun, RayBlock* sky);

// shadow_rays of n ≤ 4 lit lanes, to the bit: the same float operations
// in the same order, four lanes per SSE instruction (the sines and cosines
// still one lane at a time, from the same libm calls). sampler[i], s[i] and
// time[i] belong to lane[i]; ray i goes to sun[i] and sky[i].
void shadow_rays4(const Environment& env, const Lane* const* lane,
                  const PixelSampler* const* sampler, const std::uint32_t* s, const float* time,
                  int n, Ray* sun, Ray* sky);
// The same into lanes [lane0, lane0 + 4) of two blocks, lane0 a multiple of
// four (lanes from n on hold copies of the last ray): the integrator's
// packets, four lanes per store.
void shadow_rays4(const Environment& env, const Lane* const* lane,
                  const PixelSampler* const* sampler, const std::uint32_t* s, const float* time,
                  int n, RayBlock& sun, RayBlock& sky, int lane0);

}  // namespace wingbeat::render
