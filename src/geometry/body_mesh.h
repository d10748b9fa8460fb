// Body, head (with its beak) and tail fan, each in its own part frame.
#pragma once

#include "geometry/bird_look.h"
#include "geometry/mesh_builder.h"

namespace wingbeat::geometry {

// The body's outline, shared by its mesh and its plumage: rounded-box
// cross-sections, widest at the shoulders.
struct BodyShape {
  float z_back = 0, z_front = 0;            // the tail and neck ends
  float z_full_back = 0, z_full_front = 0;  // full girth between these
  float half_width = 0, half_height = 0, centre_y = 0;
  float squareness = 2;  // cross-section superellipse exponent
  // Cross-section at z: half-width and half-height (0 beyond the ends).
  glm::vec2 radii(float z) const;
};
// root_le_z, root_te_z: where the wing root's leading and trailing edges
// meet the body.
BodyShape body_shape(const motion::Rig& rig, float root_le_z, float root_te_z);

MeshBuilder build_body(const BodyShape& shape);

struct HeadShape {
  glm::vec3 centre{0};  // of the head's round crown, in the head frame
  float radius = 0;
  glm::vec3 eye{0};  // the left eye on the crown's surface (the right mirrors it)
};
HeadShape head_shape(const BirdLook& look, const motion::Rig& rig);
// Surface 0 is head and neck, surface 1 the beak.
MeshBuilder build_head(const BirdLook& look, const motion::Rig& rig, const HeadShape& head);

// A flat, slightly arched fan of feathers from the rump pivot backward (-z),
// its root buried in the body. `spread` (radians) fans it: each feather turns
// outward about the root's centre line by spread × its place across the
// tail (−1 right edge … +1 left edge), so the outer feathers turn by spread.
MeshBuilder build_tail(const BirdLook& look, const motion::Rig& rig, float spread = 0);

}  // namespace wingbeat::geometry
