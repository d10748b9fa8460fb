// [flock]: many birds from one description, varied deterministically.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iterator>
#include <numbers>
#include <unordered_map>

#include "motion/species.h"
#include "scene/flock_behaviour.h"
#include "scene/hash_random.h"
#include "scene/parse_parts.h"

namespace wingbeat::scene::detail {
namespace {

constexpr std::array<std::string_view, 19> kFlockKeys = {
    "name",   "count",     "species",    "model",       "route",        "waypoints",
    "spread", "seed",      "speed",      "frequency",   "speed_jitter", "frequency_jitter",
    "phase",  "behaviour", "neighbours", "min_spacing", "formation", "mesh", "flight_style"};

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

}  // namespace

void parse_flock(const std::string& file, const toml::node& node, SceneDesc& scene,
                 std::vector<BirdTiming>& timing, const ClipInput& clip,
                 const std::function<void(int, int)>& progress) {
  const TableReader t(file, expect_table(file, node, "flock"), "flock", kFlockKeys);

  const auto count_max = static_cast<std::int64_t>(kMaxBirds);
  if (!t.has("count")) t.fail_table("needs 'count', the number of birds");
  const std::int64_t count = *t.integer("count", 1, count_max);
  const std::size_t total = scene.birds.size() + static_cast<std::size_t>(count);
  if (total > kMaxBirds) {
    t.fail("count", "the scene would have " + std::to_string(total) + " birds, more than " +
                        std::to_string(kMaxBirds));
  }
  const auto mix = read_species_mix(t);
  const motion::Model model = read_model(t);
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
  FlockBehaviourInput flocking;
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
  const RouteInput route = read_route(t);
  if (count * static_cast<std::int64_t>(route.points.size()) > kMaxFlockPoints) {
    t.fail("count", std::to_string(count) + " birds of " + std::to_string(route.points.size()) +
                        " route points each are more than " + std::to_string(kMaxFlockPoints) +
                        " points in all");
  }
  const glm::dvec3 spread = t.vec3("spread", Range::closed(0, 1e4)).value_or(glm::dvec3(2, 1, 2));
  const auto seed = static_cast<std::uint64_t>(t.integer("seed", 0, 0xffffffffLL).value_or(1));
  if (model == motion::Model::Paper) {
    for (const auto key : {"speed", "speed_jitter"}) {
      t.reject(key, "not used by model \"paper\" (its timing is uniform over the clip)");
    }
  }
  const auto speed = t.number("speed", Range::above_to(0, 1000));
  const auto frequency = t.number("frequency", Range::above_to(0, 1000));
  // Below 1, so that no bird's speed or frequency reaches 0.
  const double speed_jitter = t.number("speed_jitter", Range{0, 1, false, true}).value_or(0.1);
  const double frequency_jitter =
      t.number("frequency_jitter", Range{0, 1, false, true}).value_or(0.1);
  t.reject("phase",
           "flock phases are random in [0, 360); give birds their own [[bird]] tables "
           "for chosen phases");
  std::string prefix = read_name(t, "name", 48);
  if (prefix.empty()) prefix = "flock";

  const UserMesh mesh = read_mesh(t);
  const double length = route_length(file, route);
  std::unordered_map<std::string, std::size_t> taken;
  for (std::size_t i = 0; i < scene.bird_names.size(); ++i) taken.emplace(scene.bird_names[i], i);

  // Natural birds fly their route once, so the slowest decides.
  BirdTiming longest{model == motion::Model::Paper ? kPaperSeconds : 0.0, route.pos, route.path,
                     model != motion::Model::Paper};
  scene.birds.reserve(scene.birds.size() + static_cast<std::size_t>(count));
  for (std::int64_t k = 0; k < count; ++k) {
    const auto item = static_cast<std::uint64_t>(k);
    const auto u = [&](Channel c) { return unit_random(seed, item, c); };

    motion::FlightDesc bird;
    bird.species = pick(mix, u(kSpecies));
    bird.model = model;
    bird.flight_style = read_flight_style(t, model);
    bird.route_kind = route.kind;
    const glm::dvec3 offset{spread.x * (2 * u(kOffsetX) - 1), spread.y * (2 * u(kOffsetY) - 1),
                            spread.z * (2 * u(kOffsetZ) - 1)};
    bird.route_points = route.points;
    for (auto& p : bird.route_points) p += offset;
    bird.phase_offset_rad = u(kPhase) * 2 * std::numbers::pi;
    if (model != motion::Model::Paper) {
      // A flock flies together, at one speed for all species; offset copies
      // each fly their own species' cruise.
      const double base = speed.value_or(behaviour == Behaviour::Flock ? mean_cruise(mix)
                                                                       : bird.species.cruise_mps);
      bird.speed_mps = jittered(base, speed_jitter, u(kSpeed));
      longest.seconds = std::max(longest.seconds, length / bird.speed_mps);
      const double cruise = bird.species.cruise_mps;
      if (behaviour == Behaviour::Flock &&
          (bird.speed_mps < kSlowest * cruise || bird.speed_mps > kFastest * cruise)) {
        t.fail(speed ? "speed" : "species",
               "a " + bird.species.name + " flies " + format_number(kSlowest * cruise) + " to " +
                   format_number(kFastest * cruise) + " m/s (0.5 to 1.5 times its cruise), not " +
                   "the flock's " + format_number(std::round(bird.speed_mps * 100) / 100) +
                   " m/s; set flock.speed or change the mix");
      }
    }
    if (frequency || frequency_jitter > 0) {
      bird.frequency_hz =
          jittered(frequency.value_or(bird.species.wingbeat_hz), frequency_jitter, u(kFrequency));
    }

    std::string name = prefix + std::to_string(k);
    if (const auto it = taken.find(name); it != taken.end()) {
      t.fail("name", "flock bird \"" + printable(name) + "\" would have the name of " +
                         index_path("bird", it->second) + "; set flock.name to another prefix");
    }
    scene.birds.push_back(std::move(bird));
    scene.bird_names.push_back(std::move(name));
    scene.bird_pos.push_back(t.pos());
    if (!mesh.path.empty()) {
      scene.bird_meshes.resize(scene.birds.size() - 1);
      scene.bird_meshes.push_back(mesh);
    }
  }
  timing.push_back(longest);
  if (behaviour == Behaviour::Flock) {
    double seconds = given_seconds(clip);
    if (seconds == 0)
      for (const BirdTiming& b : timing) seconds = std::max(seconds, b.seconds);
    flocking.spread = spread;
    flocking.seed = seed;
    flocking.duration_s = seconds + kFlockTail;
    std::vector<motion::FlightDesc> flock(
        std::make_move_iterator(scene.birds.end() - static_cast<std::ptrdiff_t>(count)),
        std::make_move_iterator(scene.birds.end()));
    fly_as_flock(t, route, flocking, flock, progress);
    std::move(flock.begin(), flock.end(), scene.birds.end() - static_cast<std::ptrdiff_t>(count));
  }
}

}  // namespace wingbeat::scene::detail
