#include "geometry/mesh_builder.h"

#include <glm/geometric.hpp>

namespace wingbeat::geometry {

uint32_t MeshBuilder::add_vertex(const glm::vec3& p, const glm::vec2& uv) {
  mesh.positions.push_back(p);
  surface.push_back({uv, current_surface});
  return static_cast<uint32_t>(mesh.positions.size() - 1);
}

void MeshBuilder::add_triangle(uint32_t a, uint32_t b, uint32_t c) {
  if (a == b || b == c || c == a) return;
  mesh.triangles.push_back({a, b, c});
}

Mesh finish(MeshBuilder&& builder, const Plumage& plumage) {
  Mesh mesh = std::move(builder.mesh);
  const size_t n = mesh.positions.size();
  std::vector<glm::dvec3> sum(n, glm::dvec3(0));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
    const glm::dvec3 area_normal = glm::cross(b - a, c - a);  // length = twice the area
    sum[t.x] += area_normal;
    sum[t.y] += area_normal;
    sum[t.z] += area_normal;
  }
  mesh.normals.resize(n);
  mesh.colors.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double len = glm::length(sum[i]);
    mesh.normals[i] = len > 0 ? glm::vec3(sum[i] / len) : glm::vec3(0, 1, 0);
    mesh.colors[i] = plumage(mesh.positions[i], mesh.normals[i], builder.surface[i]);
  }
  return mesh;
}

Mesh mirror_x(const Mesh& mesh) {
  Mesh m = mesh;
  for (glm::vec3& p : m.positions) p.x = -p.x;
  for (glm::vec3& n : m.normals) n.x = -n.x;
  for (glm::uvec3& t : m.triangles) std::swap(t.y, t.z);
  return m;
}

}  // namespace wingbeat::geometry
