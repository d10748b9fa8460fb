// One framing for several renders: the stills whose panels must be seen at
// one scale (compare --framing shared) frame the union of what their scenes'
// birds fly through with one fixed camera, instead of each its own.
#pragma once

#include <vector>

#include "render/camera.h"
#include "render/world.h"
#include "scene/scene_desc.h"

namespace wingbeat::render {

// What the renderer's auto framing of this scene frames: every bird over the
// clip, the control polygon when it is drawn, and the placed props (the
// scene's [[prop]] models, as the Renderer is given them).
Bounds framing_bounds(const scene::SceneDesc& scene, const std::vector<PropPlacement>& props = {});

// Every placed prop's vertices in the world: scenery the birds fly about
// (a tower to circle) is in the auto-framed view with them.
void add_prop_bounds(Bounds& bounds, const std::vector<PropPlacement>& props);

// The auto-framed view of `bounds`, written down as an explicit fixed camera
// (position and look_at), with the field of view and up of `desc`.
scene::CameraDesc fixed_camera_for(const scene::CameraDesc& desc, const Bounds& bounds,
                                   double aspect);

}  // namespace wingbeat::render
