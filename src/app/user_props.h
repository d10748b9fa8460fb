// The scene's props (`[[prop]] mesh = "tower.glb"`, docs/gltf.md), loaded
// once per file and handed to the renderer and the exporter.
#pragma once

#include <memory>
#include <vector>

#include "geometry/prop_model.h"
#include "scene/scene_desc.h"

namespace wingbeat::app {

// One entry per scene.props[i]; props naming one file share one model.
using UserProps = std::vector<std::shared_ptr<const geometry::PropModel>>;

// A bad file is a UsageError in the scene's one-line format,
//   scene.toml:12:8: error: prop[0].mesh: tower.glb: not a glTF file ...
// and what is read only in part is a warning on stderr in the same form.
UserProps load_user_props(const scene::SceneDesc& scene);

}  // namespace wingbeat::app
