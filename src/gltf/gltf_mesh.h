// A glTF mesh primitive read into a geometry::Mesh: triangles only, every
// accessor checked, moved by a rest transform, base colour × COLOR_0 as the
// vertex albedo. Shared by the bird import and props.
#pragma once

#include <tiny_gltf.h>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <set>
#include <string>
#include <vector>

#include "geometry/bird_mesh.h"

namespace wingbeat::gltf {

// Extensions the reader knows how to use; any other is named in a warning.
const std::set<std::string>& known_extensions();

// Where a primitive goes and what bounds its coordinates.
struct PrimitivePlacement {
  glm::dmat4 rest_world{1};  // the node's world transform at rest
  glm::dvec3 origin{0};      // subtracted after it (a part's pivot; 0 for a prop)
  double max_coordinate = 1000;
  std::string limit_text = "a bird may span";  // "beyond the 1000 m <limit_text>"
};

// What the primitive's material says beyond the vertex colours.
struct PrimitiveLook {
  float roughness = 0.5f;
  int texture = -1;  // the baseColorTexture's glTF texture index, -1 for none
};

// Appends `prim` to `out`; `what` names it in errors ("mesh 'Body' primitive 0").
// Unread material features go to `warnings`.
PrimitiveLook add_primitive(const tinygltf::Model& m, const tinygltf::Primitive& prim,
                            const std::string& what, const PrimitivePlacement& place,
                            geometry::Mesh& out, std::vector<std::string>& warnings);

// Area-weighted normals for vertices the file gave none (or only zeros).
void fill_missing_normals(geometry::Mesh& mesh);

}  // namespace wingbeat::gltf
