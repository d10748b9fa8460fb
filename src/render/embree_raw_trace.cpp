// The benchmark's raw tracing: rays laid out in Embree's own structures and
// traced by Embree alone (1, 4, 8, 16 wide or streams), only its calls timed.
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <time.h>
#include <xmmintrin.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>

#include "render/embree_world_impl.h"
#include "render/raw_trace.h"

namespace wingbeat::render {
namespace {

// Rays in groups of K (the last group partly valid): ray i is lane i % K of
// group i / K.
template <int K, class Item>
std::vector<Item> lay_out(const std::vector<Ray>& rays, bool with_hit) {
  std::vector<Item> items((rays.size() + K - 1) / K);
  for (size_t g = 0; g < items.size(); ++g)
    for (int i = 0; i < K; ++i) {
      const size_t r = std::min(g * K + i, rays.size() - 1);  // pad with a valid ray
      if constexpr (requires(Item it) { it.ray; }) {
        copy_ray(items[g].ray, i, rays[r]);
        if (with_hit) clear_hit(items[g].hit, i);
      } else {
        copy_ray(items[g], i, rays[r]);
      }
    }
  return items;
}

// Passes over `items`, each from a fresh copy of `pristine`, each traced by
// `trace(context, unit)` for units [0, units) in parallel; the fastest pass
// in seconds.
template <class Item, class Trace>
double best_pass(const std::vector<Item>& pristine, std::vector<Item>& items, size_t units,
                 const RawTrace& how, size_t grain, int threads, double min_seconds, Trace trace) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  double best = std::numeric_limits<double>::infinity(), total = 0;
  for (int pass = 0; pass < 2 || (total < min_seconds && pass < 100); ++pass) {
    std::copy(pristine.begin(), pristine.end(), items.begin());
    const double start = bench_clock(how.cpu_time);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, units, grain), [&](const auto& range) {
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        if (how.coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        for (size_t i = range.begin(); i != range.end(); ++i) trace(ctx, i);
      });
    });
    const double dt = bench_clock(how.cpu_time) - start;
    best = std::min(best, dt);
    total += dt;
  }
  return best;
}

constexpr size_t kRaysPerTask = 256;  // about one tile row's samples
constexpr unsigned kStreamRun = 64;   // rays per rtcIntersect1M call

template <int K>
double time_packets(RTCScene scene, const std::vector<Ray>& rays, const RawTrace& how, int threads,
                    double min_seconds) {
  alignas(64) int full[K], last[K];
  const size_t groups = (rays.size() + K - 1) / K;
  const size_t in_last = rays.size() - (groups - 1) * K;
  for (int i = 0; i < K; ++i) {
    full[i] = -1;
    last[i] = size_t(i) < in_last ? -1 : 0;
  }
  const size_t grain = std::max<size_t>(1, kRaysPerTask / K);
  if (how.query == RawTrace::Query::Intersect) {
    using Hit = typename Packet<K>::Hit;
    const std::vector<Hit> pristine = lay_out<K, Hit>(rays, true);
    std::vector<Hit> items(pristine.size());
    return best_pass(pristine, items, groups, how, grain, threads, min_seconds,
                     [&](RTCIntersectContext& ctx, size_t i) {
                       Packet<K>::intersect(i + 1 == groups ? last : full, scene, &ctx, &items[i]);
                     });
  }
  using Shadow = typename Packet<K>::Shadow;
  const std::vector<Shadow> pristine = lay_out<K, Shadow>(rays, false);
  std::vector<Shadow> items(pristine.size());
  return best_pass(pristine, items, groups, how, grain, threads, min_seconds,
                   [&](RTCIntersectContext& ctx, size_t i) {
                     Packet<K>::occluded(i + 1 == groups ? last : full, scene, &ctx, &items[i]);
                   });
}

double time_stream(RTCScene scene, const std::vector<Ray>& rays, const RawTrace& how, int threads,
                   double min_seconds) {
  const size_t runs = (rays.size() + kStreamRun - 1) / kStreamRun;
  const size_t grain = std::max<size_t>(1, kRaysPerTask / kStreamRun);
  auto length = [&](size_t run) {
    return static_cast<unsigned>(std::min<size_t>(kStreamRun, rays.size() - run * kStreamRun));
  };
  if (how.query == RawTrace::Query::Intersect) {
    const std::vector<RTCRayHit> pristine = lay_out<1, RTCRayHit>(rays, true);
    std::vector<RTCRayHit> items(pristine.size());
    return best_pass(pristine, items, runs, how, grain, threads, min_seconds,
                     [&](RTCIntersectContext& ctx, size_t run) {
                       rtcIntersect1M(scene, &ctx, &items[run * kStreamRun], length(run),
                                      sizeof(RTCRayHit));
                     });
  }
  const std::vector<RTCRay> pristine = lay_out<1, RTCRay>(rays, false);
  std::vector<RTCRay> items(pristine.size());
  return best_pass(pristine, items, runs, how, grain, threads, min_seconds,
                   [&](RTCIntersectContext& ctx, size_t run) {
                     rtcOccluded1M(scene, &ctx, &items[run * kStreamRun], length(run),
                                   sizeof(RTCRay));
                   });
}

}  // namespace

double bench_clock(bool cpu) {
  if (!cpu)
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double time_raw_trace(const World& world, const std::vector<Ray>& rays, const RawTrace& how,
                      int threads, double min_seconds) {
  if (rays.empty()) return 0;
  RTCScene scene = world.impl_->top;
  if (how.stream) return time_stream(scene, rays, how, threads, min_seconds);
  switch (how.width) {
    case 1:
      return time_packets<1>(scene, rays, how, threads, min_seconds);
    case 4:
      return time_packets<4>(scene, rays, how, threads, min_seconds);
    case 8:
      return time_packets<8>(scene, rays, how, threads, min_seconds);
    case 16:
      return time_packets<16>(scene, rays, how, threads, min_seconds);
  }
  throw std::invalid_argument("time_raw_trace: width must be 1, 4, 8 or 16");
}

}  // namespace wingbeat::render
