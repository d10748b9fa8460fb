// Warnings about a scene that loads but may not do what was meant: a bird
// that leaves its route before the clip ends, a turn tighter than the species
// banks for, a route under the ground. One line per bird and kind, pointing
// at the bird's table like an error does:
//   clip.toml:7:1: warning: bird "natural": reaches the end of its route at 3.50 s ...
#pragma once

#include <string>
#include <vector>

#include "scene/scene_desc.h"

namespace wingbeat::app {

// At most kMaxWarningsPerKind lines of each kind, then one line that counts
// the rest (a flock of a thousand would otherwise bury the output).
inline constexpr int kMaxWarningsPerKind = 5;
std::vector<std::string> scene_warnings(const scene::SceneDesc& scene);

// scene_warnings on stderr.
void print_scene_warnings(const scene::SceneDesc& scene);

}  // namespace wingbeat::app
