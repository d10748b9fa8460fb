// The benchmark's raw tracing: rays laid out in Embree's own structures and
// traced by Embree alone (1, 4, 8, 16 wide or streams), only its calls timed.
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>

#include "render/embree_world_impl.h"
#include "render/raw_trace.h"

namespace wingbeat::render {
namespace {

// One call's worth of rays in Embree's layout, for each way of tracing.
template <int K>
struct Packet;
template <>
struct Packet<1> {
  using Hit = RTCRayHit;
  using Shadow = RTCRay;
  static void intersect(const int*, RTCScene s, RTCIntersectContext* c, Hit* p) {
    rtcIntersect1(s, c, p);
  }
  static void occluded(const int*, RTCScene s, RTCIntersectContext* c, Shadow* p) {
    rtcOccluded1(s, c, p);
  }
};
// The 4-, 8- and 16-wide calls: the same shape, the valid mask first.
template <class HitPacket, class ShadowPacket, auto kIntersect, auto kOccluded>
struct WidePacket {
  using Hit = HitPacket;
  using Shadow = ShadowPacket;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, Hit* p) {
    kIntersect(v, s, c, p);
  }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Shadow* p) {
    kOccluded(v, s, c, p);
  }
};
template <>
struct Packet<4> : WidePacket<RTCRayHit4, RTCRay4, &rtcIntersect4, &rtcOccluded4> {};
template <>
struct Packet<8> : WidePacket<RTCRayHit8, RTCRay8, &rtcIntersect8, &rtcOccluded8> {};
template <>
struct Packet<16> : WidePacket<RTCRayHit16, RTCRay16, &rtcIntersect16, &rtcOccluded16> {};

// Rays in groups of K (the last group partly valid): ray i is lane i % K of
// group i / K; a ray-and-hit item starts with no hit.
template <int K, class Item>
std::vector<Item> lay_out(const std::vector<Ray>& rays) {
  std::vector<Item> items((rays.size() + K - 1) / K);
  for (size_t g = 0; g < items.size(); ++g)
    for (int i = 0; i < K; ++i) {
      const size_t r = std::min(g * K + i, rays.size() - 1);  // pad with a valid ray
      if constexpr (requires(Item it) { it.ray; }) {
        copy_ray(items[g].ray, i, rays[r]);
        clear_hit(items[g].hit, i);
      } else {
        copy_ray(items[g], i, rays[r]);
      }
    }
  return items;
}

// Passes over the rays laid out as K-wide Items, each pass from a fresh copy,
// each traced by `trace(context, items, unit)` for units [0, units) in
// parallel; the fastest pass in seconds.
template <int K, class Item, class Trace>
double best_pass(const std::vector<Ray>& rays, size_t units, bool coherent, size_t grain,
                 int threads, double min_seconds, Trace trace) {
  const std::vector<Item> pristine = lay_out<K, Item>(rays);
  std::vector<Item> items(pristine.size());
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  double best = std::numeric_limits<double>::infinity(), total = 0;
  for (int pass = 0; pass < 2 || (total < min_seconds && pass < 100); ++pass) {
    std::copy(pristine.begin(), pristine.end(), items.begin());
    const auto start = std::chrono::steady_clock::now();
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, units, grain), [&](const auto& range) {
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        for (size_t i = range.begin(); i != range.end(); ++i) trace(ctx, items.data(), i);
      });
    });
    const double dt =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
  if (how.query == RawTrace::Query::Intersect)
    return best_pass<K, typename Packet<K>::Hit>(
        rays, groups, how.coherent, grain, threads, min_seconds,
        [&](RTCIntersectContext& ctx, auto* items, size_t i) {
          Packet<K>::intersect(i + 1 == groups ? last : full, scene, &ctx, &items[i]);
        });
  return best_pass<K, typename Packet<K>::Shadow>(
      rays, groups, how.coherent, grain, threads, min_seconds,
      [&](RTCIntersectContext& ctx, auto* items, size_t i) {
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
  if (how.query == RawTrace::Query::Intersect)
    return best_pass<1, RTCRayHit>(rays, runs, how.coherent, grain, threads, min_seconds,
                                   [&](RTCIntersectContext& ctx, RTCRayHit* items, size_t run) {
                                     rtcIntersect1M(scene, &ctx, &items[run * kStreamRun],
                                                    length(run), sizeof(RTCRayHit));
                                   });
  return best_pass<1, RTCRay>(rays, runs, how.coherent, grain, threads, min_seconds,
                              [&](RTCIntersectContext& ctx, RTCRay* items, size_t run) {
                                rtcOccluded1M(scene, &ctx, &items[run * kStreamRun], length(run),
                                              sizeof(RTCRay));
                              });
}

}  // namespace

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
