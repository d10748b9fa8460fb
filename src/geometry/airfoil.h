// A bird wing's chordwise section: thick, rounded leading edge (the arm bones
// and coverts), thin feathered trailing edge, the whole section arched upward.
#pragma once

#include <span>
#include <vector>

#include "geometry/loft.h"

namespace wingbeat::geometry {

struct Airfoil {
  glm::vec3 origin{0};           // on the joint's hinge line
  glm::vec3 span_dir{1, 0, 0};   // outward along the span
  glm::vec3 chord_dir{0, 0, 1};  // towards the leading edge
  float le = 0, te = 0;          // offsets of leading and trailing edge along chord_dir
  float half_thickness = 0;      // largest, at a quarter chord
  float camber = 0;              // height of the mean line's arch at mid chord
  // Half-thickness of the blunt trailing edge at least this (3 % of the
  // largest otherwise): keeps the round caps' smallest triangles well sized.
  float min_trailing_edge = 0;
  float eta = 0;  // span position for plumage (0 shoulder … 1 tip)
};

// Chord nodes from the leading edge (0) to the trailing edge (1), packed at
// both ends where the section curves fastest.
std::vector<float> chord_nodes(int count);

// Half-thickness at chord fraction xi relative to the largest (peak 1 at
// 0.25, square-root nose, closing at the trailing edge).
float thickness_shape(float xi);

// The section's mean surface and half-thickness at the given chord nodes.
SlabSection airfoil_section(const Airfoil& a, std::span<const float> nodes);

}  // namespace wingbeat::geometry
