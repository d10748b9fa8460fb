// --ocio-config, --view and --look of the subcommands that write display
// images (render, still): which OpenColorIO config, view and look turn the
// scene-linear film into PNG/JPEG/GIF values (docs/colour.md).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "frames/display_transform.h"
#include "scene/scene_desc.h"

namespace wingbeat::app {

struct ColourFlags {
  std::optional<std::string> ocio_config;
  std::optional<std::string> view;
  std::optional<std::string> look;

  void add_to(CLI::App& cmd);
  // The config is --ocio-config, else $OCIO, else the project's own. The view
  // is --view, else the scene's [render] view with the project's config, else
  // a studio config's default view. UsageError (exit 2) for a config that
  // does not load or a view or look it does not have.
  image::DisplayTransform resolve(const scene::SceneDesc& scene) const;
};

}  // namespace wingbeat::app
