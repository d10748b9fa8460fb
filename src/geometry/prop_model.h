// Static scenery (`[[prop]]`, docs/gltf.md): a glTF file's triangles in the
// file's own frame, one piece per primitive so each keeps its material.
#pragma once

#include <vector>

#include "geometry/bird_mesh.h"

namespace wingbeat::geometry {

struct PropPiece {
  Mesh mesh;
  Material material;
};

struct PropModel {
  std::vector<PropPiece> pieces;
};

}  // namespace wingbeat::geometry
