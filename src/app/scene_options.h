// Command-line flags that override the scene file, shared by the
// subcommands that render (render, still, bench).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "scene/scene_desc.h"

namespace wingbeat::app {

struct QualityFlags {
  std::optional<int> spp;
  std::optional<std::string> resolution;  // WxH
  std::optional<int> threads;
  std::optional<long long> seed;
  std::optional<std::string> isa;

  void add_to(CLI::App& cmd);
  // Applies the flags to the scene; UsageError for an out-of-range value.
  void apply(scene::SceneDesc& scene) const;
};

// Loads a scene, turning every SceneError into a UsageError.
scene::SceneDesc load_scene_or_throw(const std::string& path);

}  // namespace wingbeat::app
