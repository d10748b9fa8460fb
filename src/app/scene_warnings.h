// Warnings about a scene that loads but may not do what was meant: a bird
// that leaves its route before the clip ends, a turn tighter than the species
// banks for, a route under the ground. One line per bird and kind, pointing
// at the bird's table like an error does:
//   clip.toml:7:1: warning: bird "natural": reaches the end of its route at 3.50 s ...
#pragma once

#include <span>
#include <string>
#include <vector>

#include "motion/flight.h"
#include "scene/scene_desc.h"

namespace wingbeat::app {

// At most kMaxWarningsPerKind lines of each kind, then one line that counts
// the rest (a flock of a thousand would otherwise bury the output).
inline constexpr int kMaxWarningsPerKind = 5;
// `planned`, when not empty, holds every bird's plan (render::plan_flights),
// so that the birds are not planned again here; else each is planned and let go.
std::vector<std::string> scene_warnings(const scene::SceneDesc& scene,
                                        std::span<const motion::Flight> planned = {});

// scene_warnings on stderr.
void print_scene_warnings(const scene::SceneDesc& scene,
                          std::span<const motion::Flight> planned = {});

}  // namespace wingbeat::app
