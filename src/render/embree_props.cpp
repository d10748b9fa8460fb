// Static scenery ([[prop]], docs/gltf.md) in the Embree world: every placed
// piece as a triangle geometry in world space, all in one scene built once
// at high quality, which the top level holds as one instance (identity).
// Per frame nothing of it is rebuilt; the top level re-commits one box.
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <stdexcept>

#include "render/embree_world_impl.h"
#include "render/surface_texture.h"

namespace wingbeat::render {

namespace {

RTCGeometry placed_triangles(RTCDevice device, const geometry::Mesh& mesh,
                             const glm::dmat4& to_world) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::dvec3 w = glm::dvec3(to_world * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0));
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(w[k]);
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
  // The file's winding as it is (a mirroring placement turns it, but the
  // shading is two-sided), so the hit's u, v weigh the mesh's own corners.
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = mesh.triangles[i][k];
  rtcCommitGeometry(g);
  return g;
}

}  // namespace

void World::Impl::add_props(const std::vector<PropPlacement>& placements, unsigned id) {
  if (placements.empty()) return;
  props = rtcNewScene(device);
  rtcSetSceneBuildQuality(props, RTC_BUILD_QUALITY_HIGH);
  prop_first_id = parts_id + 1;
  for (size_t p = 0; p < placements.size(); ++p) {
    const PropPlacement& place = placements[p];
    const glm::mat3 normal_matrix(glm::transpose(glm::inverse(glm::dmat3(place.to_world))));
    for (const geometry::PropPiece& piece : place.model->pieces) {
      if (piece.mesh.triangles.empty()) continue;
      RTCGeometry g = placed_triangles(device, piece.mesh, place.to_world);
      rtcAttachGeometryByID(props, g, prop_first_id + static_cast<unsigned>(prop_geometry.size()));
      rtcReleaseGeometry(g);
      prop_geometry.push_back({&piece, static_cast<int>(p), normal_matrix});
    }
  }
  rtcCommitScene(props);
  RTCGeometry instance = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(instance, props);
  const float identity[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, identity);
  rtcCommitGeometry(instance);
  rtcAttachGeometryByID(top, instance, id);
  rtcReleaseGeometry(instance);
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE)
    throw std::runtime_error("Embree failed while building the props");
}

void World::Impl::resolve_prop(unsigned geom, unsigned prim, float u, float v, glm::vec3& ns,
                               SurfaceHit& hit) const {
  const PropGeometry& g = prop_geometry[geom - prop_first_id];
  const geometry::Mesh& mesh = g.piece->mesh;
  const glm::uvec3 tri = mesh.triangles[prim];
  const float w = 1 - u - v;
  ns = g.normal_matrix *
       (w * mesh.normals[tri.x] + u * mesh.normals[tri.y] + v * mesh.normals[tri.z]);
  hit.albedo = surface_albedo(mesh, tri, u, v);
  hit.specular = g.piece->material.specular;
  hit.roughness = g.piece->material.roughness;
  hit.kind = SurfaceHit::Kind::Prop;
  hit.prop = g.prop;
}

}  // namespace wingbeat::render
