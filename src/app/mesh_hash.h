// What a scene's pixels depend on beyond its TOML: the mesh files it names.
#pragma once

#include "scene/scene_desc.h"

namespace wingbeat::app {

// Mixes the bytes of every mesh file the scene names (birds' and props',
// with the buffers and images a .gltf loads from beside it) into
// scene.content_hash, so that an edited .glb makes its frames stale for
// `wingbeat check` and `render --resume`, as an edited scene does.
void hash_mesh_files(scene::SceneDesc& scene);

}  // namespace wingbeat::app
