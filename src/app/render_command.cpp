#include "app/render_command.h"

#include <filesystem>
#include <memory>

#include "app/cli_error.h"
#include "app/preflight.h"
#include "app/scene_options.h"
#include "app/signals.h"
#include "image/frame_pattern.h"
#include "image/frame_reader.h"
#include "image/frame_writer.h"
#include "image/progress.h"
#include "image/write_error.h"
#include "render/renderer.h"
#include "scene/scene_error.h"

namespace wingbeat::app {
namespace {

struct RenderArgs {
  std::string scene;
  std::optional<std::string> out;
  std::optional<std::string> frames;
  QualityFlags quality;
  bool resume = false;
  bool quiet = false;
};

int run_render(const RenderArgs& args) {
  scene::SceneDesc sc = load_scene_or_throw(args.scene);
  args.quality.apply(sc);
  if (args.out) {
    if (!image::output_format(*args.out))
      throw UsageError("--out: unknown image format '" + *args.out +
                       "' (use .exr, .png, .tif or .jpg)");
    sc.output.pattern = *args.out;
  }
  const int last = sc.clip.frame_count;
  std::vector<int> frames;
  try {
    frames = image::parse_frame_spec(args.frames.value_or("1-" + std::to_string(last)), 1, last);
  } catch (const image::FrameSpecError& e) {
    throw UsageError(std::string("--frames: ") + e.what());
  }
  const std::string pattern = image::with_frame_placeholder(sc.output.pattern);
  check_memory(sc.render.width, sc.render.height, static_cast<int>(sc.birds.size()));
  check_output_folder(image::expand_pattern(pattern, frames.front()));

  install_interrupt_handlers();
  render::Renderer renderer(sc);
  image::Progress progress(static_cast<int>(frames.size()), args.quiet);
  image::WriteOptions options;
  options.alpha = sc.output.alpha;
  for (int frame : frames) {
    const std::string path = image::expand_pattern(pattern, frame);
    if (args.resume && image::frame_is_complete(path)) {
      progress.frame_done(frame, 0, 0, path + " (exists)");
      continue;
    }
    render::FrameTiming timing;
    image::FrameImage img = renderer.render_frame(frame, timing, &interrupted());
    if (interrupted()) {
      progress.finish();
      std::fprintf(stderr, "wingbeat: interrupted during frame %d; it was not written\n", frame);
      return kInterrupted;
    }
    image::FrameMetadata meta;
    meta.scene = sc.path;
    meta.frame = frame;
    meta.spp = sc.render.spp;
    meta.seed = sc.render.seed;
    meta.embree_version = renderer.embree_version();
    meta.embree_isa = renderer.isa();
    try {
      image::write_frame(path, img, meta, options);
    } catch (const image::WriteError& e) {
      throw RunError("frame " + std::to_string(frame) + ": " + e.what());
    }
    progress.frame_done(frame, timing.update_seconds + timing.integrate.seconds,
                        timing.integrate.rays, path);
    if (interrupted()) {  // the frame finished and is whole; stop here
      progress.finish();
      return kInterrupted;
    }
  }
  progress.finish();
  return kOk;
}

}  // namespace

std::function<int()> add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "render the clip as numbered EXR/PNG frames");
  cmd->add_option("scene", args->scene, "scene file (TOML)")->required();
  cmd->add_option("--out", args->out, "output pattern, e.g. out/clip/frame.####.exr");
  cmd->add_option("--frames", args->frames, "frames to render: 1-120, 1-120x4, 1,5,10-20");
  args->quality.add_to(*cmd);
  cmd->add_flag("--resume", args->resume, "skip frames whose file exists and reads back whole");
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  return [args, cmd]() -> int { return cmd->parsed() ? run_render(*args) : -1; };
}

}  // namespace wingbeat::app
