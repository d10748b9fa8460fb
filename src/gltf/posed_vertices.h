// What wingbeat's renderer draws of each exported bird, vertex by vertex, in
// the world (docs/gltf.md, `wingbeat export --vertices`): the reference a
// check of an importer's evaluated meshes (Blender's skinning and shape
// keys, tests/gltf/blender_vertex_check.py) compares against.
#pragma once

#include <string>

#include "gltf/export_scene.h"

namespace wingbeat::gltf {

// CSV `bird,part,time_s,vertex,x,y,z` (metres, glTF axes) at each of
// desc.times: a rigid bird's parts (its tail the fan the renderer picks for
// the pose's tail spread) moved by the pose's part transforms, vertex k of
// part P being vertex k of that part's exported mesh; a skinned user bird's
// one mesh (part `skin`) posed by linear blend skinning (geometry::pose_skin,
// the renderer's own), in the exported mesh's vertex order.
std::string posed_vertices_csv(const ExportDesc& desc);

}  // namespace wingbeat::gltf
