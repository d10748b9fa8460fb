// Command-line flags that override the scene file, shared by the
// subcommands that render (render, still, bench).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "motion/flight.h"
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

// "1920x1080" as (width, height), nullopt unless it is two integers and an 'x'.
std::optional<std::pair<long long, long long>> parse_resolution(const std::string& text);

// The frames a --frames spec selects (all of the clip without one);
// UsageError for a malformed spec or frames outside the clip, saying where
// in the scene file the clip's length comes from.
std::vector<int> frames_or_throw(const scene::SceneDesc& scene,
                                 const std::optional<std::string>& spec);

// `frame` when it is one of the clip's frames; otherwise the UsageError
// frames_or_throw gives, under the name `flag` ("--frame").
int frame_or_throw(const scene::SceneDesc& scene, int frame, const std::string& flag);

// Loads a scene, turning every SceneError into a UsageError, and prints its
// warnings (app/scene_warnings.h) to stderr.
scene::SceneDesc load_scene_or_throw(const std::string& path);
// The same, and every bird planned once into `planned` (render::plan_flights)
// for its warnings and then for a Renderer.
scene::SceneDesc load_scene_or_throw(const std::string& path, std::vector<motion::Flight>& planned);

}  // namespace wingbeat::app
