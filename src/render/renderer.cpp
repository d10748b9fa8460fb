#include "render/renderer.h"

#include <sys/mman.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cstdint>
#include <mutex>

#include "motion/pose_batch.h"
#include "render/framing.h"
#include "scene/prop_transform.h"

namespace wingbeat::render {

namespace {

// The pages of [data, data + bytes) mapped in parallel, as a hint (ignored
// where the kernel has no MADV_POPULATE_WRITE): a 100 000-bird flock's
// flights are 109 MB, and a first touch costs a page fault per 4 KB (10 µs
// each on a virtual machine), which one thread constructing them would take
// in turn.
void map_in_parallel(void* data, std::size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  const std::size_t page = 4096, chunk = 64 * page;
  const auto first = reinterpret_cast<std::uintptr_t>(data) / page * page;
  const auto end = reinterpret_cast<std::uintptr_t>(data) + bytes;
  tbb::parallel_for(tbb::blocked_range<std::uintptr_t>(first, end, chunk), [&](const auto& r) {
    madvise(reinterpret_cast<void*>(r.begin()), r.end() - r.begin(), MADV_POPULATE_WRITE);
  });
#else
  (void)data, (void)bytes;
#endif
}

}  // namespace

std::vector<motion::Flight> plan_flights(
    const scene::SceneDesc& scene, const std::function<void(std::size_t, std::size_t)>& progress) {
  // Each bird's plan on its own (a flock's 100 000 in parallel), in order,
  // into flights with no stand-in route (Route::Unset) on pages mapped in
  // parallel.
  std::vector<motion::Flight> flights;
  flights.reserve(scene.birds.size());
  map_in_parallel(flights.data(), flights.capacity() * sizeof(motion::Flight));
  flights.assign(scene.birds.size(), motion::Flight(motion::Route(motion::Route::Unset{})));
  std::mutex told;
  std::size_t done = 0;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, flights.size(), 256), [&](const auto& r) {
    for (size_t b = r.begin(); b < r.end(); ++b)
      flights[b] = motion::plan(scene.birds[b], scene.clip);
    if (!progress) return;
    const std::lock_guard<std::mutex> lock(told);
    done += r.size();
    progress(done, flights.size());
  });
  return flights;
}

Renderer::Renderer(const scene::SceneDesc& scene, RenderVariant variant,
                   std::vector<std::shared_ptr<const geometry::BirdModel>> user_models,
                   std::vector<std::shared_ptr<const geometry::PropModel>> prop_models,
                   std::vector<motion::Flight> planned)
    : scene_(scene),
      flights_(std::move(planned)),
      user_models_(std::move(user_models)),
      prop_models_(std::move(prop_models)),
      variant_(std::move(variant)) {
  const bool strobe = !variant_.strobe_times.empty();
  if (strobe) {
    scene_.render.shutter = 0;  // each exposure of a strobe is sharp
    if (scene_.camera.mode != scene::CameraDesc::Mode::Fixed) {
      scene_.camera.mode = scene::CameraDesc::Mode::Fixed;
      scene_.camera.auto_frame = true;
    }
  }
  WorldDesc wd;
  // A strobe keeps the birds and the clip, so given plans still hold.
  if (flights_.size() != scene_.birds.size()) flights_ = plan_flights(scene_);
  for (size_t b = 0; b < scene_.birds.size(); ++b) {
    const motion::FlightDesc& d = scene_.birds[b];
    // Species meshes are shared prototypes: one model per distinct shape (a
    // user's model is shared by every bird that names its file).
    if (b < user_models_.size() && user_models_[b]) {
      wd.birds.push_back(user_models_[b].get());
    } else {
      const std::string key = d.species.name + "/" + std::to_string(d.species.span_m);
      auto& model = models_[key];
      if (!model) model = std::make_unique<geometry::BirdModel>(geometry::build_bird(d.species));
      wd.birds.push_back(model.get());
    }
    if (scene_.render.draw_route) {
      RouteCurve rc;
      for (const glm::dvec3& p : flights_[b].route.control_points())
        rc.control_points.emplace_back(p);
      rc.radius = static_cast<float>(scene_.render.route_radius);
      rc.control_polygon = scene_.render.draw_control_points;
      wd.routes.push_back(std::move(rc));
    }
  }
  // The plans hold the routes now: the description's copies of their points
  // would be 1.3 KB a bird of a 100 000-bird flock (nothing reads them here).
  for (motion::FlightDesc& d : scene_.birds) std::vector<glm::dvec3>().swap(d.route_points);
  if (strobe) {  // every bird again for each exposure after the first
    const std::vector<const geometry::BirdModel*> once = wd.birds;
    for (size_t k = 1; k < variant_.strobe_times.size(); ++k)
      wd.birds.insert(wd.birds.end(), once.begin(), once.end());
  }
  for (size_t i = 0; i < scene_.props.size() && i < prop_models_.size(); ++i)
    if (prop_models_[i])
      wd.props.push_back({prop_models_[i].get(), scene::prop_to_world(scene_.props[i])});
  time_steps_ = scene_.render.shutter > 0 ? std::max(2, scene_.render.time_steps) : 1;
  wd.time_steps = time_steps_;
  wd.isa = scene_.render.isa;
  wd.threads = scene_.render.threads;
  world_ = std::make_unique<World>(wd);
  if (!strobe) batch_ = motion::PoseBatch(std::span<const motion::Flight>(flights_));
  env_ = Environment::from(scene_);
  // Only an auto-framed camera reads the bounds; they pose every bird at up
  // to 400 times (40 µs a bird, issue 15's 100 000-bird set-up otherwise).
  if (scene_.camera.mode == scene::CameraDesc::Mode::Fixed && scene_.camera.auto_frame) {
    bounds_ = flight_bounds(flights_);
    add_prop_bounds(bounds_, wd.props);
    // A drawn control polygon must fit in an auto-framed view too.
    if (scene_.render.draw_route && scene_.render.draw_control_points)
      for (const motion::Flight& f : flights_)
        for (const glm::dvec3& p : f.route.control_points()) bounds_.add(p);
  }
  // Only the vector pass reads the steps back (renderer_passes.cpp); the
  // world keeps its own float copy. Not kept, 100 000 birds' steps would be
  // 700 000 small vectors (about 220 MB) written every frame.
  if (scene_.render.passes.vector && !strobe) {
    poses_.resize(wd.birds.size());
    for (auto& bird : poses_)
      for (PartSteps& steps : bird) steps.resize(static_cast<size_t>(time_steps_));
  }
}

std::vector<double> Renderer::step_times(int frame) const {
  // The shutter is centred on the frame's time and open for `shutter` of a
  // frame interval; steps are spread evenly across it.
  const double t = scene_.clip.time_of_frame(frame);
  const double open = scene_.render.shutter / scene_.clip.fps;
  std::vector<double> times(static_cast<size_t>(time_steps_), t);
  for (int s = 0; s < time_steps_ && time_steps_ > 1; ++s)
    times[s] = t - open / 2 + open * s / (time_steps_ - 1);
  return times;
}

void Renderer::update(int frame) {
  if (!variant_.strobe_times.empty()) {
    // Instance k·birds + b is bird b at exposure k.
    const size_t n = flights_.size();
    for (size_t k = 0; k < variant_.strobe_times.size(); ++k)
      for (size_t b = 0; b < n; ++b) {
        const motion::Pose p = motion::pose(flights_[b], variant_.strobe_times[k]);
        world_->set_bird(static_cast<int>(k * n + b), std::span(&p, 1));
      }
    world_->commit();
    return;
  }
  const std::vector<double> times = step_times(frame);
  // Poses are pure functions of (flight, time): birds in parallel, each
  // writing only its own slots, in the world straight from the batch.
  tbb::task_arena arena(scene_.render.threads > 0 ? scene_.render.threads
                                                  : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, flights_.size(), 16), [&](const auto& range) {
      // The range's birds at every step in one batch (motion/pose_batch.h).
      thread_local std::vector<std::uint32_t> lane_flights;
      thread_local std::vector<double> lane_times;
      thread_local std::vector<motion::Pose> lanes;
      lane_flights.clear();
      lane_times.clear();
      for (size_t b = range.begin(); b != range.end(); ++b)
        for (double t : times)
          lane_flights.push_back(static_cast<std::uint32_t>(b)), lane_times.push_back(t);
      lanes.resize(lane_flights.size());
      batch_.pose(lane_flights, lane_times, lanes);
      const std::span<const motion::Pose> all(lanes);
      for (size_t b = range.begin(), i = 0; b != range.end(); ++b, i += times.size()) {
        world_->set_bird(static_cast<int>(b), all.subspan(i, times.size()));
        if (poses_.empty()) continue;
        for (size_t s = 0; s < times.size(); ++s)
          for (int part = 0; part < motion::kPartCount; ++part)
            poses_[b][part][s] = lanes[i + s].part_to_world[part];
      }
    });
  });
  world_->commit();
}

Camera Renderer::camera_for_frame(int frame) const {
  const double aspect = double(scene_.render.width) / scene_.render.height;
  return camera_at(scene_.camera, scene_.clip.time_of_frame(frame), flights_, bounds_, aspect);
}

IntegratorSettings Renderer::integrator_settings(int frame, const std::atomic<bool>* cancel) const {
  IntegratorSettings st;
  st.width = scene_.render.width;
  st.height = scene_.render.height;
  st.spp = scene_.render.spp;
  st.seed = scene_.render.seed;
  st.frame = static_cast<std::uint32_t>(frame);
  st.threads = scene_.render.threads;
  st.motion_blur = time_steps_ > 1;
  st.filter = scene_.render.filter;
  st.noise_threshold = scene_.render.noise_threshold;
  st.min_spp = scene_.render.min_spp;
  st.cancel = cancel;
  return st;
}

ShutterCameras Renderer::shutter_cameras(int frame) const {
  // A camera that moves (follow, orbit) is blurred with the scene over the
  // shutter, so a tracked bird stays sharp and the ground streaks.
  ShutterCameras cams;
  const std::vector<double> times = step_times(frame);
  const double aspect = double(scene_.render.width) / scene_.render.height;
  cams.open = camera_at(scene_.camera, times.front(), flights_, bounds_, aspect);
  cams.close = camera_at(scene_.camera, times.back(), flights_, bounds_, aspect);
  cams.moving = time_steps_ > 1 && scene_.camera.mode != scene::CameraDesc::Mode::Fixed;
  return cams;
}

image::FrameImage Renderer::render_frame(int frame, FrameTiming& timing,
                                         const std::atomic<bool>* cancel,
                                         const TileDone* tile_done) {
  const auto start = std::chrono::steady_clock::now();
  update(frame);
  timing.update_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  IntegratorSettings settings = integrator_settings(frame, cancel);
  settings.tile_done = tile_done;
  const scene::PassSet& passes = scene_.render.passes;
  std::unique_ptr<CompositingFilm> film;
  if (passes.cryptomatte || passes.vector) {
    film = std::make_unique<CompositingFilm>(
        settings.width, settings.height, passes.cryptomatte ? scene_.render.cryptomatte_levels : 0,
        passes.vector);
    settings.compositing = film.get();
  }
  image::FrameImage img =
      integrate(*world_, shutter_cameras(frame), env_, settings, timing.integrate);
  finish_passes(frame, film.get(), img);
  return img;
}

}  // namespace wingbeat::render
