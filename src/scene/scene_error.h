// The one exception the scene module throws, and the one message format:
//   scenes/x.toml:12:9: error: bird[0].route: needs 4 or 3n+1 points, got 5
// Always exactly one line, so that a terminal, a CI log or an editor's
// error parser shows it whole.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "scene/scene_desc.h"

namespace wingbeat::scene {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "file:line:col: error: key: message", or "file: error: key: message" when
// the position is unknown; an empty key drops its part. Control characters in
// any part are escaped, so the result is one line whatever the input held.
std::string format_error(std::string_view file, SourcePos pos, std::string_view key,
                         std::string_view message);

inline SceneError scene_error(std::string_view file, SourcePos pos, std::string_view key,
                              std::string_view message) {
  return SceneError(format_error(file, pos, key, message));
}

// For checks made after loading (the CLI's frame range, say): a message that
// points into the scene's own file.
inline SceneError scene_error(const SceneDesc& scene, SourcePos pos, std::string_view key,
                              std::string_view message) {
  return scene_error(scene.path, pos, key, message);
}

// Makes text safe for a one-line message: control characters and invalid
// UTF-8 become \n, \t or \xNN, and text past `max_bytes` is cut with "...".
std::string printable(std::string_view text, std::size_t max_bytes = 80);

}  // namespace wingbeat::scene
