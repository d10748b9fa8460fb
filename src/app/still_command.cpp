#include "app/still_command.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "app/cli_error.h"
#include "app/colour_flags.h"
#include "app/frame_check.h"
#include "app/preflight.h"
#include "app/scene_options.h"
#include "app/user_birds.h"
#include "app/user_props.h"
#include "figure/panel_grid.h"
#include "figure/text.h"
#include "frames/frame_pattern.h"
#include "frames/frame_writer.h"
#include "frames/write_error.h"
#include "motion/flight.h"
#include "render/framing.h"
#include "render/renderer.h"
#include "scene/prop_transform.h"

namespace wingbeat::app {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr int kMaxSide = 16384;

enum class Layout { Strobe, Sheet, Compare };
enum class PanelKind { Frame, Strobe };
enum class Framing { Shared, Each };

struct StillArgs {
  std::vector<std::string> scenes;
  std::string out;
  Layout layout = Layout::Strobe;
  PanelKind panel = PanelKind::Frame;
  Framing framing = Framing::Shared;
  int count = 8;
  std::optional<int> frame;
  int columns = 0;
  std::optional<std::string> title;  // given but empty: no title
  QualityFlags quality;
  ColourFlags colour;
};

// One render of the still: its scene (cut to the panel's birds), the frame it
// shows, the exposures of a strobe (0: a single frame) and the lines under it.
struct PanelJob {
  scene::SceneDesc scene;
  int frame = 1;
  int strobe_count = 0;
  std::vector<std::string> labels;
};

// Everything a still needs, checked before the first render (as pbrt creates
// and checks the whole scene before it renders).
struct StillPlan {
  Layout layout = Layout::Strobe;
  std::vector<PanelJob> jobs;
  int columns = 0;
  std::string title;  // "" = none
  image::FrameMetadata meta;
  image::DisplayTransform display;  // PNG/JPEG's view
};

// Which Embree made the still, for its metadata (references check it).
struct EmbreeBuild {
  std::string version, isa;
};

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

// K exposure times spread evenly over the clip, both ends included.
std::vector<double> strobe_times(const scene::SceneDesc& sc, int k) {
  std::vector<double> t;
  for (int i = 0; i < k; ++i)
    t.push_back(k == 1 ? sc.clip.duration() / 2 : sc.clip.duration() * i / (k - 1));
  return t;
}

// What the motion record says about the first bird at this frame: the sheet's
// second label line (mode, blend weight, bank), as in Fig. 5.1's sequence.
std::string motion_label(const scene::SceneDesc& sc, int frame) {
  if (sc.birds.empty()) return "";
  const motion::Flight f = motion::plan(sc.birds[0], sc.clip);
  const motion::BirdState s = motion::pose(f, sc.clip.time_of_frame(frame)).state;
  std::string mode(motion::mode_name(s.mode));
  if (s.from_mode) mode = std::string(motion::mode_name(*s.from_mode)) + "→" + mode;
  return mode + format("  alpha %.2f", s.alpha) + format("  bank %.0f°", s.bank * kDeg);
}

int frame_at(const scene::SceneDesc& sc, double time) {
  return std::clamp(static_cast<int>(std::lround(time * sc.clip.fps)) + 1, 1, sc.clip.frame_count);
}

void check_fits(int count, int w, int h, int lines, int columns) {
  const image::GridLayout g = image::grid_layout(count, w, h, lines, columns, true);
  if (g.width > kMaxSide || g.height > kMaxSide)
    throw UsageError("the panels do not fit: " + std::to_string(count) + " panels of " +
                     std::to_string(w) + "x" + std::to_string(h) + " make a " +
                     std::to_string(g.width) + "x" + std::to_string(g.height) +
                     " still, larger than 16384 a side; lower --count or --resolution");
}

// The flags that do not depend on the scenes.
void check_args(const StillArgs& a) {
  if (a.count < 1) throw UsageError("--count: expected 1 or more, got " + std::to_string(a.count));
  if (a.count > 1024)
    throw UsageError("--count: expected at most 1024, got " + std::to_string(a.count));
  if (!image::output_format(a.out))
    throw UsageError("-o: unknown image format '" + a.out + "' (use .png, .exr, .tif or .jpg)");
  if (a.layout != Layout::Compare && a.scenes.size() > 1)
    throw UsageError("--layout " + std::string(a.layout == Layout::Strobe ? "strobe" : "sheet") +
                     " takes one scene, got " + std::to_string(a.scenes.size()));
  if (a.layout != Layout::Compare && a.frame)
    throw UsageError("--frame: only used with --layout compare");
}

PanelJob strobe_job(const scene::SceneDesc& sc, int count) {
  check_memory(sc.render.width, sc.render.height, int(sc.birds.size()) * count);
  return {sc, 1, count, {}};
}

std::vector<PanelJob> sheet_jobs(const scene::SceneDesc& sc, int count, int columns) {
  check_fits(count, sc.render.width, sc.render.height, 2, columns);
  std::vector<PanelJob> jobs;
  const int n = sc.clip.frame_count;
  for (int i = 0; i < count; ++i) {
    const int frame =
        count == 1 ? 1 : 1 + static_cast<int>(std::lround(double(i) * (n - 1) / (count - 1)));
    jobs.push_back(
        {sc,
         frame,
         0,
         {"frame " + std::to_string(frame) + format("   %.2f s", sc.clip.time_of_frame(frame)),
          motion_label(sc, frame)}});
  }
  return jobs;
}

// The sides of a comparison: the scenes, or the birds of one scene.
std::vector<std::pair<scene::SceneDesc, std::string>> compare_sides(
    const std::vector<scene::SceneDesc>& scenes) {
  const scene::SceneDesc& first = scenes[0];
  std::vector<std::pair<scene::SceneDesc, std::string>> sides;
  if (scenes.size() > 1) {
    for (scene::SceneDesc sc : scenes) {
      sc.camera = first.camera;  // the same camera for every panel
      const std::string name = sc.name;
      sides.emplace_back(std::move(sc), name);
    }
    return sides;
  }
  if (first.birds.size() < 2)
    throw UsageError(
        "--layout compare needs two or more scenes, or a scene with two or more birds; " +
        first.path + " has one bird");
  for (size_t b = 0; b < first.birds.size(); ++b) {
    scene::SceneDesc one = first;
    one.birds = {first.birds[b]};
    one.bird_names = {first.bird_names[b]};
    one.camera.follow_bird = 0;
    sides.emplace_back(std::move(one), first.bird_names[b]);
  }
  return sides;
}

// Panels whose camera frames their own birds (a fixed camera without a
// position, or any strobe, which the renderer frames whole) all get one fixed
// camera that frames every panel's birds and props, so they are seen at one
// scale.
void share_framing(std::vector<PanelJob>& jobs) {
  const auto self_framed = [](const PanelJob& j) {
    const scene::CameraDesc& c = j.scene.camera;
    return (c.mode == scene::CameraDesc::Mode::Fixed && c.auto_frame) ||
           (j.strobe_count > 0 && c.mode != scene::CameraDesc::Mode::Fixed);
  };
  render::Bounds all;
  bool any = false;
  for (const PanelJob& j : jobs) {
    if (!self_framed(j)) continue;
    // The props too, as the renderer's own auto framing has them.
    const UserProps models = load_user_props(j.scene);
    std::vector<render::PropPlacement> props;
    for (size_t i = 0; i < j.scene.props.size() && i < models.size(); ++i)
      if (models[i]) props.push_back({models[i].get(), scene::prop_to_world(j.scene.props[i])});
    const render::Bounds b = render::framing_bounds(j.scene, props);
    all.add(b.lo);
    all.add(b.hi);
    any = true;
  }
  if (!any) return;
  for (PanelJob& j : jobs) {
    if (!self_framed(j)) continue;
    const double aspect = double(j.scene.render.width) / j.scene.render.height;
    j.scene.camera = render::fixed_camera_for(j.scene.camera, all, aspect);
  }
}

std::vector<PanelJob> compare_jobs(const std::vector<scene::SceneDesc>& scenes,
                                   const StillArgs& a) {
  const scene::SceneDesc& first = scenes[0];
  const auto sides = compare_sides(scenes);
  check_fits(int(sides.size()), first.render.width, first.render.height, 2, a.columns);
  const int shown =
      a.frame ? frame_or_throw(first, *a.frame, "--frame") : (first.clip.frame_count + 1) / 2;
  const double time = first.clip.time_of_frame(shown);
  const bool strobe = a.panel == PanelKind::Strobe;
  std::vector<PanelJob> jobs;
  for (const auto& [sc, name] : sides) {
    const motion::FlightDesc& d = sc.birds[0];
    std::string line2 = d.species.name + ", " + std::string(motion::model_name(d.model)) + " model";
    if (sc.birds.size() > 1) line2 += format(", %.0f birds", double(sc.birds.size()));
    jobs.push_back({sc,
                    frame_at(sc, time),
                    strobe ? a.count : 0,
                    {name, strobe ? line2 : line2 + format(",  t = %.2f s", time)}});
  }
  if (a.framing == Framing::Shared) share_framing(jobs);
  return jobs;
}

std::string default_title(const StillArgs& a, const scene::SceneDesc& first, size_t scenes) {
  switch (a.layout) {
    case Layout::Strobe:
      return a.count == 1 ? first.name : first.name + format(" — strobe, %.0f exposures", a.count);
    case Layout::Sheet:
      return first.name + format(" — %.0f frames", a.count);
    case Layout::Compare:
      return "compare: " + first.name + (scenes > 1 ? " and others" : "");
  }
  return "";
}

StillPlan plan_still(StillArgs& a) {
  check_args(a);
  std::vector<scene::SceneDesc> scenes;
  for (const std::string& path : a.scenes) {
    scenes.push_back(load_scene_or_throw(path));
    a.quality.apply(scenes.back());
    scene::PassSet& passes = scenes.back().render.passes;
    passes = passes_for_format(passes, image::output_format(a.out).value_or("png"));
    scene::SceneDesc checked = scenes.back();
    (void)load_user_birds(checked);  // a bad mesh file fails now, not after other panels
    (void)load_user_props(checked);
  }
  // Grid panels are half the scene's resolution unless --resolution says.
  if (a.layout != Layout::Strobe && !a.quality.resolution) {
    const int w = std::max(16, scenes[0].render.width / 2);
    const int h = std::max(16, scenes[0].render.height / 2);
    for (scene::SceneDesc& sc : scenes) sc.render.width = w, sc.render.height = h;
  }
  const scene::SceneDesc& first = scenes[0];
  (void)image::font_path();  // a missing font fails now, not after the render

  StillPlan plan;
  plan.layout = a.layout;
  plan.columns = a.columns;
  plan.title = a.title.value_or(default_title(a, first, scenes.size()));
  switch (a.layout) {
    case Layout::Strobe:
      plan.jobs = {strobe_job(first, a.count)};
      break;
    case Layout::Sheet:
      plan.jobs = sheet_jobs(first, a.count, a.columns);
      break;
    case Layout::Compare:
      plan.jobs = compare_jobs(scenes, a);
      break;
  }
  check_output_folder(a.out);
  plan.display = a.colour.resolve(first);
  plan.meta.view = display_key(image::output_format(a.out).value_or("png"), plan.display).view;
  plan.meta.scene = first.path;
  plan.meta.spp = first.render.spp;
  plan.meta.seed = first.render.seed;
  return plan;
}

image::FrameImage render_job(const PanelJob& job, EmbreeBuild& build) {
  scene::SceneDesc sc = job.scene;
  UserModels user_models = load_user_birds(sc);  // a user's bird brings its own rig
  render::Renderer r(sc,
                     job.strobe_count > 0
                         ? render::RenderVariant{strobe_times(sc, job.strobe_count)}
                         : render::RenderVariant{},
                     std::move(user_models), load_user_props(sc));
  build = {r.embree_version(), r.isa()};
  render::FrameTiming timing;
  return r.render_frame(job.frame, timing);
}

image::FrameImage render_still(const StillPlan& plan, EmbreeBuild& build) {
  if (plan.layout == Layout::Strobe) {
    image::FrameImage still = render_job(plan.jobs[0], build);
    image::draw_title(still, plan.title);
    return still;
  }
  std::vector<image::Panel> panels;
  for (const PanelJob& job : plan.jobs) panels.push_back({render_job(job, build), job.labels});
  return image::compose_grid(panels, plan.columns, plan.title);
}

int run_still(StillArgs& a) {
  StillPlan plan = plan_still(a);
  EmbreeBuild build;
  const image::FrameImage still = render_still(plan, build);
  plan.meta.embree_version = build.version;
  plan.meta.embree_isa = build.isa;
  try {
    image::WriteOptions options;
    options.display = &plan.display;
    image::write_frame(a.out, still, plan.meta, options);
  } catch (const image::WriteError& e) {
    throw RunError(e.what());
  }
  return kOk;
}

// An option that takes one of the `choices` by name and stores its enum: the
// name is checked and mapped once, as CLI11 parses it.
template <typename E>
void add_choice(CLI::App& cmd, const std::string& flag, E& target,
                const std::vector<std::pair<std::string, E>>& choices, const std::string& help) {
  std::vector<std::string> names;
  for (const auto& choice : choices) names.push_back(choice.first);
  cmd.add_option_function<std::string>(
         flag,
         [&target, choices](const std::string& name) {
           for (const auto& [n, value] : choices)
             if (n == name) target = value;
         },
         help)
      ->check(CLI::IsMember(names));
}

}  // namespace

std::function<int()> add_still_command(CLI::App& app) {
  auto args = std::make_shared<StillArgs>();
  CLI::App* cmd = app.add_subcommand(
      "still", "one image: a strobe of the flight, a contact sheet, or a comparison");
  cmd->add_option("scene", args->scenes, "scene file(s); compare takes two or more")->required();
  cmd->add_option("-o,--out", args->out, "the still: .png, .exr (with the ID channel), .tif, .jpg")
      ->required();
  add_choice(*cmd, "--layout", args->layout,
             {{"strobe", Layout::Strobe}, {"sheet", Layout::Sheet}, {"compare", Layout::Compare}},
             "strobe | sheet | compare");
  cmd->add_option("--count", args->count,
                  "exposures of a strobe, or frames of a sheet (default 8)");
  cmd->add_option("--frame", args->frame, "compare: the frame shown (default the middle)");
  add_choice(*cmd, "--panel", args->panel,
             {{"frame", PanelKind::Frame}, {"strobe", PanelKind::Strobe}},
             "compare: each panel a single frame or a strobe");
  add_choice(*cmd, "--framing", args->framing,
             {{"shared", Framing::Shared}, {"each", Framing::Each}},
             "compare: one auto framing for every panel (shared, the default) or each its own");
  cmd->add_option("--columns", args->columns, "panels per row (default: as square as fits)");
  cmd->add_option("--title", args->title, "title written on the still (\"\" for none)");
  args->quality.add_to(*cmd);
  args->colour.add_to(*cmd);
  return [args, cmd]() -> int { return cmd->parsed() ? run_still(*args) : -1; };
}

}  // namespace wingbeat::app
