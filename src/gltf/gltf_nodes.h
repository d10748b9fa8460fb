// A glTF file's node tree at rest: each node's world transform and parent,
// with the checks an untrusted file needs (children that exist, one parent
// each, no cycles, finite transforms).
#pragma once

#include <tiny_gltf.h>

#include <glm/mat4x4.hpp>
#include <vector>

namespace wingbeat::gltf {

// A node's own transform: its matrix, or T · R · S (glTF §3.5.3).
glm::dmat4 local_matrix(const tinygltf::Node& node);

// World rest transform and parent of every node reachable from the
// parentless nodes; a node reached twice, or a cycle, is an ImportError.
struct Hierarchy {
  std::vector<glm::dmat4> world;
  std::vector<int> parent;  // -1 for a root
};

Hierarchy walk(const tinygltf::Model& model);

}  // namespace wingbeat::gltf
