#include "geometry/skin.h"

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

namespace wingbeat::geometry {

void pose_skin(const Skin& skin, const PartTransforms& part_to_world, float* positions,
               glm::vec3* normals) {
  // Mₖ · (p − pivotₖ) = Rₖ · p + (tₖ − Rₖ · pivotₖ): one rotation and one
  // offset per part, formed in double, applied in float.
  std::array<glm::mat3, motion::kPartCount> rotation;
  std::array<glm::vec3, motion::kPartCount> offset;
  for (int k = 0; k < motion::kPartCount; ++k) {
    const motion::RigidTransform& m = part_to_world[static_cast<size_t>(k)];
    const glm::dmat3 r = glm::mat3_cast(m.rotation);
    rotation[static_cast<size_t>(k)] = glm::mat3(r);
    offset[static_cast<size_t>(k)] =
        glm::vec3(m.translation - r * skin.pivot[static_cast<size_t>(k)]);
  }
  const std::vector<glm::vec3>& rest = skin.mesh.positions;
  for (size_t i = 0; i < rest.size(); ++i) {
    glm::vec3 p(0), n(0);
    for (int j = 0; j < kMaxInfluences; ++j) {
      const float w = skin.weight[i][j];
      if (w == 0) continue;
      const size_t k = skin.part[i][static_cast<size_t>(j)];
      p += w * (rotation[k] * rest[i] + offset[k]);
      n += w * (rotation[k] * skin.mesh.normals[i]);
    }
    positions[3 * i] = p.x, positions[3 * i + 1] = p.y, positions[3 * i + 2] = p.z;
    const float len = glm::length(n);
    normals[i] = len > 0 ? n / len : glm::vec3(0, 1, 0);
  }
}

}  // namespace wingbeat::geometry
