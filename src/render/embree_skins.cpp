// Skinned user birds (docs/gltf.md) in the Embree world: per bird one
// RTC_GEOMETRY_TYPE_TRIANGLE with rtcSetGeometryTimeStepCount = the shutter's
// steps, each step's vertex buffer posed by linear blend skinning
// (geometry::pose_skin) from that step's part transforms. Embree interpolates
// the vertices linearly between steps, as it does for any motion-blurred
// mesh; the rigid parts' slerp is exact on arcs, the skin's blend is linear
// in between steps (more steps, closer arcs).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <glm/geometric.hpp>
#include <stdexcept>

#include "geometry/skin.h"
#include "render/embree_world_impl.h"
#include "render/surface_texture.h"

namespace wingbeat::render {

void World::Impl::add_skins(const std::vector<const geometry::BirdModel*>& birds,
                            unsigned first_id) {
  skin_first_id = first_id;
  for (size_t b = 0; b < birds.size(); ++b) {
    const geometry::Skin* skin = birds[b]->skin.get();
    if (!skin) continue;
    if (skin_of_bird.empty()) skin_of_bird.assign(birds.size(), -1);
    skin_of_bird[b] = static_cast<int>(skinned.size());
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryTimeStepCount(g, static_cast<unsigned>(time_steps));
    const size_t n = skin->mesh.positions.size();
    for (int s = 0; s < time_steps; ++s) {
      auto* v = static_cast<float*>(
          rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, static_cast<unsigned>(s),
                                  RTC_FORMAT_FLOAT3, 3 * sizeof(float), n));
      std::fill(v, v + 3 * n, 0.0f);
    }
    // The model's triangles, shared by every bird that flies it.
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               skin->mesh.triangles.data(), 0, 3 * sizeof(unsigned),
                               skin->mesh.triangles.size());
    rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_LOW);
    rtcCommitGeometry(g);
    const unsigned id = first_id + static_cast<unsigned>(skinned.size());
    rtcAttachGeometryByID(top, g, id);
    skinned.push_back({skin, static_cast<int>(b), g,
                       std::vector<glm::vec3>(n * static_cast<size_t>(time_steps)),
                       std::vector<geometry::PartTransforms>(static_cast<size_t>(time_steps))});
  }
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE)
    throw std::runtime_error("Embree failed while building the skinned birds");
}

void World::Impl::pose_skins() {
  const size_t steps = static_cast<size_t>(time_steps);
  // Each (bird, step) writes only its own buffer: any thread order, same bytes.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, skinned.size() * steps), [&](const auto& r) {
    for (size_t k = r.begin(); k != r.end(); ++k) {
      SkinnedBird& sb = skinned[k / steps];
      const size_t s = k % steps;
      auto* v = static_cast<float*>(
          rtcGetGeometryBufferData(sb.geometry, RTC_BUFFER_TYPE_VERTEX, static_cast<unsigned>(s)));
      pose_skin(*sb.skin, sb.steps[s], v, sb.normals.data() + s * sb.skin->mesh.positions.size());
    }
  });
  for (SkinnedBird& sb : skinned) {
    for (unsigned s = 0; s < steps; ++s)
      rtcUpdateGeometryBuffer(sb.geometry, RTC_BUFFER_TYPE_VERTEX, s);
    rtcCommitGeometry(sb.geometry);
  }
}

void World::Impl::resolve_skin(unsigned geom, unsigned prim, float u, float v, float time,
                               glm::vec3& ns, SurfaceHit& hit) const {
  const SkinnedBird& sb = skinned[geom - skin_first_id];
  const geometry::Skin& skin = *sb.skin;
  const glm::uvec3 tri = skin.mesh.triangles[prim];
  // The posed normals at the ray's time: linear between the steps, as
  // Embree moves the vertices.
  const size_t n = skin.mesh.positions.size();
  const int segments = time_steps - 1;
  const float x = std::clamp(time, 0.0f, 1.0f) * static_cast<float>(segments);
  const int s = segments > 0 ? std::min(static_cast<int>(x), segments - 1) : 0;
  const float f = segments > 0 ? x - static_cast<float>(s) : 0.0f;
  const glm::vec3* n0 = sb.normals.data() + static_cast<size_t>(s) * n;
  const glm::vec3* n1 = segments > 0 ? n0 + n : n0;
  auto normal = [&](unsigned i) { return n0[i] + (n1[i] - n0[i]) * f; };
  const float w = 1 - u - v;
  ns = w * normal(tri.x) + u * normal(tri.y) + v * normal(tri.z);
  hit.albedo = surface_albedo(skin.mesh, tri, u, v);
  hit.specular = skin.material.specular;
  hit.roughness = skin.material.roughness;
  hit.kind = SurfaceHit::Kind::Bird;
  hit.bird = sb.bird;
  hit.part = skin.part[tri.x][0];  // the corner's heaviest part names the hit
}

}  // namespace wingbeat::render
