#include "render/bench_rays.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "render/raw_trace.h"
#include "render/sample_rays.h"

namespace wingbeat::render {
namespace {

constexpr int kTile = 16;  // as the integrator's tiles
constexpr int kRun = 8;    // pixels per primary packet, as the integrator's

void tile_rays(const World& world, const ShutterCameras& cams, const Environment& env,
               const IntegratorSettings& st, int samples, int tx, int ty, FrameRays& out) {
  Ray prim[kRun], sun, sky;
  SurfaceHit hits[kRun];
  const int x_end = std::min(st.width, (tx + 1) * kTile);
  for (int y = ty * kTile; y < std::min(st.height, (ty + 1) * kTile); ++y)
    for (int x = tx * kTile; x < x_end; x += kRun) {
      const int count = std::min(kRun, x_end - x);
      for (int s = 0; s < samples; ++s) {
        const auto us = static_cast<std::uint32_t>(s);
        for (int i = 0; i < count; ++i) {
          const PixelSampler sampler(st.seed, st.frame, static_cast<std::uint32_t>(x + i),
                                     static_cast<std::uint32_t>(y));
          prim[i] = primary_ray(cams, st, sampler, x + i, y, us);
          out.primary.push_back(prim[i]);
        }
        world.intersect8(prim, count, hits);
        for (int i = 0; i < count; ++i) {
          Lane lane;
          if (!visible_surface(env, prim[i], hits[i], lane)) continue;
          const PixelSampler sampler(st.seed, st.frame, static_cast<std::uint32_t>(x + i),
                                     static_cast<std::uint32_t>(y));
          // The integrator's batched set-up (one lane), so that these are its rays to the bit.
          const Lane* lanes[1] = {&lane};
          const PixelSampler* samplers[1] = {&sampler};
          shadow_rays4(env, lanes, samplers, &us, &prim[i].time, 1, &sun, &sky);
          out.sun.push_back(sun);
          out.sky.push_back(sky);
        }
      }
    }
}

void append(std::vector<Ray>& to, const std::vector<Ray>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

FrameRays frame_rays(const Renderer& renderer, int frame, int samples) {
  const IntegratorSettings st = renderer.integrator_settings(frame);
  const ShutterCameras cams = renderer.shutter_cameras(frame);
  const int tiles_x = (st.width + kTile - 1) / kTile, tiles_y = (st.height + kTile - 1) / kTile;
  std::vector<FrameRays> tiles(static_cast<size_t>(tiles_x) * tiles_y);
  tbb::task_arena arena(st.threads > 0 ? st.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const auto& range) {
      for (int t = range.begin(); t != range.end(); ++t)
        tile_rays(renderer.world(), cams, renderer.environment(), st, samples, t % tiles_x,
                  t / tiles_x, tiles[t]);
    });
  });
  FrameRays rays;
  rays.samples = samples;
  for (const FrameRays& t : tiles) {  // in tile order, as the integrator hands them out
    append(rays.primary, t.primary);
    append(rays.sun, t.sun);
    append(rays.sky, t.sky);
  }
  return rays;
}

EmbreeLimit measure_embree_limit(Renderer& renderer, int frame, const LimitOptions& options) {
  renderer.update(frame);
  const IntegratorSettings st = renderer.integrator_settings(frame);
  const std::size_t pixels = static_cast<std::size_t>(st.width) * st.height;
  const int samples =
      static_cast<int>(std::clamp<std::size_t>(options.max_primary / pixels, 1, st.spp));
  const FrameRays rays = frame_rays(renderer, frame, samples);

  struct Way {
    const char* name;
    RawTrace how;
  };
  using Q = RawTrace::Query;
  // Primary rays are coherent (neighbouring pixels, one sample); shadow rays
  // are tried both ways, since the sun's are parallel and the sky's are not.
  const std::vector<Way> primary_ways = {
      {"rtcIntersect1", {Q::Intersect, 1, false, true}},
      {"rtcIntersect4", {Q::Intersect, 4, false, true}},
      {"rtcIntersect8", {Q::Intersect, 8, false, true}},
      {"rtcIntersect16", {Q::Intersect, 16, false, true}},
      {"rtcIntersect1M", {Q::Intersect, 1, true, true}},
  };
  const std::vector<Way> shadow_ways = {
      {"rtcOccluded1", {Q::Occluded, 1, false, false}},
      {"rtcOccluded4", {Q::Occluded, 4, false, false}},
      {"rtcOccluded8", {Q::Occluded, 8, false, false}},
      {"rtcOccluded8 coherent", {Q::Occluded, 8, false, true}},
      {"rtcOccluded16", {Q::Occluded, 16, false, false}},
      {"rtcOccluded1M", {Q::Occluded, 1, true, false}},
      {"rtcOccluded1M coherent", {Q::Occluded, 1, true, true}},
  };

  EmbreeLimit limit;
  limit.samples = samples;
  double total_rays = 0, total_seconds = 0;
  auto measure = [&](const char* kind, const std::vector<Ray>& set, const std::vector<Way>& ways) {
    KindLimit k;
    k.kind = kind;
    k.rays = set.size();
    for (const Way& w : ways) {
      RawTrace how = w.how;
      how.cpu_time = options.cpu_time;
      const double seconds =
          time_raw_trace(renderer.world(), set, how, options.threads, options.seconds_per_method);
      k.methods.push_back({w.name, seconds > 0 ? double(set.size()) / seconds * 1e-6 : 0.0});
      if (k.methods.back().mrays > k.methods[k.best].mrays) k.best = k.methods.size() - 1;
    }
    if (k.best_mrays() > 0) {
      total_rays += double(set.size());
      total_seconds += double(set.size()) / (k.best_mrays() * 1e6);
    }
    limit.kinds.push_back(std::move(k));
  };
  measure("primary", rays.primary, primary_ways);
  measure("sun", rays.sun, shadow_ways);
  measure("sky", rays.sky, shadow_ways);
  limit.mrays = total_seconds > 0 ? total_rays / total_seconds * 1e-6 : 0;
  return limit;
}

}  // namespace wingbeat::render
