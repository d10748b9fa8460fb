#include "gltf/gltf_nodes.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <utility>

#include "gltf/gltf_file.h"

namespace wingbeat::gltf {

namespace {

bool finite(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

// Each node's parent, checking that children exist and have one parent.
std::vector<int> parents(const tinygltf::Model& m) {
  const size_t n = m.nodes.size();
  std::vector<int> parent(n, -1);
  for (size_t i = 0; i < n; ++i)
    for (int c : m.nodes[i].children) {
      if (c < 0 || static_cast<size_t>(c) >= n)
        throw ImportError("node " + std::to_string(i) + " has a child " + std::to_string(c) +
                          " that does not exist");
      if (parent[static_cast<size_t>(c)] >= 0)
        throw ImportError("node " + std::to_string(c) + " has more than one parent");
      parent[static_cast<size_t>(c)] = static_cast<int>(i);
    }
  return parent;
}

}  // namespace

glm::dmat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::dmat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = n.matrix[static_cast<size_t>(c * 4 + r)];
    return m;
  }
  glm::dmat4 m(1);
  if (n.translation.size() == 3)
    m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    m = m * glm::mat4_cast(glm::normalize(
                glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])));
  if (n.scale.size() == 3) m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

Hierarchy walk(const tinygltf::Model& m) {
  const size_t n = m.nodes.size();
  Hierarchy h{std::vector<glm::dmat4>(n, glm::dmat4(1)), parents(m)};
  std::vector<std::pair<int, glm::dmat4>> stack;
  for (size_t i = 0; i < n; ++i)
    if (h.parent[i] < 0) stack.push_back({static_cast<int>(i), glm::dmat4(1)});
  size_t visited = 0;
  while (!stack.empty()) {
    const auto [i, parent_world] = stack.back();
    stack.pop_back();
    ++visited;
    const size_t u = static_cast<size_t>(i);
    h.world[u] = parent_world * local_matrix(m.nodes[u]);
    if (!finite(h.world[u]))
      throw ImportError("node '" + m.nodes[u].name + "' has a transform that is not finite");
    for (int c : m.nodes[u].children) stack.push_back({c, h.world[u]});
  }
  // Every node has one parent at most, so a node not reached from a root
  // sits on a cycle.
  if (visited != n) throw ImportError("the node hierarchy has a cycle");
  return h;
}

}  // namespace wingbeat::gltf
