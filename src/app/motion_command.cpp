#include "app/motion_command.h"

#include <tbb/global_control.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <span>

#include "app/cli_error.h"
#include "app/preflight.h"
#include "app/scene_options.h"
#include "app/subcommand.h"
#include "app/user_birds.h"
#include "figure/plot.h"
#include "frames/atomic_file.h"
#include "frames/frame_pattern.h"
#include "frames/write_error.h"
#include "motion/part_record.h"
#include "motion/record.h"
#include "util/angles.h"

namespace wingbeat::app {
namespace {

constexpr double kDeg = util::kDegPerRad;

struct MotionArgs {
  std::string scene;
  std::string csv;
  std::string plot;
  std::string parts;  // every part's world transform per frame
  std::string bird;   // name or index for the plot
  std::optional<std::string> frames;
  std::optional<int> threads;
};

std::string csv_text(const scene::SceneDesc& sc, const std::vector<motion::Flight>& flights,
                     const std::vector<int>& frames) {
  std::string out(motion::record_header());
  out += '\n';
  for (int k : frames)
    for (size_t b = 0; b < flights.size(); ++b) {
      const motion::Pose p = motion::pose(flights[b], sc.clip.time_of_frame(k));
      out +=
          motion::record_row(k, sc.bird_names[b], flights[b].model(), p, flights[b].desc.species);
      out += '\n';
    }
  return out;
}

std::string parts_text(const scene::SceneDesc& sc, const std::vector<motion::Flight>& flights,
                       const std::vector<int>& frames) {
  std::string out(motion::part_record_header());
  out += '\n';
  for (int k : frames)
    for (size_t b = 0; b < flights.size(); ++b)
      out += motion::part_record_rows(k, sc.bird_names[b],
                                      motion::pose(flights[b], sc.clip.time_of_frame(k)));
  return out;
}

size_t find_bird(const scene::SceneDesc& sc, const std::string& which) {
  if (which.empty()) return 0;
  for (size_t b = 0; b < sc.bird_names.size(); ++b)
    if (sc.bird_names[b] == which || std::to_string(b) == which) return b;
  throw UsageError("--bird: no bird named or numbered '" + which + "' in " + sc.path);
}

// The curves an animator looks at, sampled finer than the frames so that
// fast wing beats are drawn as they are, with the mode timeline behind them.
image::PlotData plot_data(const scene::SceneDesc& sc, const motion::Flight& f,
                          const std::string& name) {
  image::PlotData d;
  d.title = sc.name + " — " + name + " (" + f.desc.species.name + ", " +
            std::string(motion::model_name(f.model())) + " model)";
  const double duration = sc.clip.duration();
  const int n = std::clamp(static_cast<int>(duration * 240), 200, 20000);
  image::PlotPanel arm1{"inner wing (arm1)", "degrees", {}},
      arm2{"hand wing (arm2)", "degrees", {}}, body{"body attitude", "degrees", {}};
  arm1.series = {{"flap", {0.85f, 0.2f, 0.15f}, {}}, {"sweep", {0.15f, 0.4f, 0.85f}, {}}};
  arm2.series = {{"flap", {0.85f, 0.2f, 0.15f}, {}}, {"sweep", {0.15f, 0.4f, 0.85f}, {}}};
  body.series = {{"bank", {0.55f, 0.2f, 0.7f}, {}}, {"climb", {0.1f, 0.6f, 0.3f}, {}}};
  for (int i = 0; i < n; ++i) {
    const double t = duration * i / (n - 1);
    // A new band where the name changes (modes, styles).
    const auto extend = [&](std::vector<image::ModeSpan>& spans, const std::string& label) {
      if (!spans.empty() && spans.back().mode == label) return;
      if (!spans.empty()) spans.back().t1 = t;
      spans.push_back({t, duration, label});
    };
    const motion::BirdState s = motion::pose(f, t).state;
    d.time_s.push_back(t);
    arm1.series[0].values.push_back(s.left_wing.arm1_flap * kDeg);
    arm1.series[1].values.push_back(s.left_wing.arm1_sweep * kDeg);
    arm2.series[0].values.push_back(s.left_wing.arm2_flap * kDeg);
    arm2.series[1].values.push_back(s.left_wing.arm2_sweep * kDeg);
    body.series[0].values.push_back(s.bank * kDeg);
    body.series[1].values.push_back(s.climb * kDeg);
    std::string mode(motion::mode_name(s.mode));
    if (s.from_mode) mode = std::string(motion::mode_name(*s.from_mode)) + "→" + mode;
    extend(d.modes, mode);
    extend(d.styles, std::string(motion::style_name(s.style)));
  }
  d.panels = {arm1, arm2, body};
  return d;
}

int run_motion(const MotionArgs& args) {
  // Threads for a flock's simulation; the record is the same with any number.
  std::optional<tbb::global_control> limit;
  if (args.threads) {
    if (*args.threads < 0 || *args.threads > 1024)
      throw UsageError("--threads: expected 0-1024, got " + std::to_string(*args.threads));
    if (*args.threads > 0)
      limit.emplace(tbb::global_control::max_allowed_parallelism,
                    static_cast<std::size_t>(*args.threads));
  }
  scene::SceneDesc sc = load_scene_or_throw(args.scene);
  // A user's bird brings its own rig (pivots, wing lengths): the record's
  // wing tips and part transforms are that bird's.
  (void)load_user_birds(sc);
  const std::vector<int> frames = frames_or_throw(sc, args.frames);
  const size_t plot_bird = find_bird(sc, args.bird);
  // Bad output paths are bad arguments: exit 2 before any work, as render does.
  if (!args.plot.empty() && image::output_format(args.plot) != "png")
    throw UsageError("--plot: expected a .png file, got '" + args.plot + "'");
  if (!args.csv.empty()) check_output_folder(args.csv);
  if (!args.plot.empty()) check_output_folder(args.plot);
  std::vector<motion::Flight> flights;
  for (const motion::FlightDesc& d : sc.birds) flights.push_back(motion::plan(d, sc.clip));
  try {
    if (!args.plot.empty()) {
      if (image::output_format(args.plot) != "png")
        throw UsageError("--plot: expected a .png file, got '" + args.plot + "'");
    }
    if (!args.parts.empty()) {
      const std::string text = parts_text(sc, flights, frames);
      image::write_file_atomically(
          args.parts, std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
    }
    if (args.csv.empty() && args.plot.empty() && args.parts.empty()) {
      std::cout << csv_text(sc, flights, frames);
      return kOk;
    }
    if (!args.csv.empty()) {
      const std::string text = csv_text(sc, flights, frames);
      image::write_file_atomically(
          args.csv, std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
    }
    if (!args.plot.empty())
      image::write_plot(args.plot, plot_data(sc, flights[plot_bird], sc.bird_names[plot_bird]));
  } catch (const image::WriteError& e) {
    throw RunError(e.what());
  }
  return kOk;
}

}  // namespace

std::function<int()> add_motion_command(CLI::App& app) {
  auto args = std::make_shared<MotionArgs>();
  CLI::App* cmd =
      add_scene_command(app, "motion", "write the per-frame motion record and plot", args->scene);
  cmd->add_option("--csv", args->csv,
                  "per-frame record (spec §10 columns); stdout without --csv/--plot");
  cmd->add_option("--parts", args->parts, "every rig part's world transform per frame (CSV)");
  cmd->add_option("--plot", args->plot, "function curves of one bird as PNG");
  cmd->add_option("--bird", args->bird, "the bird to plot, by name or index (default the first)");
  add_frames_option(*cmd, args->frames, "frames of the record");
  cmd->add_option("--threads", args->threads, "threads for a flock's simulation (0 = all cores)");
  return run_if_given(cmd, args, run_motion);
}

}  // namespace wingbeat::app
