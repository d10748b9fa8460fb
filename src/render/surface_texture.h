// A hit's base colour: the mesh's vertex colours, interpolated, times its
// material's baseColorTexture at the interpolated TEXCOORD_0 (glTF §3.9.2:
// baseColorFactor × COLOR_0 × texture). Shared by bird parts and props.
#pragma once

#include <glm/vec3.hpp>

#include "geometry/bird_mesh.h"

namespace wingbeat::render {

// Barycentric (u, v) as Embree reports them: the weights of corners y and z.
inline glm::vec3 surface_albedo(const geometry::Mesh& mesh, const glm::uvec3& tri, float u,
                                float v) {
  const float w = 1 - u - v;
  glm::vec3 albedo = w * mesh.colors[tri.x] + u * mesh.colors[tri.y] + v * mesh.colors[tri.z];
  if (mesh.base_color && mesh.uvs.size() == mesh.positions.size())
    albedo *=
        mesh.base_color->sample(w * mesh.uvs[tri.x] + u * mesh.uvs[tri.y] + v * mesh.uvs[tri.z]);
  return albedo;
}

}  // namespace wingbeat::render
