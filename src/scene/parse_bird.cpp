// [[bird]] tables: one motion::FlightDesc each.
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <unordered_map>

#include "motion/species.h"
#include "motion/takeoff_landing.h"
#include "scene/parse_parts.h"
#include "util/angles.h"

namespace wingbeat::scene::detail {
namespace {

constexpr std::array<std::string_view, 19> kBirdKeys = {
    "name",         "species", "model",        "route",        "waypoints", "speed",   "phase",
    "frequency",    "mass",    "span",         "aspect_ratio", "position",  "heading", "mode",
    "freeze_phase", "mesh",    "flight_style", "takeoff",      "landing"};

// Flapping in place (turntables, line-ups): `position` instead of a route,
// facing `heading`, in one `mode`, optionally frozen at `freeze_phase`.
void read_in_place(const TableReader& t, motion::FlightDesc& bird) {
  for (const std::string_view key : {"route", "waypoints", "speed"})
    t.reject(key, "not used by a bird flapping in place at 'position'");
  bird.in_place = true;
  bird.position = *t.vec3("position", Range::closed(-1e6, 1e6));
  bird.heading_rad = t.angle_deg("heading").value_or(0);  // angle_deg() gives radians
  if (const auto freeze = t.angle_deg("freeze_phase"))
    bird.frozen_phase_rad = util::wrap_turn(*freeze);
}

constexpr std::array<std::string_view, 3> kCustomKeys = {"mass", "span", "aspect_ratio"};

std::vector<std::string_view> species_names() {
  std::vector<std::string_view> names;
  for (const auto& s : motion::species_presets()) names.push_back(s.name);
  return names;
}

// A custom bird (spec §11): all three of mass, span and aspect ratio, on the
// shape of the named preset; its wing-beat frequency follows from Pennycuick.
motion::Species read_custom(const TableReader& t, const motion::Species& base) {
  std::string missing, first_present;
  for (const auto key : kCustomKeys) {
    if (t.has(key)) {
      if (first_present.empty()) first_present = key;
    } else {
      missing += missing.empty() ? "" : ", ";
      missing += key;
    }
  }
  if (first_present.empty()) return base;
  if (!missing.empty()) {
    t.fail(first_present,
           "a custom bird needs all of mass, span and aspect_ratio; missing " + missing);
  }
  const double mass = *t.number("mass", Range::closed(0.001, 1000));
  const double span = *t.number("span", Range::closed(0.01, 100));
  const double aspect = *t.number("aspect_ratio", Range::closed(1, 100));
  motion::Species custom = motion::custom_species(base, mass, span, aspect);
  if (!(custom.wingbeat_hz > 0) || !std::isfinite(custom.wingbeat_hz)) {
    t.fail(first_present, "gives a wing-beat frequency of " + format_number(custom.wingbeat_hz) +
                              " Hz; set 'frequency'");
  }
  return custom;
}

// `takeoff`, `landing` on a [[bird]] (docs/motion-beyond.md): the natural
// model on a route only; the derived clip includes the time they add.
void read_takeoff_landing(const TableReader& t, motion::FlightDesc& bird, BirdTiming& time) {
  read_ends(t, bird.model, bird.takeoff, bird.landing);
  for (const std::string_view key : {"takeoff", "landing"}) {
    if (!t.has(key)) continue;
    if (bird.in_place) t.fail(key, "needs a route; a bird flapping in place at 'position' stays");
    if (bird.forced_mode) t.fail(key, "not with a forced 'mode' (one motion for the whole clip)");
  }
  if (!time.flies_route || !(bird.takeoff || bird.landing)) return;
  const double speed = bird.speed_mps > 0 ? bird.speed_mps : bird.species.cruise_mps;
  time.seconds = motion::ends_flight_seconds(
      motion::plan_ends(bird.takeoff, bird.landing, time.seconds * speed, speed));
}

}  // namespace

void read_ends(const TableReader& t, motion::Model model, bool& takeoff, bool& landing) {
  for (const std::string_view key : {"takeoff", "landing"}) {
    if (t.has(key) && model != motion::Model::Natural) {
      t.fail(key, "is flown by model \"natural\" only; model \"" +
                      std::string(motion::model_name(model)) + "\" has no take-off or landing");
    }
  }
  takeoff = t.boolean("takeoff").value_or(false);
  landing = t.boolean("landing").value_or(false);
}

const motion::Species& lookup_species(const std::string& file, SourcePos pos,
                                      const std::string& path, std::string_view name) {
  if (const auto* s = motion::find_species(name)) return *s;
  const auto names = species_names();
  throw scene_error(file, pos, path, unknown_name_message("species", name, names));
}

const motion::Species& read_species(const TableReader& t, std::string_view key) {
  const std::string name = t.string(key).value_or("gull");
  return lookup_species(t.file(), t.pos(key), t.key_path(key), name);
}

UserMesh read_mesh(const TableReader& t) {
  UserMesh mesh;
  const auto written = t.string("mesh");
  if (!written) return mesh;
  if (written->empty()) t.fail("mesh", "must not be empty");
  for (const char c : *written)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      t.fail("mesh", "must not contain control characters, found \"" + printable(*written) + "\"");
  mesh.as_written = *written;
  const std::filesystem::path file(*written);
  mesh.path = file.is_absolute() ? file.string()
                                 : (std::filesystem::path(t.file()).parent_path() / file).string();
  mesh.key = t.key_path("mesh");
  mesh.pos = t.pos("mesh");
  mesh.span_given = t.has("span");
  return mesh;
}

motion::Model read_model(const TableReader& t) {
  const auto name = t.string("model");
  if (!name) return motion::Model::Natural;
  if (const auto model = motion::parse_model(*name)) return *model;
  constexpr std::array<std::string_view, 3> kModels = {"paper", "natural", "keyframe"};
  t.fail("model", unknown_name_message("model", *name, kModels));
}

std::string read_name(const TableReader& t, std::string_view key, std::size_t max_bytes) {
  const auto name = t.string(key);
  if (!name) return "";
  if (name->empty()) t.fail(key, "must not be empty");
  if (name->size() > max_bytes) {
    t.fail(key,
           "at most " + std::to_string(max_bytes) + " bytes, got " + std::to_string(name->size()));
  }
  for (const char c : *name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      t.fail(key, "must not contain control characters, found \"" + printable(*name) + "\"");
    }
  }
  return *name;
}

void parse_birds(const std::string& file, const toml::node& node, SceneDesc& scene,
                 std::vector<BirdTiming>& timing) {
  const auto* birds = node.as_array();
  if (!birds) {
    throw scene_error(file, pos_of(node), "bird",
                      "expected an array of tables [[bird]], found " + describe(node));
  }
  if (birds->size() > kMaxBirds) {
    throw scene_error(
        file, pos_of(node), "bird",
        "at most " + std::to_string(kMaxBirds) + " birds, got " + std::to_string(birds->size()));
  }
  std::unordered_map<std::string, std::size_t> name_index;
  for (std::size_t i = 0; i < birds->size(); ++i) {
    const std::string path = index_path("bird", i);
    const toml::table& table = expect_table(file, *birds->get(i), path);
    const TableReader t(file, table, path, kBirdKeys);

    motion::FlightDesc bird;
    bird.species = read_custom(t, read_species(t, "species"));
    bird.model = read_model(t);
    bird.flight_style = read_flight_style(t, bird.model);
    bird.style_seed = i;  // with the phase and route: each bird its own bouts
    if (const auto mode = t.string("mode")) {
      const auto m = motion::parse_mode(*mode);
      constexpr std::array<std::string_view, 3> kModes = {"level", "ascent", "descent"};
      if (!m || *m == motion::Mode::Keyframe)
        t.fail("mode", unknown_name_message("mode", *mode, kModes));
      if (bird.model == motion::Model::Keyframe)
        t.fail("mode", "the keyframe model has no modes to choose");
      bird.forced_mode = *m;
    }
    if (!t.has("position")) {
      for (const std::string_view key : {"heading", "freeze_phase"})
        t.reject(key, "only for a bird flapping in place: give 'position' instead of a route");
    }
    const bool in_place = t.has("position");
    RouteInput route;
    if (in_place) {
      read_in_place(t, bird);
    } else {
      route = read_route(t);
      bird.route_kind = route.kind;
      bird.route_points = route.points;
    }

    // The paper's timing is uniform in t over the clip (spec §4): a speed
    // would be silently ignored, so say so instead.
    if (bird.model == motion::Model::Paper) {
      t.reject("speed", "not used by model \"paper\" (its timing is uniform over the clip)");
    }
    bird.speed_mps = t.number("speed", Range::above_to(0, 1000)).value_or(0);
    const double phase = t.angle_deg("phase").value_or(0);
    bird.phase_offset_rad = util::wrap_turn(phase);
    bird.frequency_hz = t.number("frequency", Range::above_to(0, 1000));

    BirdTiming time{kPaperSeconds, in_place ? t.pos("position") : route.pos,
                    in_place ? t.key_path("position") : route.path};
    if (!in_place && bird.model != motion::Model::Paper) {
      const double length = route_length(file, route);
      const double speed = bird.speed_mps > 0 ? bird.speed_mps : bird.species.cruise_mps;
      time.seconds = length / speed;
      time.flies_route = true;
    }
    read_takeoff_landing(t, bird, time);

    std::string name = read_name(t, "name", 64);
    if (name.empty()) name = "bird" + std::to_string(i);
    const auto [it, inserted] = name_index.emplace(name, i);
    if (!inserted) {
      t.fail("name", "\"" + printable(name) + "\" is already the name of " +
                         index_path("bird", it->second));
    }

    scene.birds.push_back(std::move(bird));
    scene.bird_names.push_back(std::move(name));
    scene.bird_pos.push_back(t.pos());
    scene.bird_meshes.resize(scene.birds.size() - 1);
    scene.bird_meshes.push_back(read_mesh(t));
    timing.push_back(time);
  }
}

}  // namespace wingbeat::scene::detail
