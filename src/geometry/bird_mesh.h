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
};

// Deterministic: the same species always gives the same meshes, bit for bit.
BirdModel build_bird(const motion::Species& species);

}  // namespace wingbeat::geometry
