// [flock]: many birds from one description, varied deterministically.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iterator>
#include <numbers>
#include <optional>
#include <unordered_map>

#include "motion/species.h"
#include "motion/takeoff_landing.h"
#include "scene/flock_behaviour.h"
#include "scene/hash_random.h"
#include "scene/parse_parts.h"

namespace wingbeat::scene::detail {
namespace {

constexpr std::array<std::string_view, 21> kFlockKeys = {
    "name",         "count",     "species",    "model",       "route",        "waypoints",
    "spread",       "seed",      "speed",      "frequency",   "speed_jitter", "frequency_jitter",
    "phase",        "behaviour", "neighbours", "min_spacing", "formation",    "mesh",
    "flight_style", "takeoff",   "landing"};

// The routes reach this far past the clip's last frame: the shutter and the
// follow camera look a little beyond it.
constexpr double kFlockTail = 0.5;

enum class Behaviour { Offset, Flock };

// Total route points over all flock birds: each bird keeps its own copy.
constexpr std::int64_t kMaxFlockPoints = 4'000'000;

// Channels of unit_random(), one per varied quantity.
enum Channel : std::uint64_t { kSpecies, kOffsetX, kOffsetY, kOffsetZ, kPhase, kSpeed, kFrequency };

struct WeightedSpecies {
  const motion::Species* species;
  double weight;
};

std::vector<WeightedSpecies> read_species_mix(const TableReader& t) {
  const auto* node = t.find("species");
  if (!node || node->is_string()) return {{&read_species(t, "species"), 1.0}};
  const auto* table = node->as_table();
  if (!table) {
    t.fail("species", "expected a species name or a table of weights {gull = 0.7, ...}, found " +
                          describe(*node));
  }
  if (table->empty()) t.fail("species", "needs at least one species");
  std::vector<WeightedSpecies> mix;
  // toml::table iterates in key order, so the mix (and the expansion) does
  // not depend on how the file orders it.
  for (const auto& [key, value] : *table) {
    const std::string path = child_path(t.key_path("species"), key.str());
    const auto& species = lookup_species(t.file(), pos_of(key), path, key.str());
    mix.push_back({&species, read_number(t.file(), value, path, Range::above_to(0, 1e9))});
  }
  return mix;
}

const motion::Species& pick(const std::vector<WeightedSpecies>& mix, double u) {
  double total = 0;
  for (const auto& m : mix) total += m.weight;
  double x = u * total;
  for (const auto& m : mix) {
    if (x < m.weight) return *m.species;
    x -= m.weight;
  }
  return *mix.back().species;  // rounding at the top end
}

double jittered(double base, double jitter, double u) {
  return base * (1 + jitter * (2 * u - 1));
}

// The flock's common speed: the mix's weighted mean cruise.
double mean_cruise(const std::vector<WeightedSpecies>& mix) {
  double total = 0, sum = 0;
  for (const auto& m : mix) total += m.weight, sum += m.weight * m.species->cruise_mps;
  return sum / total;
}

// How long the clip lasts when [clip] says so; 0 when it is derived.
double given_seconds(const ClipInput& clip) {
  if (clip.frames) return static_cast<double>(*clip.frames - 1) / clip.fps;
  if (clip.duration) return std::max(1.0, std::round(*clip.duration * clip.fps) - 1) / clip.fps;
  return 0;
}

// A species flies a flock's speed only between these fractions of its cruise.
constexpr double kSlowest = 0.5, kFastest = 1.5;

// The [flock] keys, read and checked before any bird is made.
struct FlockKeys {
  std::int64_t count = 0;
  std::vector<WeightedSpecies> mix;
  motion::Model model = motion::Model::Natural;
  motion::FlightStyle flight_style{};
  bool takeoff = false, landing = false;  // each bird at its own route's ends
  Behaviour behaviour = Behaviour::Flock;
  FlockBehaviourInput flocking;
  RouteInput route;
  glm::dvec3 spread{2, 1, 2};
  std::uint64_t seed = 1;
  std::optional<double> speed, frequency;
  double speed_jitter = 0.1, frequency_jitter = 0.1;
  std::string prefix;
  UserMesh mesh;
};

std::int64_t read_count(const TableReader& t, const SceneDesc& scene) {
  const auto count_max = static_cast<std::int64_t>(kMaxBirds);
  if (!t.has("count")) t.fail_table("needs 'count', the number of birds");
  const std::int64_t count = *t.integer("count", 1, count_max);
  const std::size_t total = scene.birds.size() + static_cast<std::size_t>(count);
  if (total > kMaxBirds) {
    t.fail("count", "the scene would have " + std::to_string(total) + " birds, more than " +
                        std::to_string(kMaxBirds));
  }
  return count;
}

// behaviour, and with "flock" its own keys (neighbours, min_spacing, formation).
Behaviour read_behaviour(const TableReader& t, motion::Model model, FlockBehaviourInput& flocking) {
  static constexpr std::array<std::pair<std::string_view, Behaviour>, 2> kBehaviours = {
      {{"offset", Behaviour::Offset}, {"flock", Behaviour::Flock}}};
  // A paper bird's timing is uniform over the clip, not the flock's times:
  // its flocks stay offset copies unless asked otherwise (and then refused).
  const Behaviour behaviour =
      t.choice<Behaviour>("behaviour", kBehaviours)
          .value_or(model == motion::Model::Paper ? Behaviour::Offset : Behaviour::Flock);
  if (behaviour == Behaviour::Flock && model == motion::Model::Paper) {
    t.fail("behaviour",
           "model \"paper\" flies its route in uniform t over the clip and cannot keep a "
           "flock's times; use behaviour = \"offset\" or model = \"natural\"");
  }
  if (behaviour == Behaviour::Offset) {
    for (const auto key : {"neighbours", "min_spacing", "formation"})
      t.reject(key, "only for behaviour = \"flock\"");
  } else {
    flocking.neighbours = static_cast<int>(t.integer("neighbours", 1, 64).value_or(7));
    flocking.min_spacing = t.number("min_spacing", Range::above_to(0, 100)).value_or(1.0);
    static constexpr std::array<std::pair<std::string_view, Formation>, 2> kFormations = {
        {{"cloud", Formation::Cloud}, {"v", Formation::V}}};
    flocking.formation = t.choice<Formation>("formation", kFormations).value_or(Formation::Cloud);
    if (flocking.formation == Formation::V)
      t.reject("spread", "a V formation places its birds itself (docs/flocks.md)");
  }
  return behaviour;
}

FlockKeys read_flock_keys(const TableReader& t, const SceneDesc& scene) {
  FlockKeys k;
  k.count = read_count(t, scene);
  k.mix = read_species_mix(t);
  k.model = read_model(t);
  k.flight_style = read_flight_style(t, k.model);
  read_ends(t, k.model, k.takeoff, k.landing);
  k.behaviour = read_behaviour(t, k.model, k.flocking);
  k.route = read_route(t);
  if (k.count * static_cast<std::int64_t>(k.route.points.size()) > kMaxFlockPoints) {
    t.fail("count", std::to_string(k.count) + " birds of " + std::to_string(k.route.points.size()) +
                        " route points each are more than " + std::to_string(kMaxFlockPoints) +
                        " points in all");
  }
  k.spread = t.vec3("spread", Range::closed(0, 1e4)).value_or(glm::dvec3(2, 1, 2));
  k.seed = static_cast<std::uint64_t>(t.integer("seed", 0, 0xffffffffLL).value_or(1));
  if (k.model == motion::Model::Paper) {
    for (const auto key : {"speed", "speed_jitter"}) {
      t.reject(key, "not used by model \"paper\" (its timing is uniform over the clip)");
    }
  }
  k.speed = t.number("speed", Range::above_to(0, 1000));
  k.frequency = t.number("frequency", Range::above_to(0, 1000));
  // Below 1, so that no bird's speed or frequency reaches 0.
  k.speed_jitter = t.number("speed_jitter", Range{0, 1, false, true}).value_or(0.1);
  k.frequency_jitter = t.number("frequency_jitter", Range{0, 1, false, true}).value_or(0.1);
  t.reject("phase",
           "flock phases are random in [0, 360); give birds their own [[bird]] tables "
           "for chosen phases");
  k.prefix = read_name(t, "name", 48);
  if (k.prefix.empty()) k.prefix = "flock";
  k.mesh = read_mesh(t);
  return k;
}

// Flock bird `item`: its species, offset route, phase, speed and frequency,
// each from its own channel of the seeded hash.
motion::FlightDesc flock_bird(const TableReader& t, const FlockKeys& k, std::uint64_t item) {
  const auto u = [&](Channel c) { return unit_random(k.seed, item, c); };
  motion::FlightDesc bird;
  bird.species = pick(k.mix, u(kSpecies));
  bird.model = k.model;
  bird.flight_style = k.flight_style;
  bird.takeoff = k.takeoff;
  bird.landing = k.landing;
  bird.route_kind = k.route.kind;
  const glm::dvec3 offset{k.spread.x * (2 * u(kOffsetX) - 1), k.spread.y * (2 * u(kOffsetY) - 1),
                          k.spread.z * (2 * u(kOffsetZ) - 1)};
  bird.route_points = k.route.points;
  for (auto& p : bird.route_points) p += offset;
  bird.phase_offset_rad = u(kPhase) * 2 * std::numbers::pi;
  if (k.model != motion::Model::Paper) {
    // A flock flies together, at one speed for all species; offset copies
    // each fly their own species' cruise.
    const bool flock = k.behaviour == Behaviour::Flock;
    const double base = k.speed.value_or(flock ? mean_cruise(k.mix) : bird.species.cruise_mps);
    bird.speed_mps = jittered(base, k.speed_jitter, u(kSpeed));
    const double cruise = bird.species.cruise_mps;
    if (flock && (bird.speed_mps < kSlowest * cruise || bird.speed_mps > kFastest * cruise)) {
      t.fail(k.speed ? "speed" : "species",
             "a " + bird.species.name + " flies " + format_number(kSlowest * cruise) + " to " +
                 format_number(kFastest * cruise) + " m/s (0.5 to 1.5 times its cruise), not " +
                 "the flock's " + format_number(std::round(bird.speed_mps * 100) / 100) +
                 " m/s; set flock.speed or change the mix");
    }
  }
  if (k.frequency || k.frequency_jitter > 0) {
    bird.frequency_hz =
        jittered(k.frequency.value_or(bird.species.wingbeat_hz), k.frequency_jitter, u(kFrequency));
  }
  return bird;
}

// A flock bird's seconds on a route of `length` m at `speed`: with a
// take-off or landing, a third of each end's seconds more
// (takeoff_landing.h), and a landed bird's time on its perch.
double flight_seconds(const FlockKeys& k, double length, double speed) {
  if (!k.takeoff && !k.landing) return length / speed;
  return motion::ends_flight_seconds(motion::plan_ends(k.takeoff, k.landing, length, speed));
}

// How long the flock's routes are simulated for a clip of `seconds`. Each
// simulated route is as long as its bird flies in that time at its speed
// (flock::simulate), so a landing bird, which comes to rest on its route's
// last point, needs it shorter by what the ends add: then every bird of
// the flock lands kSettleSeconds before the clip's end.
double simulated_seconds(const TableReader& t, const FlockKeys& k, double seconds) {
  if (!k.landing) return seconds + kFlockTail;
  const double ends = k.takeoff ? 2 : 1;
  const double flown = seconds - motion::kSettleSeconds - ends * motion::kEndsSeconds / 3;
  // Long enough for the ends at their full kEndsSeconds (2/3 of them flown
  // at cruise, each).
  const double least = ends * 2 * motion::kEndsSeconds / 3;
  if (flown < least) {
    t.fail("landing", "a flock that lands by the clip's end at " +
                          format_number(std::round(seconds * 100) / 100) + " s flies " +
                          format_number(std::round(flown * 100) / 100) +
                          " s before its landing, less than the " +
                          format_number(std::round(least * 100) / 100) + " s " +
                          (k.takeoff ? "its take-off and landing need" : "its landing needs") +
                          "; lengthen the clip");
  }
  return flown;
}

// behaviour = "flock": the last `count` birds of the scene fly the
// simulation's routes, for the clip's time (or the longest bird's).
void fly_flock_birds(const TableReader& t, FlockKeys& k, SceneDesc& scene,
                     const std::vector<BirdTiming>& timing, const ClipInput& clip,
                     const std::function<void(int, int)>& progress) {
  double seconds = given_seconds(clip);
  if (seconds == 0)
    for (const BirdTiming& b : timing) seconds = std::max(seconds, b.seconds);
  k.flocking.spread = k.spread;
  k.flocking.seed = k.seed;
  k.flocking.duration_s = simulated_seconds(t, k, seconds);
  const auto first = scene.birds.end() - static_cast<std::ptrdiff_t>(k.count);
  std::vector<motion::FlightDesc> flock(std::make_move_iterator(first),
                                        std::make_move_iterator(scene.birds.end()));
  fly_as_flock(t, k.route, k.flocking, flock, progress);
  std::move(flock.begin(), flock.end(), first);
}

}  // namespace

void parse_flock(const std::string& file, const toml::node& node, SceneDesc& scene,
                 std::vector<BirdTiming>& timing, const ClipInput& clip,
                 const std::function<void(int, int)>& progress) {
  const TableReader t(file, expect_table(file, node, "flock"), "flock", kFlockKeys);
  FlockKeys k = read_flock_keys(t, scene);
  const double length = route_length(file, k.route);
  std::unordered_map<std::string, std::size_t> taken;
  for (std::size_t i = 0; i < scene.bird_names.size(); ++i) taken.emplace(scene.bird_names[i], i);

  // Natural birds fly their route once, so the slowest decides.
  BirdTiming longest{k.model == motion::Model::Paper ? kPaperSeconds : 0.0, k.route.pos,
                     k.route.path, k.model != motion::Model::Paper};
  scene.birds.reserve(scene.birds.size() + static_cast<std::size_t>(k.count));
  for (std::int64_t i = 0; i < k.count; ++i) {
    motion::FlightDesc bird = flock_bird(t, k, static_cast<std::uint64_t>(i));
    if (k.model != motion::Model::Paper)
      longest.seconds = std::max(longest.seconds, flight_seconds(k, length, bird.speed_mps));
    std::string name = k.prefix + std::to_string(i);
    if (const auto it = taken.find(name); it != taken.end()) {
      t.fail("name", "flock bird \"" + printable(name) + "\" would have the name of " +
                         index_path("bird", it->second) + "; set flock.name to another prefix");
    }
    scene.birds.push_back(std::move(bird));
    scene.bird_names.push_back(std::move(name));
    scene.bird_pos.push_back(t.pos());
    if (!k.mesh.path.empty()) {
      scene.bird_meshes.resize(scene.birds.size() - 1);
      scene.bird_meshes.push_back(k.mesh);
    }
  }
  timing.push_back(longest);
  if (k.behaviour == Behaviour::Flock) fly_flock_birds(t, k, scene, timing, clip, progress);
}

}  // namespace wingbeat::scene::detail
