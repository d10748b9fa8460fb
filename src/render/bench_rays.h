// Embree's own limit on one frame: the rays the renderer traces for that
// frame (the same camera rays, and the sun and sky shadow rays from the same
// hit points), handed to Embree with nothing else in the loop, in every way
// Embree can take them. `wingbeat bench` divides the renderer's speed by it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "render/world.h"

namespace wingbeat::render {

// The rays of a frame's first `samples` samples per pixel, in the order the
// integrator traces them (tile by tile, row by row, runs of 8 pixels, sample
// by sample). Shadow rays are packed densely, sun and sky apart.
struct FrameRays {
  std::vector<Ray> primary, sun, sky;
  int samples = 0;
};
FrameRays frame_rays(const Renderer& renderer, int frame, int samples);

struct MethodSpeed {
  std::string name;  // "rtcIntersect8", "rtcOccluded1M", ...
  double mrays = 0;  // million rays per second, all threads
};

struct KindLimit {
  std::string kind;  // primary, sun, sky
  std::size_t rays = 0;
  std::vector<MethodSpeed> methods;
  std::size_t best = 0;  // index into methods
  double best_mrays() const { return methods.empty() ? 0 : methods[best].mrays; }
};

struct EmbreeLimit {
  std::vector<KindLimit> kinds;
  int samples = 0;  // samples per pixel the rays cover
  // The frame's mix of rays at each kind's best speed: all rays over the sum
  // of each kind's time.
  double mrays = 0;
};

struct LimitOptions {
  int threads = 0;                    // 0 = all cores
  std::size_t max_primary = 1 << 19;  // rays; fewer samples per pixel than the frame's if need be
  double seconds_per_method = 0.25;   // passes are repeated for at least this long; the best counts
  bool cpu_time = false;              // this thread's CPU clock (raw_trace.h), threads = 1
};

// Poses the renderer for `frame`, gathers its rays and times each way of
// tracing them.
EmbreeLimit measure_embree_limit(Renderer& renderer, int frame, const LimitOptions& options);

}  // namespace wingbeat::render
