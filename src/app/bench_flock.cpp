#include "app/bench_flock.h"

#include <algorithm>
#include <chrono>

#include "app/bench_clock.h"
#include "app/bench_probes.h"
#include "app/cli_error.h"
#include "app/scene_warnings.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "scene/scene_error.h"
#include "util/format.h"
#include "util/json_text.h"

namespace wingbeat::app {
namespace {

std::vector<int> scale_sizes(const std::string& text, int available) {
  const std::optional<std::vector<int>> sizes = parse_bird_counts(text);
  if (!sizes || std::any_of(sizes->begin(), sizes->end(), [&](int n) { return n > available; }))
    throw UsageError("--scale-sizes: expected bird counts from 1 to the scene's " +
                     std::to_string(available) + " such as 1,100,1000, got '" + text + "'");
  if (sizes->empty()) throw UsageError("--scale-sizes: expected at least one bird count");
  return *sizes;
}

}  // namespace

double FlockScale::update_growth() const {
  if (update_seconds.size() < 2) return 1;
  const auto& [n1, s1] = update_seconds[update_seconds.size() - 2];
  const auto& [n2, s2] = update_seconds.back();
  return (s2 / n2) / (s1 / n1);
}

FlockScale load_flock_scale(const std::string& path, const std::string& sizes,
                            const QualityFlags& machine, scene::SceneDesc& loaded) {
  FlockScale s;
  s.scene = path;
  const auto start = Clock::now();
  try {
    loaded = scene::load_scene(path);
  } catch (const scene::SceneError& e) {
    throw UsageError(e.what());
  }
  s.plan_seconds = seconds_since(start);
  machine.apply(loaded);
  s.birds = static_cast<int>(loaded.birds.size());
  for (int n : scale_sizes(sizes, s.birds)) s.update_seconds.emplace_back(n, 0.0);
  return s;
}

void measure_flock_scale(const scene::SceneDesc& loaded, FlockScale& scale) {
  {
    // What a render does between loading and its first frame: the scene's
    // warnings (every bird planned and checked) and the renderer.
    const auto start = Clock::now();
    // Planned once, as a render does, for both.
    std::vector<motion::Flight> flights = render::plan_flights(loaded);
    const std::vector<std::string> warnings = scene_warnings(loaded, flights);
    const render::Renderer renderer(loaded, {}, {}, {}, std::move(flights));
    scale.setup_seconds = seconds_since(start);
    for (const std::string& line : warnings) std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::vector<int> sizes;
  for (const auto& [n, s] : scale.update_seconds) sizes.push_back(n);
  scale.update_seconds = flock_update_seconds(loaded, sizes);
}

void print_flock_scale(const FlockScale& s, std::FILE* out) {
  std::fprintf(out, "\nlarge flock %s, %d birds:\n", s.scene.c_str(), s.birds);
  std::fprintf(out, "  %-36s %-24s %s\n", "planning (load + steering simulation)",
               util::format("%.2f s", s.plan_seconds).c_str(), "<= 10 s (issue 18)");
  std::fprintf(out, "  %-36s %-24s %s\n", "setup per bird (plans, meshes, world)",
               util::format("%.1f us", s.setup_us_per_bird()).c_str(), "<= 20 us");
  std::string sizes, times;
  for (const auto& [n, t] : s.update_seconds) {
    sizes += (sizes.empty() ? "" : " / ") + std::to_string(n);
    times += (times.empty() ? "" : " / ") + util::format("%.2f", t * 1e3);
  }
  std::fprintf(out, "  update, %s birds: %s ms (growth per bird at the top %.2f, linear = 1)\n",
               sizes.c_str(), times.c_str(), s.update_growth());
}

std::string flock_scale_json(const FlockScale& s) {
  const auto num = [](double v) { return image::json_number(v, 6); };
  std::string update;
  for (const auto& [n, t] : s.update_seconds)
    update +=
        (update.empty() ? "" : ", ") + image::json_string(std::to_string(n)) + ": " + num(t * 1e3);
  return "  \"flock_scale_scene\": " + image::json_string(s.scene) + ",\n" +
         "  \"flock_plan_s\": " + num(s.plan_seconds) + ",\n" +
         "  \"flock_setup_us_per_bird\": " + num(s.setup_us_per_bird()) + ",\n" +
         "  \"flock_update_ms\": {" + update + "},\n" +
         "  \"flock_update_growth\": " + num(s.update_growth()) + ",\n";
}

}  // namespace wingbeat::app
