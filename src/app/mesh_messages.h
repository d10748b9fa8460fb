// The one-line messages about a scene's glTF files (a bird's or a prop's
// `mesh = ...`), in the scene's own format:
//   scene.toml:7:8: error: bird[0].mesh: wing.glb: no node or joint named ...
//   scene.toml:7:8: warning: prop[0].mesh: tower.glb: extension ... is not read
#pragma once

#include <cstdio>
#include <string>

#include "app/cli_error.h"
#include "scene/scene_desc.h"
#include "scene/scene_error.h"

namespace wingbeat::app {

inline UsageError mesh_error(const std::string& scene_path, const scene::UserMesh& mesh,
                             const std::string& what) {
  return UsageError(
      scene::format_error(scene_path, mesh.pos, mesh.key, mesh.as_written + ": " + what));
}

inline void print_mesh_warning(const std::string& scene_path, const scene::UserMesh& mesh,
                               const std::string& what) {
  std::string line =
      scene::format_error(scene_path, mesh.pos, mesh.key, mesh.as_written + ": " + what);
  if (const auto at = line.find(": error: "); at != std::string::npos)
    line.replace(at, 9, ": warning: ");
  std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace wingbeat::app
