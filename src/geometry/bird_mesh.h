// Procedural meshes for the species presets (spec §2, §11): one mesh per rig
// part, each in its part's own frame so that the renderer can instance it
// under the part's transform.
#pragma once

#include <array>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <vector>

#include "geometry/texture.h"
#include "motion/rig.h"
#include "motion/species.h"

namespace wingbeat::geometry {

// One rig part, in the part's local frame: origin at the part's pivot.
struct Mesh {
  std::vector<glm::vec3> positions, normals;  // smooth shading normals, unit length
  std::vector<glm::vec3> colors;              // per-vertex linear albedo
  std::vector<glm::uvec3> triangles;          // counter-clockwise seen from outside
  std::vector<glm::vec2> uvs;                 // TEXCOORD_0 per vertex, or empty
  // Multiplies the vertex colour at the hit's `uvs` (an imported glTF's
  // baseColorTexture); null for none.
  std::shared_ptr<const Texture> base_color;
};

// Diffuse comes from the vertex colours; this adds a soft specular lobe.
struct Material {
  float specular = 0.04f;
  float roughness = 0.5f;
};

struct Skin;  // geometry/skin.h

struct BirdModel {
  std::array<Mesh, motion::kPartCount> parts;
  std::array<Material, motion::kPartCount> materials;
  // A skinned user bird: the renderer poses this one mesh by linear blend
  // skinning instead of instancing `parts`, which then hold the same
  // triangles, each on the part its corners weigh most (for framing, the
  // export and the counts). Null for rigid birds.
  std::shared_ptr<const Skin> skin;
  // The tail fanned (issue 14): tail_fans[k] spread by (k + 1)·tail_fan_step
  // radians (parts[Tail] is spread 0); the renderer shows the nearest to a
  // pose's tail_spread. Empty for an imported model.
  std::vector<Mesh> tail_fans;
  float tail_fan_step = 0;
};

// The tail fans a model is built with: kTailFanLevels steps up to the
// motion's largest spread (motion/head_tail.h).
inline constexpr int kTailFanLevels = 20;

// The index into parts (−1) or tail_fans (≥ 0) for a tail spread.
int tail_fan_index(const BirdModel& model, double spread);

// Deterministic: the same species always gives the same meshes, bit for bit.
BirdModel build_bird(const motion::Species& species);

}  // namespace wingbeat::geometry
