#include "app/check_command.h"

#include <cstdio>
#include <memory>

#include "app/cli_error.h"
#include "app/colour_flags.h"
#include "app/frame_check.h"
#include "app/preflight.h"
#include "app/scene_options.h"
#include "app/subcommand.h"
#include "frames/atomic_file.h"
#include "frames/frame_pattern.h"
#include "frames/frame_spec_format.h"
#include "frames/write_error.h"
#include "util/json_text.h"

namespace wingbeat::app {
namespace {

using Kind = FrameState::Kind;
constexpr Kind kKinds[] = {Kind::Whole, Kind::Missing, Kind::Truncated, Kind::Unreadable,
                           Kind::OtherSettings};

struct CheckArgs {
  std::string pattern;
  std::string scene;
  std::optional<std::string> frames;
  QualityFlags quality;
  ColourFlags colour;  // the view the frames were rendered with
  std::optional<std::string> json;
  bool quiet = false;  // the summary only
};

struct Checked {
  int frame;
  std::string path;
  FrameState state;
};

std::string json_report(const std::string& pattern, const std::string& scene,
                        const std::vector<Checked>& all, const int (&counts)[5],
                        const std::string& redo) {
  std::string j = "{\n  \"pattern\": " + image::json_string(pattern) +
                  ",\n  \"scene\": " + image::json_string(scene) +
                  ",\n  \"frames\": " + std::to_string(all.size());
  for (const Kind k : kKinds)
    j += ",\n  " + image::json_string(kind_name(k)) + ": " +
         std::to_string(counts[static_cast<int>(k)]);
  j += ",\n  \"redo\": " + image::json_string(redo) + ",\n  \"problems\": [";
  bool first = true;
  for (const Checked& c : all) {
    if (c.state.kind == Kind::Whole) continue;
    j += std::string(first ? "" : ",") + "\n    {\"frame\": " + std::to_string(c.frame) +
         ", \"path\": " + image::json_string(c.path) +
         ", \"state\": " + image::json_string(kind_name(c.state.kind)) +
         ", \"reason\": " + image::json_string(c.state.reason) + "}";
    first = false;
  }
  return j + (first ? "]\n}\n" : "\n  ]\n}\n");
}

int run_check(const CheckArgs& args) {
  scene::SceneDesc sc = load_scene_or_throw(args.scene);
  args.quality.apply(sc);
  if (!image::output_format(args.pattern))
    throw UsageError("check: unknown image format '" + args.pattern +
                     "' (use .exr, .png, .tif or .jpg)");
  const std::vector<int> frames = frames_or_throw(sc, args.frames);
  if (args.json) check_output_folder(*args.json);  // a bad path is exit 2, before the work
  const image::DisplayTransform display = args.colour.resolve(sc);
  return check_sequence(sc, frames, args.pattern, display, args.quiet, args.json);
}

}  // namespace

int check_sequence(const scene::SceneDesc& sc, const std::vector<int>& frames,
                   const std::string& out_pattern, const image::DisplayTransform& display,
                   bool quiet, const std::optional<std::string>& json) {
  const std::string pattern = image::with_frame_placeholder(out_pattern);
  const FrameKey key =
      frame_key(sc, display_key(image::output_format(pattern).value_or("png"), display));
  const std::optional<std::string> isa =
      sc.render.isa.empty() ? std::nullopt : std::optional(sc.render.isa);

  std::vector<Checked> all;
  int counts[5] = {};
  std::vector<int> redo;
  for (const int frame : frames) {
    const std::string path = image::expand_pattern(pattern, frame);
    Checked c{frame, path, inspect_frame(path, sc, frame, key, isa)};
    ++counts[static_cast<int>(c.state.kind)];
    if (c.state.kind != Kind::Whole) {
      redo.push_back(frame);
      if (!quiet)
        std::printf("frame %d: %s %s%s%s\n", frame, kind_name(c.state.kind), path.c_str(),
                    c.state.reason.empty() ? "" : ": ", c.state.reason.c_str());
    }
    all.push_back(std::move(c));
  }
  const std::string redo_spec = image::format_frame_spec(redo);
  std::printf(
      "check: %zu frames: %d whole, %d missing, %d truncated, %d unreadable, %d with other "
      "settings%s%s\n",
      frames.size(), counts[0], counts[1], counts[2], counts[3], counts[4],
      redo.empty() ? "" : "; to render again: --frames ", redo_spec.c_str());
  std::fflush(stdout);
  if (json) {
    const std::string text = json_report(out_pattern, sc.path, all, counts, redo_spec);
    try {
      image::write_file_atomically(
          *json, {reinterpret_cast<const unsigned char*>(text.data()), text.size()});
    } catch (const image::WriteError& e) {
      throw RunError(std::string("--json: ") + e.what());
    }
  }
  return redo.empty() ? kOk : kFailed;
}

std::function<int()> add_check_command(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check", "which frames on disk are missing, truncated, unreadable or of other settings");
  cmd->add_option("pattern", args->pattern, "the frames, e.g. out/clip/frame.####.png")->required();
  cmd->add_option("--scene", args->scene, "the scene they were rendered from")->required();
  cmd->add_option("--frames", args->frames, "frames to check (default: the whole clip)");
  args->quality.add_to(*cmd);
  args->colour.add_to(*cmd);
  cmd->add_option("--json", args->json, "also write the result as JSON to FILE");
  cmd->add_flag("--quiet", args->quiet, "print the summary line only");
  return run_if_given(cmd, args, run_check);
}

}  // namespace wingbeat::app
