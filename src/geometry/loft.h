// The two surface shapes every bird part is made of, both closed (every edge
// shared by two triangles), so a part never shows its inside through a gap.
#pragma once

#include <span>
#include <vector>

#include "geometry/mesh_builder.h"

namespace wingbeat::geometry {

// Tube: rings of (super)elliptical cross-section in planes z = const, closed
// by one pole vertex at each end (body, head, beak).
struct TubeRing {
  glm::vec3 centre{0};
  float rx = 0, ry = 0;
  float squareness = 2;  // superellipse exponent: 2 an ellipse, more is boxier
  float t = 0;           // position along the tube, 0..1, for plumage
};
void add_tube(MeshBuilder& b, std::span<const TubeRing> rings, const glm::vec3& back_pole,
              const glm::vec3& front_pole, int segments);

// Slab: a thin lofted surface (wing, finger, tail) from chordwise sections.
// Each ring lists its upper and lower surface from the leading edge (index 0,
// where the two meet) to the trailing edge (last); wherever a lower point
// equals its upper point the two share a vertex. The first and last ring must
// be flat (upper == lower): the slab closes there on a line instead of a
// pole, which keeps every triangle non-degenerate.
struct SlabRing {
  std::vector<glm::vec3> upper, lower;
  std::vector<glm::vec2> uv;  // per chord node
};
void add_slab(MeshBuilder& b, std::span<const SlabRing> rings);

// A slab's section before it becomes a ring: the mean surface and the
// half-thickness either side of it, per chord node.
struct SlabSection {
  std::vector<glm::vec3> mid;
  std::vector<float> half;
  // Per node, how much farther than its half disc a cap reaches (may be empty).
  std::vector<float> reach;
  std::vector<glm::vec2> uv;
  glm::vec3 up{0, 1, 0}, span_dir{1, 0, 0};
};

// The section as a ring, `cap` of the way round a round end cap (0 = the
// section itself, 1 = the cap's flat tip): each chord node turns about its
// own half disc, radius its half-thickness, outward along span_dir (side +1)
// or inward (side −1). Two parts whose caps share a hinge line through the
// mean surface therefore stay matched whatever the angle between them. A
// node's `reach` stretches its half disc to a half ellipse that long.
SlabRing slab_ring(const SlabSection& s, float cap = 0, float side = 1);

// The rings of a round cap that closes a slab at s, in `steps` turns:
// appended from s out to the flat tip (side +1, the slab's end) or from the
// flat tip in to just before s (side −1, the slab's start, s to follow).
void add_cap(std::vector<SlabRing>& rings, const SlabSection& s, float side, int steps = 3);

}  // namespace wingbeat::geometry
