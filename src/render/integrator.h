// The per-pixel integrator: direct sun with soft shadows, sky light by
// cosine-weighted hemisphere samples, over N stratified samples per pixel,
// in parallel tiles whose order never changes a pixel.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

#include "frames/frame_image.h"
#include "render/camera.h"
#include "render/compositing_film.h"
#include "render/environment.h"
#include "render/world.h"

namespace wingbeat::render {

// Told after each finished tile how many of the frame's tiles are done (for
// progress inside a long frame). Called from the worker threads one at a
// time, with `done` rising by one per call; it must be quick.
using TileDone = std::function<void(int done, int total)>;

struct IntegratorSettings {
  int width = 960, height = 540, spp = 16;
  std::uint32_t seed = 0;
  std::uint32_t frame = 1;
  int threads = 0;  // 0 = all cores
  bool motion_blur = true;  // sample times across the shutter
  scene::RenderDesc::Filter filter = scene::RenderDesc::Filter::Box;  // render/pixel_filter.h
  // Adaptive sampling (render/adaptive.h): 0 = off, every pixel takes spp.
  double noise_threshold = 0;
  int min_spp = 0;  // the first batch and the step between checks; 0 = 16
  // Set (by a signal handler) to abandon the frame: remaining tiles are
  // skipped and the caller must not use the image.
  const std::atomic<bool>* cancel = nullptr;
  const TileDone* tile_done = nullptr;  // optional; never changes a pixel
  // Optional: filled with the Cryptomatte coverage and nearest surfaces of
  // the same samples (render/compositing_film.h); never changes the beauty.
  CompositingFilm* compositing = nullptr;
};

struct RenderStats {
  double rays = 0;     // every ray traced: primary, sun and sky
  double samples = 0;  // camera samples taken, over all pixels
  double seconds = 0;  // integration only
};

// The camera at shutter open and close; rays interpolate between them.
struct ShutterCameras {
  Camera open, close;
  bool moving = false;
};

image::FrameImage integrate(const World& world, const ShutterCameras& camera, const Environment& env,
                            const IntegratorSettings& settings, RenderStats& stats);

}  // namespace wingbeat::render
