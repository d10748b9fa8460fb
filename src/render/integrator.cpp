#include "render/integrator.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>
#include <pmmintrin.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <numbers>

#include "render/sampler.h"

namespace wingbeat::render {
namespace {

constexpr int kTile = 16;
constexpr int kLanes = 8;  // Embree packet width used for every ray kind
constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kInf = std::numeric_limits<float>::infinity();

struct Lane {
  bool hit = false;
  bool ground = false;
  SurfaceHit surface;
  glm::vec3 position{0};
};

float offset_scale(const glm::vec3& p) {
  const float m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return 1e-4f * std::max(1.0f, m * 0.1f);
}

// Diffuse plus a soft normalised Blinn–Phong lobe under the sun, and the sky
// seen along a cosine-weighted direction (its pdf cancels the cosine).
glm::vec3 shade(const Environment& env, const Lane& l, const glm::vec3& wo, const glm::vec3& wsun,
                bool sun_visible, const glm::vec3& wsky, bool sky_visible) {
  const SurfaceHit& s = l.surface;
  glm::vec3 c(0);
  const float cos_sun = glm::dot(s.normal, wsun);
  if (sun_visible && cos_sun > 0) {
    const glm::vec3 h = glm::normalize(wsun + wo);
    const float shininess = 2.0f / std::max(1e-3f, s.roughness * s.roughness) - 2.0f;
    const float spec = s.specular * (shininess + 8) / (8 * kPi) *
                       std::pow(std::max(0.0f, glm::dot(s.normal, h)), shininess);
    c += (s.albedo / kPi + spec) * env.sun_irradiance * cos_sun;
  }
  if (sky_visible) c += s.albedo * env.sky_radiance(wsky);
  return c;
}

struct Pixel {
  glm::vec3 rgb{0};
  float alpha = 0;
  float depth = kInf;
  glm::vec3 normal{0};
  float id = 0;
};

void render_run(const World& world, const ShutterCameras& cams, const Environment& env,
                const IntegratorSettings& st, int y, int x0, int count, Pixel* out,
                double& rays) {
  Ray prim[kLanes], sun[kLanes], sky[kLanes];
  SurfaceHit hits[kLanes];
  Lane lanes[kLanes];
  PixelSampler samplers[kLanes] = {
      {st.seed, st.frame, 0, 0}, {st.seed, st.frame, 0, 0}, {st.seed, st.frame, 0, 0},
      {st.seed, st.frame, 0, 0}, {st.seed, st.frame, 0, 0}, {st.seed, st.frame, 0, 0},
      {st.seed, st.frame, 0, 0}, {st.seed, st.frame, 0, 0}};
  for (int i = 0; i < count; ++i)
    samplers[i] = PixelSampler(st.seed, st.frame, static_cast<std::uint32_t>(x0 + i),
                               static_cast<std::uint32_t>(y));
  const float inv_spp = 1.0f / static_cast<float>(st.spp);
  for (int s = 0; s < st.spp; ++s) {
    const auto us = static_cast<std::uint32_t>(s);
    for (int i = 0; i < count; ++i) {
      const glm::vec2 j = samplers[i].get2(us, 0);
      const float time = st.motion_blur ? samplers[i].get1(us, 0) : 0.5f;
      const Camera cam = cams.moving ? Camera::between(cams.open, cams.close, time) : cams.open;
      prim[i] = cam.ray(double(x0 + i) + j.x, double(y) + j.y, st.width, st.height);
      prim[i].time = time;
    }
    world.intersect8(prim, count, hits);
    rays += count;
    bool blocked_sun[kLanes] = {}, blocked_sky[kLanes] = {};
    int shadow_count = 0;
    int lane_of[kLanes];
    for (int i = 0; i < count; ++i) {
      Lane& l = lanes[i];
      l = Lane{};
      const float tg = env.intersect_ground(prim[i].org, prim[i].dir);
      const bool bird = hits[i].kind != SurfaceHit::Kind::None;
      if (bird && (tg < 0 || hits[i].t < tg)) {
        l.hit = true;
        l.surface = hits[i];
      } else if (tg >= 0) {
        l.hit = l.ground = true;
        l.surface.t = tg;
        l.surface.normal = {0, 1, 0};
        l.surface.specular = 0.02f;
        l.surface.roughness = 0.8f;
      }
      if (!l.hit) continue;
      l.position = prim[i].org + l.surface.t * prim[i].dir;
      if (l.ground) l.surface.albedo = env.ground_albedo(l.position);
      const glm::vec3 org = l.position + l.surface.normal * offset_scale(l.position);
      const int k = shadow_count++;
      lane_of[k] = i;
      sun[k] = {org, env.sample_sun(samplers[i].get2(us, 1)), 0, kInf, prim[i].time};
      sky[k] = {org, sample_cosine_hemisphere(l.surface.normal, samplers[i].get2(us, 2)), 0, kInf,
                prim[i].time};
    }
    if (shadow_count > 0) {
      bool bs[kLanes], bk[kLanes];
      world.occluded8(sun, shadow_count, bs);
      world.occluded8(sky, shadow_count, bk);
      rays += 2 * shadow_count;
      for (int k = 0; k < shadow_count; ++k) {
        blocked_sun[lane_of[k]] = bs[k];
        blocked_sky[lane_of[k]] = bk[k];
      }
    }
    int k = 0;
    for (int i = 0; i < count; ++i) {
      Pixel& px = out[i];
      const Lane& l = lanes[i];
      if (!l.hit) {
        px.rgb += env.sky_radiance(prim[i].dir) * inv_spp;
        px.alpha += (env.sky ? 1.0f : 0.0f) * inv_spp;
        continue;
      }
      const Ray& rs = sun[k];
      const Ray& rk = sky[k];
      ++k;
      const glm::vec3 c = shade(env, l, -prim[i].dir, rs.dir, !blocked_sun[i], rk.dir, !blocked_sky[i]);
      // A NaN never reaches the film: a degenerate normal drops one sample.
      if (std::isfinite(c.r + c.g + c.b)) px.rgb += c * inv_spp;
      px.alpha += inv_spp;
      // AOVs keep the nearest surface any sample saw.
      if (l.surface.t < px.depth) {
        px.depth = l.surface.t;
        px.normal = l.surface.normal;
        px.id = l.surface.kind == SurfaceHit::Kind::Bird
                    ? static_cast<float>(l.surface.bird * 8 + l.surface.part + 1)
                    : 0.0f;
      }
    }
  }
}

}  // namespace

image::FrameImage integrate(const World& world, const ShutterCameras& camera, const Environment& env,
                            const IntegratorSettings& st, RenderStats& stats) {
  const auto start = std::chrono::steady_clock::now();
  image::FrameImage img;
  img.width = st.width;
  img.height = st.height;
  const size_t n = img.pixel_count();
  img.rgba.assign(4 * n, 0.0f);
  img.depth.assign(n, kInf);
  img.normal.assign(n, glm::vec3(0));
  img.id.assign(n, 0.0f);
  const int tiles_x = (st.width + kTile - 1) / kTile, tiles_y = (st.height + kTile - 1) / kTile;
  std::atomic<double> total_rays{0};
  const int threads = st.threads > 0 ? st.threads : tbb::task_arena::automatic;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1), [&](const auto& range) {
      // Denormals are slow and never matter for a picture.
      _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
      _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
      double rays = 0;
      Pixel run[kLanes];
      for (int t = range.begin(); t != range.end(); ++t) {
        if (st.cancel && st.cancel->load(std::memory_order_relaxed)) break;
        const int tx = t % tiles_x, ty = t / tiles_x;
        const int x_end = std::min(st.width, (tx + 1) * kTile);
        for (int y = ty * kTile; y < std::min(st.height, (ty + 1) * kTile); ++y) {
          for (int x = tx * kTile; x < x_end; x += kLanes) {
            const int count = std::min(kLanes, x_end - x);
            for (Pixel& p : run) p = Pixel{};
            render_run(world, camera, env, st, y, x, count, run, rays);
            for (int i = 0; i < count; ++i) {
              const size_t idx = static_cast<size_t>(y) * st.width + x + i;
              img.rgba[4 * idx + 0] = run[i].rgb.r;
              img.rgba[4 * idx + 1] = run[i].rgb.g;
              img.rgba[4 * idx + 2] = run[i].rgb.b;
              img.rgba[4 * idx + 3] = run[i].alpha;
              img.depth[idx] = run[i].depth;
              img.normal[idx] = run[i].normal;
              img.id[idx] = run[i].id;
            }
          }
        }
      }
      double cur = total_rays.load();
      while (!total_rays.compare_exchange_weak(cur, cur + rays)) {
      }
    });
  });
  stats.rays = total_rays.load();
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return img;
}

}  // namespace wingbeat::render
