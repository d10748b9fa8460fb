// One scene, ready to render any frame on its own: flights planned, bird
// meshes built and shared per species, the Embree world made once.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "frames/frame_image.h"
#include "geometry/bird_mesh.h"
#include "motion/flight.h"
#include "motion/pose_batch.h"
#include "render/camera.h"
#include "render/environment.h"
#include "render/integrator.h"
#include "render/world.h"
#include "scene/scene_desc.h"

namespace wingbeat::render {

struct FrameTiming {
  double update_seconds = 0;  // poses + instance transforms + top-level commit
  RenderStats integrate;
};

// How a Renderer shows its scene. By default each bird once, at the frame's
// time. A strobe (chronophotograph, like Marey's) shows every bird at each of
// `strobe_times`, all in one image, sharp, with a camera that frames the
// whole flight unless the scene fixes one.
struct RenderVariant {
  std::vector<double> strobe_times;
};

// Every bird's plan (motion::plan), birds in parallel, in bird order: what a
// Renderer flies. Planned once, they can serve the scene's warnings too.
// `progress(done, total)`, when given, hears of each finished batch of birds
// from whichever thread planned it (one call at a time).
std::vector<motion::Flight> plan_flights(
    const scene::SceneDesc& scene,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

class Renderer {
 public:
  // `user_models[b]`, where given and not null, is bird b's own mesh (an
  // imported glTF bird) instead of its species' procedural one;
  // `prop_models[i]` is the model of scene.props[i] (a prop without one is
  // left out). `planned`, when not empty, is plan_flights(scene), made
  // already (a 100 000-bird flock's plans take seconds).
  explicit Renderer(const scene::SceneDesc& scene, RenderVariant variant = {},
                    std::vector<std::shared_ptr<const geometry::BirdModel>> user_models = {},
                    std::vector<std::shared_ptr<const geometry::PropModel>> prop_models = {},
                    std::vector<motion::Flight> planned = {});

  // `tile_done`, when given, hears of every finished tile (progress).
  image::FrameImage render_frame(int frame, FrameTiming& timing,
                                 const std::atomic<bool>* cancel = nullptr,
                                 const TileDone* tile_done = nullptr);
  // Poses the birds for `frame` (every motion-blur time step) and commits
  // the world; render_frame calls it.
  void update(int frame);
  Camera camera_for_frame(int frame) const;
  // What render_frame hands the integrator for `frame` (the benchmark traces
  // the same rays on its own).
  IntegratorSettings integrator_settings(int frame,
                                         const std::atomic<bool>* cancel = nullptr) const;
  ShutterCameras shutter_cameras(int frame) const;
  const Environment& environment() const { return env_; }

  const scene::SceneDesc& scene() const { return scene_; }
  const std::vector<motion::Flight>& flights() const { return flights_; }
  const World& world() const { return *world_; }
  std::string embree_version() const { return world_->embree_version(); }
  std::string isa() const { return world_->isa(); }
  // Shutter times of a frame's motion-blur steps.
  std::vector<double> step_times(int frame) const;

 private:
  // The selected passes into `img` (render/renderer_passes.cpp): Cryptomatte
  // and motion vectors from `film`, the AOVs not selected dropped.
  void finish_passes(int frame, const CompositingFilm* film, image::FrameImage& img) const;

  scene::SceneDesc scene_;
  std::vector<motion::Flight> flights_;
  std::map<std::string, std::unique_ptr<geometry::BirdModel>> models_;
  std::vector<std::shared_ptr<const geometry::BirdModel>> user_models_;
  std::vector<std::shared_ptr<const geometry::PropModel>> prop_models_;
  std::unique_ptr<World> world_;
  Environment env_;
  Bounds bounds_;
  RenderVariant variant_;
  int time_steps_ = 1;
  // The frame's part transforms per bird and step, kept for the vector pass
  // only (empty without it).
  std::vector<std::array<PartSteps, motion::kPartCount>> poses_;
  // Every flight's batch record (motion/pose_batch.h), copied once: a
  // frame's batches then read no Flight but its route and tables.
  motion::PoseBatch batch_;
};

}  // namespace wingbeat::render
