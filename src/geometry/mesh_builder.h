// Accumulates one part's mesh while its surfaces are generated, and the
// operations every part shares: smooth normals, colouring, mirroring.
#pragma once

#include <cstdint>
#include <functional>
#include <glm/vec2.hpp>

#include "geometry/bird_mesh.h"

namespace wingbeat::geometry {

// Where a vertex sits on the surface it was generated from (for wings: span
// fraction and chord fraction), so plumage patterns can follow the feathers
// rather than raw coordinates.
struct SurfacePoint {
  glm::vec2 uv{0};
  int surface = 0;  // which generated surface (e.g. 0 = hand wing, 1.. = fingers, beak)
};

struct MeshBuilder {
  Mesh mesh;
  std::vector<SurfacePoint> surface;  // one per vertex
  int current_surface = 0;

  uint32_t add_vertex(const glm::vec3& p, const glm::vec2& uv);
  // Silently drops a triangle that repeats a vertex: surfaces that pinch to a
  // point or a line produce those at their seams.
  void add_triangle(uint32_t a, uint32_t b, uint32_t c);
};

// Albedo of one vertex from its position, shading normal and surface point.
using Plumage = std::function<glm::vec3(const glm::vec3& position, const glm::vec3& normal,
                                        const SurfacePoint&)>;

// Area-weighted vertex normals (large faces dominate, so the small faces of a
// rounded joint cap do not bend the shading of the wing surface next to it),
// then colours from the plumage.
Mesh finish(MeshBuilder&& builder, const Plumage& plumage);

// The reflection x → −x: positions and normals mirrored, winding flipped so
// that the triangles stay counter-clockwise from outside.
Mesh mirror_x(const Mesh& mesh);

}  // namespace wingbeat::geometry
