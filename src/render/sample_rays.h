// The rays one camera sample traces: the primary ray, the surface it sees
// (bird, route or ground) and the sun and sky shadow rays from there. Shared
// by the integrator and by the benchmark's Embree-limit measurement, so that
// the limit is measured on exactly the rays a render traces.
#pragma once

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "render/environment.h"
#include "render/integrator.h"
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

// Sample `s` of pixel (x, y): jittered inside the pixel and, with motion
// blur, at its own time inside the shutter. In double, as the camera is: a
// ray grazing the ground plane turns a last-bit change of its direction into
// another checker square at the horizon.
inline Ray primary_ray(const ShutterCameras& cams, const IntegratorSettings& st,
                       const PixelSampler& sampler, int x, int y, std::uint32_t s) {
  const glm::vec2 j = sampler.get2(s, 0);
  const float time = st.motion_blur ? sampler.get1(s, 0) : 0.5f;
  Ray r = cams.moving ? Camera::ray_between(cams.open, cams.close, time, double(x) + j.x,
                                            double(y) + j.y, st.width, st.height)
                      : cams.open.ray(double(x) + j.x, double(y) + j.y, st.width, st.height);
  r.time = time;
  return r;
}

// Sample `s` of the `count` (≤ 8) pixels x, x + 1, … of row y, sampler[i]
// being pixel x + i's: primary_ray of each, to the bit (the same IEEE double
// operations in the same order, no fused multiply-add), two pixels at a time
// in SSE2's packed doubles. A moving camera's ray costs three square roots
// and five divisions, which scalar code pays one by one.
inline void primary_rays(const ShutterCameras& cams, const IntegratorSettings& st,
                         const PixelSampler* samplers, int x, int y, std::uint32_t s, int count,
                         Ray* out) {
  using V = __m128d;  // GCC's vector extensions give it + − × ÷, lane by lane
  const auto both = [](double v) { return _mm_set1_pd(v); };
  const auto norm = [](V& a, V& b, V& c) {
    const V inv = _mm_set1_pd(1.0) / _mm_sqrt_pd((a * a + b * b) + c * c);
    a = a * inv, b = b * inv, c = c * inv;
  };
  const Camera& ca = cams.open;
  const Camera& cb = cams.close;
  const double w = st.width, h = st.height;
  const glm::dvec3 dp = cb.position - ca.position, df = cb.forward - ca.forward, du = cb.up - ca.up;
  for (int i = 0; i < count; i += 2) {
    const int k = std::min(i + 1, count - 1);  // an odd count's last pair repeats its pixel
    const glm::vec2 j0 = samplers[i].get2(s, 0), j1 = samplers[k].get2(s, 0);
    const float t0 = st.motion_blur ? samplers[i].get1(s, 0) : 0.5f;
    const float t1 = st.motion_blur ? samplers[k].get1(s, 0) : 0.5f;
    const V px = _mm_set_pd(double(x + k) + j1.x, double(x + i) + j0.x);
    const V py = _mm_set_pd(double(y) + j1.y, double(y) + j0.y);
    V ox, oy, oz, fx, fy, fz, rx, ry, rz, ux, uy, uz;
    if (cams.moving) {
      const V t = _mm_set_pd(double(t1), double(t0));
      ox = both(ca.position.x) + both(dp.x) * t;
      oy = both(ca.position.y) + both(dp.y) * t;
      oz = both(ca.position.z) + both(dp.z) * t;
      fx = both(ca.forward.x) + both(df.x) * t;
      fy = both(ca.forward.y) + both(df.y) * t;
      fz = both(ca.forward.z) + both(df.z) * t;
      norm(fx, fy, fz);
      const V vx = both(ca.up.x) + both(du.x) * t, vy = both(ca.up.y) + both(du.y) * t,
              vz = both(ca.up.z) + both(du.z) * t;
      rx = fy * vz - vy * fz, ry = fz * vx - vz * fx, rz = fx * vy - vx * fy;
      norm(rx, ry, rz);
      ux = ry * fz - fy * rz, uy = rz * fx - fz * rx, uz = rx * fy - fx * ry;
    } else {
      ox = both(ca.position.x), oy = both(ca.position.y), oz = both(ca.position.z);
      fx = both(ca.forward.x), fy = both(ca.forward.y), fz = both(ca.forward.z);
      rx = both(ca.right.x), ry = both(ca.right.y), rz = both(ca.right.z);
      ux = both(ca.up.x), uy = both(ca.up.y), uz = both(ca.up.z);
    }
    const V sx = (both(2) * px / both(w) - both(1)) * both(ca.tan_half_fov) * both(ca.aspect);
    const V sy = (both(1) - both(2) * py / both(h)) * both(ca.tan_half_fov);
    V dx = (fx + sx * rx) + sy * ux, dy = (fy + sx * ry) + sy * uy, dz = (fz + sx * rz) + sy * uz;
    norm(dx, dy, dz);
    alignas(16) double a[6][2];
    _mm_store_pd(a[0], ox), _mm_store_pd(a[1], oy), _mm_store_pd(a[2], oz);
    _mm_store_pd(a[3], dx), _mm_store_pd(a[4], dy), _mm_store_pd(a[5], dz);
    const float tt[2] = {t0, t1};
    for (int l = 0; l < 2 && i + l < count; ++l) {
      Ray& r = out[i + l];
      r = Ray{};
      r.org = glm::vec3(float(a[0][l]), float(a[1][l]), float(a[2][l]));
      r.dir = glm::vec3(float(a[3][l]), float(a[4][l]), float(a[5][l]));
      r.time = tt[l];
    }
  }
}

// The surface `prim` sees: the scene's hit or the analytic ground plane,
// whichever is nearer. False where it sees the sky.
inline bool visible_surface(const Environment& env, const Ray& prim, const SurfaceHit& hit,
                            Lane& l) {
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
  if (l.ground) l.surface.albedo = env.ground_albedo(l.position);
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
  sun = {org, env.sample_sun(sampler.get2(s, 1)), 0, kInf, time};
  sky = {org, sample_cosine_hemisphere(l.surface.normal, sampler.get2(s, 2)), 0, kInf, time};
}

}  // namespace wingbeat::render
