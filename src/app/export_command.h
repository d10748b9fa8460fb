#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace wingbeat::app {
// `wingbeat export SCENE -o FILE.glb|FILE.gltf`: the generated flight as
// glTF 2.0 for Blender, game engines and the web (docs/gltf.md).
std::function<int()> add_export_command(CLI::App& app);
}  // namespace wingbeat::app
