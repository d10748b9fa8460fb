// Loading scene files (TOML; docs/scene-format.md). Every problem, from a
// missing file to a route with the wrong number of points, is one SceneError
// whose message names file:line:column and the key path.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "scene/scene_desc.h"
#include "scene/scene_error.h"

namespace wingbeat::scene {

// Larger files are refused before parsing: no hand-written scene comes close,
// and it bounds what a hostile file can make the parser do.
inline constexpr std::size_t kMaxSceneBytes = 4u << 20;

struct LoadOptions {
  // Told (step, steps) as a [flock] with behaviour "flock" is simulated: a
  // large flock takes seconds, and a terminal should show it.
  std::function<void(int, int)> flock_progress;
};

SceneDesc load_scene(const std::string& path, const LoadOptions& options = {});

// Parses text already in memory; `path_for_messages` names it in errors and
// gives the default clip name (its stem). The fuzz target's entry point.
SceneDesc parse_scene(std::string_view text, const std::string& path_for_messages,
                      const LoadOptions& options = {});

}  // namespace wingbeat::scene
