// The benchmark's view of Embree's own speed: a set of rays traced by Embree
// alone, in its own structures, so the bench can say how near the renderer
// comes to that limit. Nothing here exposes an Embree type.
#pragma once

#include <vector>

#include "render/world.h"

namespace wingbeat::render {

// How the benchmark asks Embree itself to trace a set of rays: `width` rays
// per call (1 = rtcIntersect1/rtcOccluded1; 4, 8, 16 = packets), or, with
// `stream`, rtcIntersect1M/rtcOccluded1M over runs of rays.
struct RawTrace {
  enum class Query { Intersect, Occluded };
  Query query = Query::Intersect;
  int width = 8;
  bool stream = false;
  bool coherent = true;   // RTC_INTERSECT_CONTEXT_FLAG_COHERENT
  bool cpu_time = false;  // timed by bench_clock(true): one thread only
};

// Seconds on the clock the bench times with: the monotonic wall clock, or
// with `cpu` this thread's CPU time. On a machine shared with other jobs the
// wall clock counts the time the thread waited for a core, more the longer a
// measure runs (a 5 s frame against 10 ms Embree passes); its CPU time does
// not. Only meaningful with one thread, where all the work runs on the caller.
double bench_clock(bool cpu);

// The best time, in seconds, that Embree alone takes to trace `rays` in
// `world` as `how` says on `threads` threads (0 = all), over passes lasting at
// least `min_seconds` together. The rays are laid out in Embree's structures
// and reset between passes outside the clock: only Embree's calls are timed.
double time_raw_trace(const World& world, const std::vector<Ray>& rays, const RawTrace& how,
                      int threads, double min_seconds);

}  // namespace wingbeat::render
