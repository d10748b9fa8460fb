#include "app/render_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <new>

#include "app/cli_error.h"
#include "app/preflight.h"
#include "app/scene_options.h"
#include "app/signals.h"
#include "app/stale_temps.h"
#include "app/user_birds.h"
#include "image/frame_pattern.h"
#include "image/frame_reader.h"
#include "image/frame_writer.h"
#include "image/preview.h"
#include "image/progress.h"
#include "image/write_error.h"
#include "render/renderer.h"

namespace wingbeat::app {
namespace {

constexpr int kPreviewWidth = 360;  // px: small enough to attach to a message

struct RenderArgs {
  std::string scene;
  std::optional<std::string> out;
  std::optional<std::string> frames;
  QualityFlags quality;
  std::optional<std::string> preview;  // .gif or .mp4 of the clip
  bool resume = false;
  bool quiet = false;
};

image::FrameMetadata metadata_for(const scene::SceneDesc& sc, const render::Renderer& renderer,
                                  int frame) {
  image::FrameMetadata meta;
  meta.scene = sc.path;
  meta.frame = frame;
  meta.spp = sc.render.spp;
  meta.seed = sc.render.seed;
  meta.embree_version = renderer.embree_version();
  meta.embree_isa = renderer.isa();
  return meta;
}

// Why --resume must render a frame on disk again, or nothing when it may keep
// it (then `image` holds it): the file must decode whole, at today's size, and
// a frame this program wrote must have been made with today's samples and seed
// (a sequence resumed with another --spp or --resolution would mix two).
// An empty reason: the frame is simply missing.
std::optional<std::string> why_render_again(const std::string& path, const scene::SceneDesc& sc,
                                            int frame, image::FrameImage& image) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return "";
  image::FrameMetadata m;
  try {
    image = image::read_frame(path);
    m = image::read_frame_metadata(path);
  } catch (const image::ReadError& e) {
    // OIIO's reasons can span lines; the path is already in our own line.
    std::string reason = e.what();
    if (const auto at = reason.find(path + ": "); at != std::string::npos)
      reason.erase(0, at + path.size() + 2);
    while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
    for (char& c : reason)
      if (c == '\n') c = ';';
    return "it does not read back whole: " + reason;
  }
  const auto text = [](auto v) { return std::to_string(v); };
  if (image.width != sc.render.width || image.height != sc.render.height)
    return "it is " + text(image.width) + "x" + text(image.height) + ", not " +
           text(sc.render.width) + "x" + text(sc.render.height);
  if (m.frame && *m.frame != frame) return "it holds frame " + text(*m.frame);
  if (m.spp && *m.spp != sc.render.spp)
    return "it was made with spp " + text(*m.spp) + ", not " + text(sc.render.spp);
  if (m.seed && *m.seed != sc.render.seed)
    return "it was made with seed " + text(*m.seed) + ", not " + text(sc.render.seed);
  return std::nullopt;
}

int interrupted_exit(image::Progress& progress, const std::string& what, int written) {
  progress.finish();
  std::fprintf(stderr,
               "wingbeat: interrupted by %s %s; %d frame%s written this run stay valid; "
               "run again with --resume to render the rest\n",
               signal_name(interrupt_signal()), what.c_str(), written, written == 1 ? "" : "s");
  return kInterrupted;
}

int run_render(const RenderArgs& args) {
  // From the start, so that a signal during loading or the checks below stops
  // the run cleanly before its first frame instead of killing it mid-check.
  install_interrupt_handlers();
  scene::SceneDesc sc = load_scene_or_throw(args.scene);
  args.quality.apply(sc);
  const UserModels user_models = load_user_birds(sc);
  if (args.out) {
    if (!image::output_format(*args.out))
      throw UsageError("--out: unknown image format '" + *args.out +
                       "' (use .exr, .png, .tif or .jpg)");
    sc.output.pattern = *args.out;
  }
  const std::vector<int> frames = frames_or_throw(sc, args.frames);
  const std::string pattern = image::with_frame_placeholder(sc.output.pattern);
  std::vector<std::string> paths;
  for (int frame : frames) paths.push_back(image::expand_pattern(pattern, frame));

  MemoryRequest memory;
  memory.width = sc.render.width;
  memory.height = sc.render.height;
  memory.birds = static_cast<int>(sc.birds.size());
  memory.format = image::output_format(pattern).value_or("png");
  std::unique_ptr<image::Preview> preview;
  if (args.preview) {
    try {
      image::Preview::check(*args.preview);
    } catch (const image::PreviewError& e) {
      throw UsageError(e.what());
    }
    const double scale = std::min(1.0, double(kPreviewWidth) / sc.render.width);
    memory.preview_frames = static_cast<int>(frames.size());
    memory.preview_width = std::max(1, static_cast<int>(sc.render.width * scale));
    memory.preview_height = std::max(1, static_cast<int>(sc.render.height * scale));
    // Every 4th frame (1-120x4) plays at a quarter of the clip's rate, so the
    // preview lasts as long as the clip.
    const double step = frames.size() > 1
                            ? double(frames.back() - frames.front()) / double(frames.size() - 1)
                            : 1.0;
    preview = std::make_unique<image::Preview>(*args.preview, sc.clip.fps / std::max(1.0, step),
                                               kPreviewWidth);
  }
  check_memory(memory);
  check_output_folder(paths.front());

  for (const std::string& removed : remove_stale_temps(paths))
    std::fprintf(stderr, "wingbeat: removed %s, left by a render that was killed\n",
                 removed.c_str());
  if (interrupted()) {
    std::fprintf(stderr, "wingbeat: interrupted by %s before the first frame\n",
                 signal_name(interrupt_signal()));
    return kInterrupted;
  }

  render::Renderer renderer(sc, {}, user_models);
  image::Progress progress(static_cast<int>(frames.size()), args.quiet);
  image::WriteOptions options;
  options.alpha = sc.output.alpha;
  int written = 0, kept = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const int frame = frames[i];
    const std::string& path = paths[i];
    if (interrupted())
      return interrupted_exit(progress, "before frame " + std::to_string(frame), written);
    if (args.resume) {
      image::FrameImage on_disk;
      const auto why = why_render_again(path, sc, frame, on_disk);
      if (!why) {
        progress.frame_skipped(frame, path);
        ++kept;
        if (preview) preview->add(on_disk);  // the kept frame is in the clip too
        continue;
      }
      if (!why->empty())
        std::fprintf(stderr, "wingbeat: resume: rendering %s again: %s\n", path.c_str(),
                     why->c_str());
    }
    render::FrameTiming timing;
    image::FrameImage img;
    try {
      img = renderer.render_frame(frame, timing, &interrupted());
    } catch (const std::bad_alloc&) {
      throw RunError("frame " + std::to_string(frame) + ": out of memory while rendering " +
                     std::to_string(sc.render.width) + "x" + std::to_string(sc.render.height));
    } catch (const std::exception& e) {
      throw RunError("frame " + std::to_string(frame) + ": " + e.what());
    }
    if (interrupted()) {
      return interrupted_exit(progress, "during frame " + std::to_string(frame) + " (not written)",
                              written);
    }
    try {
      image::write_frame(path, img, metadata_for(sc, renderer, frame), options);
    } catch (const image::WriteError& e) {
      throw RunError("frame " + std::to_string(frame) + ": " + e.what());
    } catch (const std::bad_alloc&) {
      throw RunError("frame " + std::to_string(frame) + ": out of memory while encoding " + path);
    } catch (const std::exception& e) {
      throw RunError("frame " + std::to_string(frame) + ": cannot write " + path + ": " + e.what());
    }
    ++written;
    if (preview) preview->add(img);
    progress.frame_done(frame, timing.update_seconds + timing.integrate.seconds,
                        timing.integrate.rays, path);
  }
  progress.finish();
  if (preview) {
    try {
      preview->finish();
    } catch (const image::WriteError& e) {
      throw RunError(std::string("preview: ") + e.what());
    }
    if (!args.quiet) std::fprintf(stderr, "wingbeat: preview %s\n", args.preview->c_str());
  }
  if (interrupted())  // the last frame was being written when the signal came; it is whole
    return interrupted_exit(progress, "while the last frame was written (it is whole)", written);
  if (args.resume && !args.quiet)
    std::fprintf(stderr, "wingbeat: resume: %d frame%s rendered, %d already complete on disk\n",
                 written, written == 1 ? "" : "s", kept);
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
  cmd->add_flag("--resume", args->resume,
                "skip frames that are on disk, read back whole and were made at the same "
                "resolution, spp and seed");
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->add_option(
      "--preview", args->preview,
      "also write the clip as an animated .gif (or .mp4 with ffmpeg), at most 360 px wide");
  return [args, cmd]() -> int { return cmd->parsed() ? run_render(*args) : -1; };
}

}  // namespace wingbeat::app
