#include "scene/prop_transform.h"

#include <glm/gtc/matrix_transform.hpp>

namespace wingbeat::scene {

glm::dquat prop_rotation(const PropDesc& prop) {
  const glm::dvec3& r = prop.rotation_rad;
  return glm::normalize(glm::angleAxis(r.z, glm::dvec3(0, 0, 1)) *
                        glm::angleAxis(r.y, glm::dvec3(0, 1, 0)) *
                        glm::angleAxis(r.x, glm::dvec3(1, 0, 0)));
}

glm::dmat4 prop_to_world(const PropDesc& prop) {
  return glm::translate(glm::dmat4(1), prop.position) * glm::mat4_cast(prop_rotation(prop)) *
         glm::scale(glm::dmat4(1), prop.scale);
}

}  // namespace wingbeat::scene
