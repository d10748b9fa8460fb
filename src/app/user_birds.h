// The users' own birds of a scene (`mesh = "my_bird.glb"`, docs/gltf.md),
// loaded once per file and handed to the renderer and the exporter.
#pragma once

#include <memory>
#include <vector>

#include "geometry/bird_mesh.h"
#include "scene/scene_desc.h"

namespace wingbeat::app {

// One entry per bird: its imported model, or null for the species' own.
using UserModels = std::vector<std::shared_ptr<const geometry::BirdModel>>;

// Reads every bird's mesh file, rescaled to the bird's `span` when one is
// given, and gives the bird's species the file's rig (pivots, wing lengths,
// span). A bad file is a UsageError in the scene's one-line format,
//   scene.toml:7:8: error: bird[0].mesh: wing.glb: no node or joint named ...
// and what is read only in part is a warning on stderr in the same form.
UserModels load_user_birds(scene::SceneDesc& scene);

}  // namespace wingbeat::app
