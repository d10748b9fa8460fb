// The clip's camera as a Nuke .chan file (Nuke's Camera "import chan file",
// Blender's io_anim_nuke_chan): one line per frame,
//   frame tx ty tz rx ry rz vfov
// translation in metres, Euler angles in degrees for Nuke's default rotation
// order ZXY (R = Ry·Rx·Rz, Z applied first), vertical field of view in
// degrees. Nuke's camera looks down −Z with +Y up, in a Y-up world like ours.
#pragma once

#include <glm/vec3.hpp>
#include <string>

#include "render/camera.h"

namespace wingbeat::render {

class Renderer;

// ZXY Euler angles (radians) of the camera's rotation, Nuke's frame.
glm::dvec3 chan_rotation(const Camera& camera);

// Every frame of the renderer's clip.
std::string chan_track(const Renderer& renderer);

}  // namespace wingbeat::render
