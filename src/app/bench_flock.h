// The bench's large flock (issue 15; docs/performance.md): how long its
// steering simulation plans, how long the renderer takes to set up per bird
// (per-bird plans, meshes, the world), and the per-frame update for the
// first n birds, for n up to the whole flock.
#pragma once

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "app/scene_options.h"

namespace wingbeat::app {

struct FlockScale {
  std::string scene;
  int birds = 0;
  double plan_seconds = 0;   // loading the scene: parsing and the flock's simulation
  double setup_seconds = 0;  // the scene's warnings and render::Renderer for every bird
  std::vector<std::pair<int, double>> update_seconds;  // birds, seconds per frame

  double setup_us_per_bird() const { return birds > 0 ? setup_seconds / birds * 1e6 : 0; }
  // The update per bird of the largest size over that of the next smaller
  // one: 1 when the cost grows linearly.
  double update_growth() const;
};

// Loads `scene` (timed: the planning), parses `sizes` against its birds;
// UsageError for bad sizes. The setup and updates are measured later.
FlockScale load_flock_scale(const std::string& path, const std::string& sizes,
                            const QualityFlags& machine, scene::SceneDesc& loaded);
void measure_flock_scale(const scene::SceneDesc& loaded, FlockScale& scale);

void print_flock_scale(const FlockScale& s, std::FILE* out);
// The JSON keys, each line `  "key": value,`.
std::string flock_scale_json(const FlockScale& s);

}  // namespace wingbeat::app
