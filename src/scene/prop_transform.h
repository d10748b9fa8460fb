// Where a [[prop]]'s file lands in the scene: T · Rz · Ry · Rx · S, x turned
// first (Blender's XYZ Euler), so a point p of the file is at to_world · p.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include "scene/scene_desc.h"

namespace wingbeat::scene {

glm::dquat prop_rotation(const PropDesc& prop);
glm::dmat4 prop_to_world(const PropDesc& prop);

}  // namespace wingbeat::scene
