// The left wing's two rigid parts as lofted airfoil sections, with round caps
// at the joints so that no pose of the motion core opens a crack there.
#pragma once

#include "geometry/mesh_builder.h"
#include "geometry/wing_planform.h"

namespace wingbeat::geometry {

// Inner wing, shoulder pivot at the origin, wrist at x = arm1. Its root runs
// on into the body, whose shoulder sits `shoulder_x` off the midline.
MeshBuilder build_arm1(const Planform& plan, float shoulder_x);
// Hand wing, wrist pivot at the origin, tip at x = arm2. Surface 0 is the
// hand itself, surfaces 1..n its separated fingers.
MeshBuilder build_arm2(const Planform& plan);

}  // namespace wingbeat::geometry
