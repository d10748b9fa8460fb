#include "app/still_command.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "app/cli_error.h"
#include "app/preflight.h"
#include "app/scene_options.h"
#include "app/user_birds.h"
#include "image/frame_pattern.h"
#include "image/frame_writer.h"
#include "image/panel_grid.h"
#include "image/text.h"
#include "image/write_error.h"
#include "motion/flight.h"
#include "render/renderer.h"

namespace wingbeat::app {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr int kMaxSide = 16384;

struct StillArgs {
  std::vector<std::string> scenes;
  std::string out;
  std::string layout = "strobe";
  std::string panel = "frame";
  int count = 8;
  std::optional<int> frame;
  int columns = 0;
  std::string title;
  QualityFlags quality;
};

// K exposure times spread evenly over the clip, both ends included.
std::vector<double> strobe_times(const scene::SceneDesc& sc, int k) {
  std::vector<double> t;
  for (int i = 0; i < k; ++i)
    t.push_back(k == 1 ? sc.clip.duration() / 2 : sc.clip.duration() * i / (k - 1));
  return t;
}

// Which Embree made the still, for its metadata (references check it).
std::string g_embree_version, g_embree_isa;

image::FrameImage render_one(const scene::SceneDesc& scene, int frame, bool strobe, int k) {
  scene::SceneDesc sc = scene;
  UserModels user_models = load_user_birds(sc);
  render::Renderer r(sc, strobe ? render::RenderVariant{strobe_times(sc, k)} : render::RenderVariant{},
                     std::move(user_models));
  g_embree_version = r.embree_version();
  g_embree_isa = r.isa();
  render::FrameTiming timing;
  return r.render_frame(frame, timing);
}

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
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

int run_still(StillArgs& a) {
  if (a.count < 1) throw UsageError("--count: expected 1 or more, got " + std::to_string(a.count));
  if (a.count > 1024) throw UsageError("--count: expected at most 1024, got " + std::to_string(a.count));
  const auto format_of = image::output_format(a.out);
  if (!format_of) throw UsageError("-o: unknown image format '" + a.out + "' (use .png, .exr, .tif or .jpg)");
  if (a.layout != "compare" && a.scenes.size() > 1)
    throw UsageError("--layout " + a.layout + " takes one scene, got " + std::to_string(a.scenes.size()));
  std::vector<scene::SceneDesc> scenes;
  for (const std::string& path : a.scenes) {
    scenes.push_back(load_scene_or_throw(path));
    a.quality.apply(scenes.back());
  }
  scene::SceneDesc& first = scenes[0];
  const bool explicit_size = a.quality.resolution.has_value();
  (void)image::font_path();  // a missing font fails now, not after the render

  image::FrameImage still;
  if (a.layout == "strobe") {
    check_memory(first.render.width, first.render.height, int(first.birds.size()) * a.count);
    check_output_folder(a.out);
    still = render_one(first, 1, true, a.count);
    const std::string strobe_title = a.count == 1 ? first.name : first.name + format(" — strobe, %.0f exposures", a.count);
    image::draw_title(still, a.title.empty() ? strobe_title : a.title);
  } else {
    // Panels are half the scene's resolution unless --resolution says.
    for (scene::SceneDesc& sc : scenes)
      if (!explicit_size) sc.render.width = std::max(16, first.render.width / 2),
                          sc.render.height = std::max(16, first.render.height / 2);
    std::vector<image::Panel> panels;
    if (a.layout == "sheet") {
      check_fits(a.count, first.render.width, first.render.height, 2, a.columns);
      check_output_folder(a.out);
      const int n = first.clip.frame_count;
      for (int i = 0; i < a.count; ++i) {
        const int frame = a.count == 1 ? 1 : 1 + static_cast<int>(std::lround(double(i) * (n - 1) / (a.count - 1)));
        panels.push_back({render_one(first, frame, false, 0),
                          {"frame " + std::to_string(frame) + format("   %.2f s", first.clip.time_of_frame(frame)),
                           motion_label(first, frame)}});
      }
    } else {  // compare
      std::vector<std::pair<scene::SceneDesc, std::string>> sides;
      if (scenes.size() > 1) {
        for (scene::SceneDesc& sc : scenes) {
          sc.camera = first.camera;  // the same camera for every panel
          sides.emplace_back(sc, sc.name);
        }
      } else {
        if (first.birds.size() < 2)
          throw UsageError("--layout compare needs two or more scenes, or a scene with two or more birds; " +
                           first.path + " has one bird");
        for (size_t b = 0; b < first.birds.size(); ++b) {
          scene::SceneDesc one = first;
          one.birds = {first.birds[b]};
          one.bird_names = {first.bird_names[b]};
          one.camera.follow_bird = 0;
          sides.emplace_back(one, first.bird_names[b]);
        }
      }
      check_fits(int(sides.size()), first.render.width, first.render.height, 2, a.columns);
      check_output_folder(a.out);
      const double time = first.clip.time_of_frame(a.frame.value_or((first.clip.frame_count + 1) / 2));
      const bool strobe = a.panel == "strobe";
      for (auto& [sc, name] : sides) {
        const motion::FlightDesc& d = sc.birds[0];
        std::string line2 = d.species.name + ", " + std::string(motion::model_name(d.model)) + " model";
        if (sc.birds.size() > 1) line2 += format(", %.0f birds", double(sc.birds.size()));
        panels.push_back({render_one(sc, frame_at(sc, time), strobe, a.count),
                          {name, strobe ? line2 : line2 + format(",  t = %.2f s", time)}});
      }
    }
    std::string title = a.title;
    if (title.empty())
      title = a.layout == "sheet" ? first.name + format(" — %.0f frames", a.count)
                                  : "compare: " + first.name + (scenes.size() > 1 ? " and others" : "");
    still = image::compose_grid(panels, a.columns, title);
  }
  image::FrameMetadata meta;
  meta.scene = first.path;
  meta.spp = first.render.spp;
  meta.seed = first.render.seed;
  meta.embree_version = g_embree_version;
  meta.embree_isa = g_embree_isa;
  try {
    image::write_frame(a.out, still, meta, {});
  } catch (const image::WriteError& e) {
    throw RunError(e.what());
  }
  return kOk;
}

}  // namespace

std::function<int()> add_still_command(CLI::App& app) {
  auto args = std::make_shared<StillArgs>();
  CLI::App* cmd = app.add_subcommand("still", "one image: a strobe of the flight, a contact sheet, or a comparison");
  cmd->add_option("scene", args->scenes, "scene file(s); compare takes two or more")->required();
  cmd->add_option("-o,--out", args->out, "the still: .png, .exr (with the ID channel), .tif, .jpg")->required();
  cmd->add_option("--layout", args->layout, "strobe | sheet | compare")
      ->check(CLI::IsMember({"strobe", "sheet", "compare"}));
  cmd->add_option("--count", args->count, "exposures of a strobe, or frames of a sheet (default 8)");
  cmd->add_option("--frame", args->frame, "compare: the frame shown (default the middle)");
  cmd->add_option("--panel", args->panel, "compare: each panel a single frame or a strobe")
      ->check(CLI::IsMember({"frame", "strobe"}));
  cmd->add_option("--columns", args->columns, "panels per row (default: as square as fits)");
  cmd->add_option("--title", args->title, "title written on the still");
  args->quality.add_to(*cmd);
  return [args, cmd]() -> int { return cmd->parsed() ? run_still(*args) : -1; };
}

}  // namespace wingbeat::app
