#include "app/bench_perf.h"

#include <algorithm>
#include <chrono>

#include "app/bench_clock.h"
#include "frames/frame_pattern.h"
#include "frames/frame_writer.h"
#include "frames/write_queue.h"
#include "render/bench_rays.h"
#include "render/cpu_isa.h"
#include "render/raw_trace.h"
#include "render/renderer.h"

namespace wingbeat::app {
namespace {

// Embree's ISAs from the least to the most, as cpu_isa() names them.
int isa_rank(const std::string& isa) {
  const char* order[] = {"sse2", "sse4.2", "avx", "avx2", "avx512"};
  for (int i = 0; i < 5; ++i)
    if (isa == order[i]) return i;
  return -1;
}

}  // namespace

std::optional<IsaEfficiency> measure_isa_efficiency(const scene::SceneDesc& scene, int frame,
                                                    const std::string& isa, int repeat,
                                                    double method_seconds, bool cpu_time) {
  if (isa_rank(isa) < 0 || isa_rank(isa) > isa_rank(render::cpu_isa())) return std::nullopt;
  scene::SceneDesc pinned = scene;
  pinned.render.isa = isa;
  render::Renderer renderer(pinned);
  IsaEfficiency e;
  e.isa = isa;
  render::LimitOptions options;
  options.threads = pinned.render.threads;
  options.seconds_per_method = method_seconds;
  options.cpu_time = cpu_time;
  e.limit_mrays = render::measure_embree_limit(renderer, frame, options).mrays;
  double best = 1e300, rays = 0;
  for (int k = 0; k < std::max(repeat, 1); ++k) {
    render::FrameTiming t;
    const double start = render::bench_clock(true);
    renderer.render_frame(frame, t);
    const double seconds =
        cpu_time ? render::bench_clock(true) - start : t.update_seconds + t.integrate.seconds;
    if (seconds < best) best = seconds, rays = t.integrate.rays;
  }
  e.render_mrays = rays / best * 1e-6;
  return e;
}

ClipRun measure_clip(const scene::SceneDesc& scene, int middle, int frames,
                     const std::filesystem::path& dir) {
  render::Renderer renderer(scene);
  const int count = std::clamp(frames, 1, scene.clip.frame_count);
  const int first = std::clamp(middle - count / 2, 1, scene.clip.frame_count - count + 1);
  const std::string ext = std::filesystem::path(scene.output.pattern).extension().string();
  image::WriteOptions options;
  options.alpha = scene.output.alpha;
  ClipRun run;
  run.frames = count;
  const auto start = Clock::now();
  {
    image::WriteQueue writer(1);
    for (int frame = first; frame < first + count; ++frame) {
      render::FrameTiming t;
      auto img = std::make_shared<image::FrameImage>(renderer.render_frame(frame, t));
      run.render_seconds += t.update_seconds + t.integrate.seconds;
      const std::string path =
          (dir / ("clip." + std::to_string(frame) + (ext.empty() ? ".png" : ext))).string();
      writer.push([img, path, options] { image::write_frame(path, *img, {}, options); });
    }
    writer.finish();
  }
  run.wall_seconds = seconds_since(start);
  return run;
}

}  // namespace wingbeat::app
