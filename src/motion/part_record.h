// Forward kinematics written out: every rig part's world transform, one CSV
// row per bird, part and frame. What an importer of the glTF export must
// reproduce (tests/gltf compares Blender's world matrices with it).
#pragma once

#include <string>
#include <string_view>

#include "motion/flight.h"

namespace wingbeat::motion {

// frame,time_s,bird,part,x,y,z,qw,qx,qy,qz (part_to_world, metres, world axes).
std::string_view part_record_header();
// The seven rows of one bird at one frame, each ending in '\n'.
std::string part_record_rows(int frame, std::string_view bird, const Pose& pose);

}  // namespace wingbeat::motion
