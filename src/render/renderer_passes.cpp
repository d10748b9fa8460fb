// Renderer::finish_passes: the compositing passes a frame's [render] passes
// select (docs/compositing.md).
#include "render/compositing_passes.h"
#include "render/motion_vectors.h"
#include "render/renderer.h"

namespace wingbeat::render {

void Renderer::finish_passes(int frame, const CompositingFilm* film, image::FrameImage& img) const {
  const scene::PassSet& passes = scene_.render.passes;
  // Freed, not just emptied: a frame waiting for the writer holds only these.
  if (!passes.depth) img.depth = {};
  if (!passes.normal) img.normal = {};
  if (!passes.id) img.id = {};
  if (!film) return;
  if (passes.cryptomatte) img.cryptomatte = cryptomatte_layers(*film, scene_.bird_names);
  if (passes.vector && variant_.strobe_times.empty()) {
    MotionFrames m;
    m.width = img.width;
    m.height = img.height;
    m.steps = &poses_;
    const double dt = 1.0 / scene_.clip.fps, t = scene_.clip.time_of_frame(frame);
    for (const motion::Flight& f : flights_) {
      m.now.push_back(motion::pose(f, t).part_to_world);
      m.before.push_back(motion::pose(f, t - dt).part_to_world);
      m.after.push_back(motion::pose(f, t + dt).part_to_world);
    }
    m.camera_now = camera_for_frame(frame);
    m.camera_before = camera_for_frame(frame - 1);
    m.camera_after = camera_for_frame(frame + 1);
    img.motion = motion_vectors(*film, m);
  }
}

}  // namespace wingbeat::render
