// The skinned form of a user's bird (docs/gltf.md): meshes with a skin whose
// joints are the rig's part nodes (or nodes under them), read into one
// geometry::Skin at rest, each vertex's joint weights folded onto the parts.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "geometry/bird_mesh.h"
#include "geometry/skin.h"
#include "gltf/gltf_mesh.h"
#include "gltf/gltf_nodes.h"

namespace wingbeat::gltf {

// True when some node's mesh has a skin: the file is read as one skin.
bool has_skin(const tinygltf::Model& m);

struct SkinSource {
  const tinygltf::Model& model;
  const Hierarchy& nodes;
  std::function<int(int node)> part_of_node;  // the part at or above a node, −1 outside
  std::array<glm::dvec3, motion::kPartCount> pivot_world;  // each part's origin at rest
  double max_coordinate = 1000;
};

// Every triangle mesh of the file into one skin in the bird's frame (Body's
// pivot at the origin): a skinned mesh by its JOINTS_n/WEIGHTS_n (n = 0, 1),
// each joint standing for the part at or above its node; a mesh on a part
// node (or under one) weighted 1 to that part. At most four parts per vertex
// (the heaviest, renormalised). Bad weights are an ImportError.
std::shared_ptr<geometry::Skin> read_skin(const SkinSource& src, TextureCache& textures,
                                          std::vector<std::string>& warnings);

// The skin's triangles as rigid parts, each triangle on the part its corners
// weigh most, in that part's frame: what framing, the export and the counts
// read.
void split_skin(const geometry::Skin& skin, geometry::BirdModel& model);

}  // namespace wingbeat::gltf
