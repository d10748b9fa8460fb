// A skinned bird (a glTF skin whose joints are the rig's parts, docs/gltf.md):
// one mesh at rest, each vertex bound to up to four parts, posed by linear
// blend skinning. Posing is here, free of the ray tracer, so the renderer
// poses the mesh at every shutter step and a test can check the blend.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

#include "geometry/bird_mesh.h"
#include "motion/rig.h"

namespace wingbeat::geometry {

inline constexpr int kMaxInfluences = 4;

struct Skin {
  // Rest pose (the spec's zero pose) in the bird's frame: Body's pivot at
  // the origin, +Y up, +Z forward, +X the bird's left.
  Mesh mesh;
  // Per vertex: the parts (motion::index) it follows and their weights,
  // heaviest first, summing to 1; unused slots weigh 0.
  std::vector<std::array<std::uint8_t, kMaxInfluences>> part;
  std::vector<glm::vec4> weight;
  // Each part's pivot at rest in the bird's frame (Body's is the origin).
  std::array<glm::dvec3, motion::kPartCount> pivot{};
  Material material;
};

// The parts' transforms (part frame → world, as motion::Pose::part_to_world).
using PartTransforms = std::array<motion::RigidTransform, motion::kPartCount>;

// Linear blend skinning: p = Σₖ wₖ · Mₖ · (p_rest − pivotₖ), where Mₖ takes
// part k's frame (origin at its pivot, axes the bird's at rest) to the
// world; normals n = normalize(Σₖ wₖ · Rₖ · n_rest). `positions` gets three
// floats a vertex (an Embree vertex buffer), `normals` one vec3 a vertex.
void pose_skin(const Skin& skin, const PartTransforms& part_to_world, float* positions,
               glm::vec3* normals);

}  // namespace wingbeat::geometry
