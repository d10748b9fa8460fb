// The pieces parse_scene() is made of, one per table of the file. Internal to
// the scene module.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "motion/flight.h"
#include "scene/scene_desc.h"
#include "scene/toml_reader.h"

namespace wingbeat::scene::detail {

// Limits that keep a hostile file from asking for unbounded work or memory.
inline constexpr std::size_t kMaxRoutePoints = 10'000;
inline constexpr double kMaxCoordinate = 1e6;  // metres from the origin, per axis
inline constexpr std::size_t kMaxBirds = 100'000;
inline constexpr std::int64_t kMaxFrames = 1'000'000;
inline constexpr double kPaperSeconds = 5.0;  // a paper bird's share when the clip is derived

// A route as written: validated points, not yet a motion::Route.
struct RouteInput {
  motion::RouteKind kind = motion::RouteKind::Bezier;
  std::vector<glm::dvec3> points;
  SourcePos pos;
  std::string path;  // "bird[0].route"
};

// Reads exactly one of `route` / `waypoints` from a bird or flock table.
RouteInput read_route(const TableReader& table);
// The route's arc length; a route the motion module rejects becomes a SceneError.
double route_length(const std::string& file, const RouteInput& route);

// How long a bird needs to fly its route: what a derived clip duration is made of.
struct BirdTiming {
  double seconds = 0;
  SourcePos pos;
  std::string path;
  // Flies its route once at a speed (natural, keyframe): its seconds are the
  // route's. Paper birds and birds in place fit any clip length.
  bool flies_route = false;
};

const motion::Species& read_species(const TableReader& table, std::string_view key);
// `takeoff` and `landing` ([[bird]], [flock]): true or false, and only for
// the natural model (docs/motion-beyond.md).
void read_ends(const TableReader& table, motion::Model model, bool& takeoff, bool& landing);
const motion::Species& lookup_species(const std::string& file, SourcePos pos,
                                      const std::string& path, std::string_view name);
motion::Model read_model(const TableReader& table);
// `flight_style`: auto (absent), flap, flap-glide, bound or soar; a style other than flap
// on a model other than natural is an error (src/scene/parse_flight_style.cpp).
motion::FlightStyle read_flight_style(const TableReader& table, motion::Model model);
// `mesh = "file.glb"`, resolved against the scene file's folder; an empty
// path when the key is absent.
UserMesh read_mesh(const TableReader& table);
std::string read_name(const TableReader& table, std::string_view key, std::size_t max_bytes);

void parse_birds(const std::string& file, const toml::node& node, SceneDesc& scene,
                 std::vector<BirdTiming>& timing);
// [[prop]] tables (static glTF scenery); the files are read later, by the app.
void parse_props(const std::string& file, const toml::node& node, SceneDesc& scene);
struct ClipInput;
// `clip` says how long a flock's simulated routes must reach; `progress` is
// told each step of the simulation.
void parse_flock(const std::string& file, const toml::node& node, SceneDesc& scene,
                 std::vector<BirdTiming>& timing, const ClipInput& clip,
                 const std::function<void(int, int)>& progress);

// [clip] is read in two steps: its own keys first, the frame count once the
// birds are known (a clip without duration or frames lasts as long as they fly).
struct ClipInput {
  double fps = 24;
  std::optional<double> duration;
  std::optional<std::int64_t> frames;
  std::optional<std::string> name;
  SourcePos pos;  // frames / duration, else the table
};
ClipInput read_clip(const std::string& file, const toml::node* node);
void finish_clip(const std::string& file, const ClipInput& input,
                 const std::vector<BirdTiming>& timing, SceneDesc& scene);

// The camera needs the birds (follow index, orbit centre), so it comes after them.
void parse_camera(const std::string& file, const toml::node* node, SceneDesc& scene);
void parse_sun(const std::string& file, const toml::node* node, SunDesc& sun);
void parse_sky(const std::string& file, const toml::node* node, SkyDesc& sky);
void parse_ground(const std::string& file, const toml::node* node, GroundDesc& ground);
void parse_render(const std::string& file, const toml::node* node, RenderDesc& render);
// Needs the clip's name for the default pattern.
void parse_output(const std::string& file, const toml::node* node, const std::string& clip_name,
                  OutputDesc& output);

// Checks that `node` is a table and returns it; names `path` otherwise.
const toml::table& expect_table(const std::string& file, const toml::node& node,
                                const std::string& path);

}  // namespace wingbeat::scene::detail
