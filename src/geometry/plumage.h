// Vertex albedo per species and part: the patterns that make a preset read as
// its species from a distance (gull's black wingtips, pigeon's wing bars, …).
#pragma once

#include "geometry/bird_look.h"
#include "geometry/body_mesh.h"
#include "geometry/mesh_builder.h"
#include "geometry/wing_planform.h"

namespace wingbeat::geometry {

struct BirdPlumage {
  Plumage body, head, tail, arm1, arm2;
};

BirdPlumage plumage_for(const BirdLook& look, const Planform& plan, const BodyShape& body,
                        const HeadShape& head);

}  // namespace wingbeat::geometry
