#include "app/export_command.h"

#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <sstream>

#include "app/cli_error.h"
#include "app/preflight.h"
#include "app/scene_options.h"
#include "app/subcommand.h"
#include "app/user_birds.h"
#include "app/user_props.h"
#include "frames/atomic_file.h"
#include "frames/write_error.h"
#include "geometry/bird_mesh.h"
#include "gltf/export_scene.h"
#include "gltf/posed_vertices.h"
#include "gltf/web_page.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "scene/prop_transform.h"

namespace wingbeat::app {
namespace {

// Above this many samples per frame the file grows without any importer
// showing more: even a 14 Hz sparrow at 24 fps is drawn smoothly by 8.
constexpr int kMaxSamplesPerFrame = 64;

struct ExportArgs {
  std::string scene;
  std::string out;
  std::string html;      // the self-contained three.js page
  std::string vertices;  // the birds' vertices as the renderer poses them (CSV)
  std::vector<std::string> birds;
  std::optional<std::string> frames;
  int samples_per_frame = 1;
  bool no_route = false;
  bool no_camera = false;
  bool skinned = false;
  int birds_per_animation = static_cast<int>(gltf::ExportDesc::kBirdsPerAnimation);
};

std::optional<gltf::Container> container_for(const std::string& path) {
  const auto ends = [&](std::string_view ext) {
    if (path.size() <= ext.size()) return false;
    std::string tail = path.substr(path.size() - ext.size());
    for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return tail == ext;
  };
  if (ends(".glb")) return gltf::Container::Glb;
  if (ends(".gltf")) return gltf::Container::Gltf;
  return std::nullopt;
}

std::vector<size_t> chosen_birds(const scene::SceneDesc& sc,
                                 const std::vector<std::string>& names) {
  std::vector<size_t> chosen;
  if (names.empty()) {
    for (size_t b = 0; b < sc.birds.size(); ++b) chosen.push_back(b);
    return chosen;
  }
  for (const std::string& which : names) {
    size_t found = sc.birds.size();
    for (size_t b = 0; b < sc.bird_names.size(); ++b)
      if (sc.bird_names[b] == which || std::to_string(b) == which) found = b;
    if (found == sc.birds.size())
      throw UsageError("--bird: no bird named or numbered '" + which + "' in " + sc.path);
    if (std::find(chosen.begin(), chosen.end(), found) == chosen.end()) chosen.push_back(found);
  }
  return chosen;
}

bool is_html(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  if (dot == std::string::npos || dot + 1 == path.size()) return false;
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "html" || ext == "htm";
}

void write_text(const std::string& path, const std::string& text) {
  image::write_file_atomically(
      path, std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
}

// Each [[prop]] as a node at its scene placement; one mesh per file.
void add_props(const scene::SceneDesc& sc, const UserProps& models, gltf::ExportDesc& desc) {
  for (size_t i = 0; i < sc.props.size(); ++i) {
    const scene::PropDesc& p = sc.props[i];
    desc.props.push_back(
        {p.name, models[i].get(), p.mesh.path, p.position, scene::prop_rotation(p), p.scale});
  }
}

// The flags alone, before the scene is read: the container -o asks for.
gltf::Container check_args(const ExportArgs& args) {
  if (args.out.empty() && args.html.empty() && args.vertices.empty())
    throw UsageError("export: give -o FILE.glb|FILE.gltf, --html FILE.html or --vertices FILE.csv");
  const std::optional<gltf::Container> container =
      args.out.empty() ? std::optional(gltf::Container::Glb) : container_for(args.out);
  if (!container) throw UsageError("-o: expected a .glb or .gltf file, got '" + args.out + "'");
  if (!args.html.empty() && !is_html(args.html))
    throw UsageError("--html: expected a .html file, got '" + args.html + "'");
  if (args.samples_per_frame < 1 || args.samples_per_frame > kMaxSamplesPerFrame)
    throw UsageError("--samples-per-frame: expected 1.." + std::to_string(kMaxSamplesPerFrame) +
                     ", got " + std::to_string(args.samples_per_frame));
  if (args.birds_per_animation < 0)
    throw UsageError("--birds-per-animation: expected 0 (all in one) or more, got " +
                     std::to_string(args.birds_per_animation));
  return *container;
}

// The chosen birds, each with its model: an imported bird its file's
// meshes, the others one model per distinct species shape (kept in
// `models`), as the renderer shares prototypes.
void add_birds(const scene::SceneDesc& sc, const std::vector<size_t>& chosen,
               const std::vector<motion::Flight>& flights, const UserModels& user_models,
               std::map<std::string, std::unique_ptr<geometry::BirdModel>>& models,
               gltf::ExportDesc& desc) {
  for (size_t b : chosen) {
    if (user_models[b]) {
      desc.birds.push_back(
          {sc.bird_names[b], &flights[b], user_models[b].get(),
           "user/" + sc.bird_meshes[b].path + "/" + std::to_string(sc.birds[b].species.span_m)});
      continue;
    }
    const motion::Species& sp = sc.birds[b].species;
    const std::string key = sp.name + "/" + std::to_string(sp.span_m);
    auto& model = models[key];
    if (!model) model = std::make_unique<geometry::BirdModel>(geometry::build_bird(sp));
    desc.birds.push_back({sc.bird_names[b], &flights[b], model.get(), key});
  }
}

// The scene's camera at every sample time, as the renderer places it.
gltf::CameraTrack camera_track(const scene::SceneDesc& sc,
                               const std::vector<motion::Flight>& flights,
                               const std::vector<double>& times) {
  const double aspect = double(sc.render.width) / sc.render.height;
  const render::Bounds bounds = render::flight_bounds(flights);
  gltf::CameraTrack track;
  track.yfov_rad = sc.camera.fov_rad;
  track.aspect = aspect;
  for (double t : times) {
    const render::Camera c = render::camera_at(sc.camera, t, flights, bounds, aspect);
    track.keys.push_back({c.position, gltf::camera_rotation(c.forward, c.up)});
  }
  return track;
}

// tinygltf writes into the temporary itself: the file's bytes are never all
// in memory (267 MB for the murmuration at two frames) beside its JSON.
void write_model(const std::string& path, const gltf::GltfModel& model, gltf::Container container) {
  image::write_atomically(path, [&](const std::string& temp, int) {
    std::ofstream file(temp, std::ios::binary | std::ios::trunc);
    model.write(container, file);
    file.close();
    if (file.fail()) throw image::WriteError("cannot write " + path + ": writing " + temp);
  });
}

// The model is built before anything is written, so a failure writes
// nothing; `release` then frees the flights, which the model no longer
// needs, before tinygltf builds its JSON tree beside the model.
void write_outputs(const ExportArgs& args, const gltf::WebPageDesc& page,
                   const gltf::ExportDesc& desc, gltf::Container container,
                   const std::function<void()>& release) {
  std::optional<gltf::GltfModel> model;
  if (!args.out.empty() || !args.html.empty()) model.emplace(desc);
  try {
    if (!args.vertices.empty()) write_text(args.vertices, gltf::posed_vertices_csv(desc));
    release();
    if (!args.out.empty()) write_model(args.out, *model, container);
    if (!args.html.empty()) {
      std::ostringstream glb;
      model->write(gltf::Container::Glb, glb);
      const std::string bytes = glb.str();
      write_text(args.html, gltf::web_page({bytes.begin(), bytes.end()}, page));
    }
  } catch (const image::WriteError& e) {
    throw RunError(e.what());
  }
}

int run_export(const ExportArgs& args) {
  const gltf::Container container = check_args(args);
  scene::SceneDesc sc = load_scene_or_throw(args.scene);
  const UserModels user_models = load_user_birds(sc);
  const UserProps props = load_user_props(sc);
  const std::vector<int> frames = frames_or_throw(sc, args.frames);
  const std::vector<size_t> chosen = chosen_birds(sc, args.birds);
  // Every output's folder before any work, so a bad one writes nothing.
  for (const std::string* path : {&args.out, &args.html, &args.vertices})
    if (!path->empty()) check_output_folder(*path);

  // Each bird's plan on its own, in parallel (as the renderer plans them).
  std::vector<motion::Flight> flights = render::plan_flights(sc);
  gltf::ExportDesc desc;
  desc.clip_name = sc.name;
  desc.times = gltf::sample_times(sc.clip, frames, args.samples_per_frame);
  desc.routes = !args.no_route;
  desc.skinned = args.skinned;
  desc.birds_per_animation = static_cast<std::size_t>(args.birds_per_animation);
  desc.route_color = glm::vec3(sc.render.route_color);
  desc.sun = sc.sun;
  std::map<std::string, std::unique_ptr<geometry::BirdModel>> models;
  add_birds(sc, chosen, flights, user_models, models, desc);
  add_props(sc, props, desc);
  if (!args.no_camera) desc.camera = camera_track(sc, flights, desc.times);
  gltf::WebPageDesc page;
  page.title = sc.name + " — wingbeat";
  page.start_s = desc.times.front();
  page.end_s = desc.times.back();
  page.background = sc.sky.horizon;
  write_outputs(args, page, desc, container, [&] {
    // desc's birds point into these: desc is not read after this.
    std::vector<motion::Flight>().swap(flights);
    std::vector<motion::FlightDesc>().swap(sc.birds);
  });
  return kOk;
}

}  // namespace

std::function<int()> add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd =
      add_scene_command(app, "export", "write the flight as glTF 2.0 (.glb or .gltf)", args->scene);
  cmd->add_option("-o,--out", args->out, "the glTF file: .glb (binary) or .gltf (JSON)");
  cmd->add_option("--html", args->html, "a self-contained page playing the flight (three.js)");
  cmd->add_option("--vertices", args->vertices,
                  "every exported bird's vertices in the world at each key, as wingbeat's "
                  "renderer poses them (CSV)");
  cmd->add_option("--bird", args->birds,
                  "a bird to export, by name or index (repeatable; default all)");
  add_frames_option(*cmd, args->frames, "frames to sample");
  cmd->add_option("--samples-per-frame", args->samples_per_frame,
                  "animation keys per frame interval (fast wing beats need more)");
  cmd->add_flag("--no-route", args->no_route, "leave the routes out");
  cmd->add_flag("--no-camera", args->no_camera, "leave the camera out");
  cmd->add_option("--birds-per-animation", args->birds_per_animation,
                  "birds whose channels share one animation (default 1000; 0: every bird in "
                  "one animation, which the glTF validator checks in time quadratic in its "
                  "channels)");
  cmd->add_flag("--skinned", args->skinned,
                "one skinned mesh per bird, the rig's parts its joints (weights 1.0 per part)");
  return run_if_given(cmd, args, run_export);
}

}  // namespace wingbeat::app
