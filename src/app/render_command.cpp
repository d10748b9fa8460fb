#include "app/render_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <new>

#include "app/cli_error.h"
#include "app/colour_flags.h"
#include "app/frame_check.h"
#include "app/preflight.h"
#include "app/progress.h"
#include "app/scene_options.h"
#include "app/signals.h"
#include "app/stale_temps.h"
#include "app/subcommand.h"
#include "app/user_birds.h"
#include "app/user_props.h"
#include "frames/atomic_file.h"
#include "frames/frame_pattern.h"
#include "frames/frame_writer.h"
#include "frames/preview.h"
#include "frames/write_error.h"
#include "frames/write_queue.h"
#include "render/camera_track.h"
#include "render/compositing_passes.h"
#include "render/renderer.h"
#include "scene/output_pattern.h"

namespace wingbeat::app {
namespace {

constexpr int kPreviewWidth = 360;  // px: small enough to attach to a message
// Rendered frames the writer thread holds: one, written while the next one
// renders, is all the overlap needs while a write is shorter than a render.
constexpr std::size_t kFramesInWriter = 1;

struct RenderArgs {
  std::string scene;
  std::optional<std::string> out;
  std::optional<std::string> frames;
  QualityFlags quality;
  ColourFlags colour;
  std::optional<std::string> preview;  // .gif or .mp4 of the clip
  bool resume = false;
  bool quiet = false;
  std::optional<int> cryptomatte_levels;
  std::optional<std::string> camera_track;  // a Nuke .chan file of the clip's camera
};

// Everything a render needs, settled before its first frame.
struct RenderPlan {
  scene::SceneDesc scene;
  std::vector<int> frames;
  std::vector<std::string> paths;  // parallel to frames
  FrameKey key;                    // pixel_hash(scene, display) and the view
  std::unique_ptr<image::Preview> preview;
  image::DisplayTransform display;  // PNG/JPEG/GIF's view
  UserModels user_models;           // the birds' own mesh files, read once
  UserProps props;                  // the props' files, read once
  // Every bird planned once, for the warnings and then the Renderer.
  std::vector<motion::Flight> flights;
};

// What the run did, for its last lines.
struct RenderCounts {
  int written = 0, kept = 0, stale = 0;
};

const char* plural(int n) {
  return n == 1 ? "" : "s";
}

// --preview: checked now, and the memory its frames will hold counted.
std::unique_ptr<image::Preview> plan_preview(const RenderArgs& args, const scene::SceneDesc& sc,
                                             const std::vector<int>& frames,
                                             MemoryRequest& memory) {
  if (!args.preview) return nullptr;
  try {
    image::Preview::check(*args.preview);
  } catch (const image::PreviewError& e) {
    throw UsageError(e.what());
  }
  check_output_folder(*args.preview);  // before the first frame, not after the last
  const double scale = std::min(1.0, double(kPreviewWidth) / sc.render.width);
  memory.preview_frames = static_cast<int>(frames.size());
  memory.preview_width = std::max(1, static_cast<int>(sc.render.width * scale));
  memory.preview_height = std::max(1, static_cast<int>(sc.render.height * scale));
  // Every 4th frame (1-120x4) plays at a quarter of the clip's rate, so the
  // preview lasts as long as the clip.
  const double step =
      frames.size() > 1 ? double(frames.back() - frames.front()) / double(frames.size() - 1) : 1.0;
  return std::make_unique<image::Preview>(*args.preview, sc.clip.fps / std::max(1.0, step),
                                          kPreviewWidth);
}

// Parse and validate: every check that can fail before work, in the order
// a user fixes them (scene, flags, frames, memory, output folder).
RenderPlan plan_render(const RenderArgs& args) {
  RenderPlan plan;
  plan.scene = load_scene_or_throw(args.scene, plan.flights);
  scene::SceneDesc& sc = plan.scene;
  args.quality.apply(sc);
  if (args.cryptomatte_levels) {
    if (*args.cryptomatte_levels < 1 || *args.cryptomatte_levels > 16)
      throw UsageError("--cryptomatte-levels: expected 1-16, got " +
                       std::to_string(*args.cryptomatte_levels));
    sc.render.cryptomatte_levels = *args.cryptomatte_levels;
  }
  if (args.camera_track) {
    if (!args.camera_track->ends_with(".chan"))
      throw UsageError("--camera-track: expected a .chan file, got '" + *args.camera_track + "'");
    check_output_folder(*args.camera_track);
  }
  plan.user_models = load_user_birds(sc);
  // A bird's own mesh file brings its rig (pivots, wing lengths), which the
  // plans made while loading did not know: the renderer plans those again.
  if (std::any_of(plan.user_models.begin(), plan.user_models.end(),
                  [](const auto& model) { return model != nullptr; }))
    plan.flights.clear();
  plan.props = load_user_props(sc);
  if (args.out) {
    if (!image::output_format(*args.out))
      throw UsageError("--out: unknown image format '" + *args.out +
                       "' (use .exr, .png, .tif or .jpg)");
    if (const std::string why = scene::pattern_problem(*args.out); !why.empty())
      throw UsageError("--out: " + why);  // the rule of output.pattern
    sc.output.pattern = *args.out;
  }
  plan.frames = frames_or_throw(sc, args.frames);
  const std::string pattern = image::with_frame_placeholder(sc.output.pattern);
  for (int frame : plan.frames) plan.paths.push_back(image::expand_pattern(pattern, frame));

  MemoryRequest memory;
  memory.width = sc.render.width;
  memory.height = sc.render.height;
  memory.birds = static_cast<int>(sc.birds.size());
  memory.format = image::output_format(pattern).value_or("png");
  memory.frames_in_writer = static_cast<int>(kFramesInWriter);
  plan.display = args.colour.resolve(sc);
  // The key from the passes as selected, as `check` makes it; then only what
  // the file can hold is rendered.
  plan.key = frame_key(sc, display_key(memory.format, plan.display));
  sc.render.passes = passes_for_format(sc.render.passes, memory.format);
  memory.cryptomatte_levels = sc.render.passes.cryptomatte ? sc.render.cryptomatte_levels : 0;
  memory.vector = sc.render.passes.vector;
  plan.preview = plan_preview(args, sc, plan.frames, memory);
  if (plan.preview) plan.preview->set_display(&plan.display);
  check_memory(memory);
  check_output_folder(plan.paths.front());
  return plan;
}

// --resume: true when the frame on disk is kept (and added to the preview);
// otherwise says why it is rendered again and counts it when it was stale.
bool keep_frame_on_disk(RenderPlan& plan, std::size_t i, image::Progress& progress,
                        RenderCounts& counts) {
  const std::string& path = plan.paths[i];
  image::FrameImage on_disk;
  const FrameState state =
      inspect_frame(path, plan.scene, plan.frames[i], plan.key, std::nullopt, &on_disk);
  if (state.kind == FrameState::Kind::Whole) {
    progress.frame_skipped(plan.frames[i], path);
    ++counts.kept;
    if (plan.preview) plan.preview->add(on_disk);  // the kept frame is in the clip too
    return true;
  }
  if (state.kind == FrameState::Kind::OtherSettings) ++counts.stale;
  if (!state.reason.empty())
    std::fprintf(stderr, "wingbeat: resume: rendering %s again: %s\n", path.c_str(),
                 state.reason.c_str());
  return false;
}

image::FrameImage render_one(render::Renderer& renderer, const scene::SceneDesc& sc, int frame,
                             const render::TileDone& tiles, render::FrameTiming& timing) {
  try {
    return renderer.render_frame(frame, timing, &interrupted(), &tiles);
  } catch (const std::bad_alloc&) {
    throw RunError("frame " + std::to_string(frame) + ": out of memory while rendering " +
                   std::to_string(sc.render.width) + "x" + std::to_string(sc.render.height));
  } catch (const std::exception& e) {
    throw RunError("frame " + std::to_string(frame) + ": " + e.what());
  }
}

void write_one(const std::string& path, const image::FrameImage& img,
               const image::FrameMetadata& meta, const image::WriteOptions& options) {
  const std::string frame = std::to_string(*meta.frame);
  try {
    image::write_frame(path, img, meta, options);
  } catch (const image::WriteError& e) {
    throw RunError("frame " + frame + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw RunError("frame " + frame + ": out of memory while encoding " + path);
  } catch (const std::exception& e) {
    throw RunError("frame " + frame + ": cannot write " + path + ": " + e.what());
  }
}

int interrupted_exit(image::Progress& progress, const std::string& what, int written) {
  progress.finish();
  std::fprintf(stderr,
               "wingbeat: interrupted by %s %s; %d frame%s written this run stay valid; "
               "run again with --resume to render the rest\n",
               signal_name(interrupt_signal()), what.c_str(), written, plural(written));
  return kInterrupted;
}

// Progress is told from the render threads (tiles) and the writer thread
// (a frame written); one lock keeps its lines whole.
struct SharedProgress {
  image::Progress& progress;
  std::mutex mutex;
};

image::FrameImage render_one(render::Renderer& renderer, const scene::SceneDesc& sc, int frame,
                             SharedProgress& shared, render::FrameTiming& timing) {
  const render::TileDone tiles = [&](int done, int total) {
    const std::lock_guard lock(shared.mutex);
    shared.progress.tiles_done(frame, done, total);
  };
  return render_one(renderer, sc, frame, tiles, timing);
}

// Frame i, rendered, handed to the writer thread: written (atomically, after
// the frames before it), added to the preview, then reported.
image::WriteQueue::Write write_later(RenderPlan& plan, std::size_t i, image::FrameImage img,
                                     image::FrameMetadata meta, const image::WriteOptions& options,
                                     const render::FrameTiming& timing, SharedProgress& shared,
                                     RenderCounts& counts) {
  auto frame = std::make_shared<image::FrameImage>(std::move(img));
  return [&plan, i, frame, meta = std::move(meta), options, timing, &shared, &counts] {
    write_one(plan.paths[i], *frame, meta, options);
    ++counts.written;
    if (plan.preview) plan.preview->add(*frame);
    const std::lock_guard lock(shared.mutex);
    shared.progress.frame_done(plan.frames[i], timing.update_seconds + timing.integrate.seconds,
                               timing.integrate.rays, plan.paths[i]);
  };
}

// --camera-track: the clip's camera, every frame, as a Nuke .chan file.
void write_camera_track(const std::string& path, const render::Renderer& renderer) {
  const std::string text = render::chan_track(renderer);
  try {
    image::write_file_atomically(
        path, {reinterpret_cast<const unsigned char*>(text.data()), text.size()});
  } catch (const std::exception& e) {
    throw RunError(std::string("--camera-track: ") + e.what());
  }
}

// The frame loop: kept, or rendered here and written by the writer thread
// while the next frame renders. Returns kOk, or kInterrupted when a signal
// stopped it; either way every frame rendered before is written whole.
int render_frames(RenderPlan& plan, const RenderArgs& args, image::Progress& progress,
                  RenderCounts& counts) {
  render::Renderer renderer(plan.scene, {}, plan.user_models, plan.props, std::move(plan.flights));
  if (args.camera_track) write_camera_track(*args.camera_track, renderer);
  const bool exr = image::output_format(plan.paths.front()) == std::optional<std::string>("exr");
  image::WriteOptions options;
  options.alpha = plan.scene.output.alpha;
  SharedProgress shared{progress, {}};
  image::WriteQueue writer(kFramesInWriter);
  auto stop = [&](const std::string& what) {
    writer.finish();  // the frames already rendered are written, whole
    return interrupted_exit(progress, what, counts.written);
  };
  options.display = &plan.display;
  for (std::size_t i = 0; i < plan.frames.size(); ++i) {
    const int frame = plan.frames[i];
    if (interrupted()) return stop("before frame " + std::to_string(frame));
    if (args.resume) {
      if (plan.preview) writer.finish();  // the preview takes frames in clip order, kept ones too
      const std::lock_guard lock(shared.mutex);
      if (keep_frame_on_disk(plan, i, progress, counts)) continue;
    }
    render::FrameTiming timing;
    image::FrameImage img = render_one(renderer, plan.scene, frame, shared, timing);
    if (interrupted()) return stop("during frame " + std::to_string(frame) + " (not written)");
    image::FrameMetadata meta =
        frame_metadata(plan.scene, frame, plan.key, renderer.embree_version(), renderer.isa());
    if (exr) meta.camera = render::camera_header(renderer.camera_for_frame(frame));
    writer.push(
        write_later(plan, i, std::move(img), std::move(meta), options, timing, shared, counts));
  }
  writer.finish();
  progress.finish();
  return kOk;
}

// After the last frame: the preview, and what --resume did.
int finish_render(RenderPlan& plan, const RenderArgs& args, image::Progress& progress,
                  const RenderCounts& counts) {
  if (plan.preview) {
    try {
      plan.preview->finish();
    } catch (const image::WriteError& e) {
      throw RunError(std::string("preview: ") + e.what());
    }
    if (!args.quiet) std::fprintf(stderr, "wingbeat: preview %s\n", args.preview->c_str());
  }
  if (interrupted())  // the last frame was being written when the signal came; it is whole
    return interrupted_exit(progress, "while the last frame was written (it is whole)",
                            counts.written);
  if (args.resume && !args.quiet) {
    std::string stale;
    if (counts.stale > 0)
      stale = " (" + std::to_string(counts.stale) + " of them stale: made from another scene " +
              "or with other settings)";
    std::fprintf(stderr, "wingbeat: resume: %d frame%s rendered%s, %d already complete on disk\n",
                 counts.written, plural(counts.written), stale.c_str(), counts.kept);
  }
  return kOk;
}

int run_render(const RenderArgs& args) {
  // From the start, so that a signal during loading or the checks below stops
  // the run cleanly before its first frame instead of killing it mid-check.
  install_interrupt_handlers();
  RenderPlan plan = plan_render(args);
  for (const std::string& removed : remove_stale_temps(plan.paths))
    std::fprintf(stderr, "wingbeat: removed %s, left by a render that was killed\n",
                 removed.c_str());
  if (interrupted()) {
    std::fprintf(stderr, "wingbeat: interrupted by %s before the first frame\n",
                 signal_name(interrupt_signal()));
    return kInterrupted;
  }
  image::Progress progress(static_cast<int>(plan.frames.size()), args.quiet);
  RenderCounts counts;
  if (const int rc = render_frames(plan, args, progress, counts); rc != kOk) return rc;
  return finish_render(plan, args, progress, counts);
}

}  // namespace

std::function<int()> add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd =
      add_scene_command(app, "render", "render the clip as numbered EXR/PNG frames", args->scene);
  cmd->add_option("--out", args->out, "output pattern, e.g. out/clip/frame.####.exr");
  add_frames_option(*cmd, args->frames, "frames to render");
  args->quality.add_to(*cmd);
  args->colour.add_to(*cmd);
  cmd->add_flag("--resume", args->resume,
                "skip frames that are on disk, read back whole and were made from the same "
                "scene at the same resolution, spp and seed");
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->add_option(
      "--cryptomatte-levels", args->cryptomatte_levels,
      "Cryptomatte ranks per type (1-16, default 6), with passes = [..., \"cryptomatte\"]");
  cmd->add_option(
      "--camera-track", args->camera_track,
      "also write the clip's camera as a Nuke .chan file (frame, translate, rotate ZXY, "
      "vertical field of view)");
  cmd->add_option(
      "--preview", args->preview,
      "also write the clip as an animated .gif (or .mp4 with ffmpeg), at most 360 px wide");
  return run_if_given(cmd, args, run_render);
}

}  // namespace wingbeat::app
