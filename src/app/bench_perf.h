// Issue 15's bench measures, kept apart from bench_command.cpp: the render
// efficiency on a pinned ISA (AVX2 beside the machine's own) and the clip
// written to disk while the next frame renders (clip_frame_ratio).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "scene/scene_desc.h"

namespace wingbeat::app {

// The renderer against Embree alone on one frame, both on `isa`.
struct IsaEfficiency {
  std::string isa;
  double limit_mrays = 0, render_mrays = 0;
  double efficiency() const { return limit_mrays > 0 ? render_mrays / limit_mrays : 0; }
};

// nullopt when this CPU lacks `isa`. `repeat` renders, the fastest counts;
// `method_seconds` per way of calling Embree, as for the main measure;
// `cpu_time` as LimitOptions::cpu_time (one thread).
std::optional<IsaEfficiency> measure_isa_efficiency(const scene::SceneDesc& scene, int frame,
                                                    const std::string& isa, int repeat,
                                                    double method_seconds, bool cpu_time = false);

// `frames` consecutive frames around `middle`, rendered and written into
// `dir` in the scene's output format as `wingbeat render` does it (the
// writer thread of frames/write_queue.h, one frame held). ratio = wall time
// per frame, first render to last file on disk, over the mean render time
// (update + integrate) of the same frames: 1 when writing hides entirely
// behind rendering.
struct ClipRun {
  int frames = 0;
  double wall_seconds = 0, render_seconds = 0;  // totals over the frames
  double ratio() const { return render_seconds > 0 ? wall_seconds / render_seconds : 0; }
};
ClipRun measure_clip(const scene::SceneDesc& scene, int middle, int frames,
                     const std::filesystem::path& dir);

}  // namespace wingbeat::app
