#include "gltf/import_skin.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <map>

#include "gltf/gltf_accessor.h"
#include "gltf/gltf_file.h"

namespace wingbeat::gltf {

namespace {

using PartWeights = std::array<double, motion::kPartCount>;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A skin's joints: the part each stands for and its rest skinning matrix
// jointWorld · inverseBind (glTF §3.7.3), which takes the mesh to the rest pose.
struct Joints {
  std::vector<int> part;
  std::vector<glm::dmat4> to_rest;
};

Joints read_joints_of(const SkinSource& src, int skin_index) {
  const tinygltf::Model& m = src.model;
  if (static_cast<size_t>(skin_index) >= m.skins.size())
    throw ImportError("skin " + std::to_string(skin_index) + " does not exist");
  const tinygltf::Skin& skin = m.skins[static_cast<size_t>(skin_index)];
  const std::string what = "skin '" + skin.name + "'";
  std::vector<glm::dmat4> inverse_bind(skin.joints.size(), glm::dmat4(1));
  if (skin.inverseBindMatrices >= 0) {
    inverse_bind = read_mat4(m, skin.inverseBindMatrices, what + " inverseBindMatrices");
    if (inverse_bind.size() < skin.joints.size())
      throw ImportError(what + ": " + std::to_string(inverse_bind.size()) +
                        " inverse bind matrices for " + std::to_string(skin.joints.size()) +
                        " joints");
  }
  Joints j;
  for (size_t k = 0; k < skin.joints.size(); ++k) {
    const int node = skin.joints[k];
    if (node < 0 || static_cast<size_t>(node) >= m.nodes.size())
      throw ImportError(what + ": joint " + std::to_string(k) + " is node " + std::to_string(node) +
                        ", which does not exist");
    const int part = src.part_of_node(node);
    if (part < 0)
      throw ImportError(what + ": joint '" + m.nodes[static_cast<size_t>(node)].name +
                        "' is not a part of the rig nor under one (Body, Head, Tail, LeftArm1, "
                        "LeftArm2, RightArm1, RightArm2)");
    j.part.push_back(part);
    j.to_rest.push_back(src.nodes.world[static_cast<size_t>(node)] * inverse_bind[k]);
  }
  return j;
}

// JOINTS_n and WEIGHTS_n of a primitive, n = 0 and (if there) 1: glTF keeps
// four influences a set and more in further sets.
struct Influences {
  std::vector<std::vector<glm::uvec4>> joints;
  std::vector<std::vector<glm::vec4>> weights;
};

Influences read_influences(const tinygltf::Model& m, const tinygltf::Primitive& prim,
                           const std::string& what, size_t vertices) {
  Influences in;
  for (int set = 0; set < 2; ++set) {
    const std::string j = "JOINTS_" + std::to_string(set), w = "WEIGHTS_" + std::to_string(set);
    const auto ji = prim.attributes.find(j), wi = prim.attributes.find(w);
    if (ji == prim.attributes.end() && wi == prim.attributes.end()) break;
    if (ji == prim.attributes.end() || wi == prim.attributes.end())
      throw ImportError(what + ": " + (ji == prim.attributes.end() ? w : j) + " without " +
                        (ji == prim.attributes.end() ? j : w));
    in.joints.push_back(read_joints(m, ji->second, what + " " + j));
    in.weights.push_back(read_weights(m, wi->second, what + " " + w));
    if (in.joints.back().size() != vertices || in.weights.back().size() != vertices)
      throw ImportError(what + ": " + j + "/" + w + " do not have one entry per vertex");
  }
  if (in.joints.empty()) throw ImportError(what + ": a skinned mesh needs JOINTS_0 and WEIGHTS_0");
  return in;
}

// Vertex i's weight per part and its rest matrix Σ w · jointWorld · inverseBind.
PartWeights fold(const Influences& in, const Joints& joints, size_t i, const std::string& what,
                 glm::dmat4& to_rest) {
  PartWeights part{};
  double sum = 0;
  to_rest = glm::dmat4(0);
  for (size_t set = 0; set < in.joints.size(); ++set)
    for (int c = 0; c < 4; ++c) {
      const double w = in.weights[set][i][c];
      const std::string where = what + ": vertex " + std::to_string(i) + " WEIGHTS_" +
                                std::to_string(set) + "[" + std::to_string(c) + "]";
      if (!std::isfinite(w) || w < 0)
        throw ImportError(where + " is " + number(w) + "; weights must be finite and >= 0");
      if (w == 0) continue;
      const unsigned joint = in.joints[set][i][c];
      if (joint >= joints.part.size())
        throw ImportError(where + " weighs joint " + std::to_string(joint) + "; the skin has " +
                          std::to_string(joints.part.size()) + " joints");
      part[static_cast<size_t>(joints.part[joint])] += w;
      to_rest += w * joints.to_rest[joint];
      sum += w;
    }
  // glTF: the weights of a vertex sum to 1 (normalised bytes to within a
  // rounding or two); anything further off is a broken export.
  if (std::abs(sum - 1) > 0.01)
    throw ImportError(what + ": vertex " + std::to_string(i) + "'s weights sum to " + number(sum) +
                      ", not 1");
  for (double& w : part) w /= sum;
  to_rest /= sum;
  return part;
}

// The kMaxInfluences heaviest parts, renormalised (ties: the lower part).
void keep_heaviest(const PartWeights& w, std::array<std::uint8_t, geometry::kMaxInfluences>& part,
                   glm::vec4& weight) {
  std::array<int, motion::kPartCount> order;
  for (int k = 0; k < motion::kPartCount; ++k) order[static_cast<size_t>(k)] = k;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return w[static_cast<size_t>(a)] > w[static_cast<size_t>(b)];
  });
  double kept = 0;
  for (int j = 0; j < geometry::kMaxInfluences; ++j) kept += w[static_cast<size_t>(order[j])];
  for (int j = 0; j < geometry::kMaxInfluences; ++j) {
    part[static_cast<size_t>(j)] = static_cast<std::uint8_t>(order[static_cast<size_t>(j)]);
    weight[j] = static_cast<float>(w[static_cast<size_t>(order[static_cast<size_t>(j)])] / kept);
  }
}

// `from`'s vertices and triangles after `to`'s, uvs kept parallel.
void append_mesh(const geometry::Mesh& from, geometry::Mesh& to) {
  const auto first = static_cast<std::uint32_t>(to.positions.size());
  to.positions.insert(to.positions.end(), from.positions.begin(), from.positions.end());
  to.normals.insert(to.normals.end(), from.normals.begin(), from.normals.end());
  to.colors.insert(to.colors.end(), from.colors.begin(), from.colors.end());
  if (!from.uvs.empty() || !to.uvs.empty()) {
    to.uvs.resize(first, glm::vec2(0));
    if (from.uvs.empty())
      to.uvs.resize(to.positions.size(), glm::vec2(0));
    else
      to.uvs.insert(to.uvs.end(), from.uvs.begin(), from.uvs.end());
  }
  for (const glm::uvec3& t : from.triangles) to.triangles.push_back(t + first);
}

// A skinned primitive's vertices from the mesh's own coordinates to the
// rest pose, each by its own blend of the joints' rest matrices.
void to_rest_pose(const SkinSource& src, const Influences& in, const Joints& joints,
                  const std::string& what, geometry::Mesh& mesh,
                  std::vector<PartWeights>& weights) {
  const glm::dvec3 body = src.pivot_world[0];
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    glm::dmat4 to_rest;
    weights.push_back(fold(in, joints, i, what, to_rest));
    const glm::dvec3 r = glm::dvec3(to_rest * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0));
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(r[c]) || std::abs(r[c]) > src.max_coordinate)
        throw ImportError(what + ": vertex " + std::to_string(i) + " lies at " + number(r[c]) +
                          " m at rest, beyond the " +
                          std::to_string(static_cast<long long>(src.max_coordinate)) +
                          " m a bird may span");
    mesh.positions[i] = glm::vec3(r - body);
    const glm::dvec3 n =
        glm::transpose(glm::inverse(glm::dmat3(to_rest))) * glm::dvec3(mesh.normals[i]);
    mesh.normals[i] = glm::length(n) > 1e-12 ? glm::vec3(glm::normalize(n)) : glm::vec3(0);
  }
}

// One node's mesh into the skin: through its skin, or rigidly with `part`.
void add_node_mesh(const SkinSource& src, size_t node, int part, TextureCache& textures,
                   geometry::Skin& skin, std::vector<PartWeights>& weights,
                   std::vector<std::string>& warnings) {
  const tinygltf::Node& n = src.model.nodes[node];
  const tinygltf::Mesh& mesh = src.model.meshes[static_cast<size_t>(n.mesh)];
  const bool skinned = n.skin >= 0;
  const Joints joints = skinned ? read_joints_of(src, n.skin) : Joints{};
  // glTF §3.7.3: a skinned mesh ignores its node's transform; the joints place it.
  const PrimitivePlacement place{skinned ? glm::dmat4(1) : src.nodes.world[node],
                                 skinned ? glm::dvec3(0) : src.pivot_world[0], src.max_coordinate,
                                 "a bird may span"};
  for (size_t k = 0; k < mesh.primitives.size(); ++k) {
    const std::string what = "mesh '" + mesh.name + "' primitive " + std::to_string(k);
    geometry::Mesh piece;
    const tinygltf::Primitive& prim = mesh.primitives[k];
    const PrimitiveLook look =
        add_primitive(src.model, prim, what, place, textures, piece, warnings);
    if (skinned) {
      to_rest_pose(src, read_influences(src.model, prim, what, piece.positions.size()), joints,
                   what, piece, weights);
    } else {
      PartWeights rigid{};
      rigid[static_cast<size_t>(part)] = 1;
      weights.insert(weights.end(), piece.positions.size(), rigid);
    }
    append_mesh(piece, skin.mesh);
    skin.material.roughness = look.roughness;
    if (look.base_color && look.base_color != skin.mesh.base_color) {
      if (skin.mesh.base_color)
        warnings.push_back(what + ": a second baseColorTexture on one skin; the first is used");
      else
        skin.mesh.base_color = look.base_color;
    }
  }
}

}  // namespace

bool has_skin(const tinygltf::Model& m) {
  return std::any_of(m.nodes.begin(), m.nodes.end(),
                     [](const tinygltf::Node& n) { return n.mesh >= 0 && n.skin >= 0; });
}

std::shared_ptr<geometry::Skin> read_skin(const SkinSource& src, TextureCache& textures,
                                          std::vector<std::string>& warnings) {
  auto skin = std::make_shared<geometry::Skin>();
  std::vector<PartWeights> weights;
  for (size_t i = 0; i < src.model.nodes.size(); ++i) {
    if (!node_mesh(src.model, i)) continue;
    const tinygltf::Node& n = src.model.nodes[i];
    const int part = src.part_of_node(static_cast<int>(i));
    if (n.skin < 0 && part < 0) {
      warnings.push_back("mesh on node '" + n.name + "' is outside the rig; ignored");
      continue;
    }
    add_node_mesh(src, i, part, textures, *skin, weights, warnings);
  }
  fill_missing_normals(skin->mesh);
  skin->part.resize(weights.size());
  skin->weight.resize(weights.size());
  for (size_t i = 0; i < weights.size(); ++i)
    keep_heaviest(weights[i], skin->part[i], skin->weight[i]);
  for (int p = 0; p < motion::kPartCount; ++p)
    skin->pivot[static_cast<size_t>(p)] =
        src.pivot_world[static_cast<size_t>(p)] - src.pivot_world[0];
  return skin;
}

void split_skin(const geometry::Skin& skin, geometry::BirdModel& model) {
  // Each part's copy of a skin vertex, made on first use.
  std::array<std::map<std::uint32_t, std::uint32_t>, motion::kPartCount> copy;
  for (const glm::uvec3& t : skin.mesh.triangles) {
    std::array<double, motion::kPartCount> w{};
    for (int c = 0; c < 3; ++c)
      for (int j = 0; j < geometry::kMaxInfluences; ++j)
        w[skin.part[t[c]][static_cast<size_t>(j)]] += skin.weight[t[c]][j];
    const size_t p = static_cast<size_t>(std::max_element(w.begin(), w.end()) - w.begin());
    geometry::Mesh& out = model.parts[p];
    glm::uvec3 tri;
    for (int c = 0; c < 3; ++c) {
      const auto [it, added] =
          copy[p].emplace(t[c], static_cast<std::uint32_t>(out.positions.size()));
      tri[c] = it->second;
      if (!added) continue;
      out.positions.push_back(glm::vec3(glm::dvec3(skin.mesh.positions[t[c]]) - skin.pivot[p]));
      out.normals.push_back(skin.mesh.normals[t[c]]);
      out.colors.push_back(skin.mesh.colors[t[c]]);
      if (!skin.mesh.uvs.empty()) out.uvs.push_back(skin.mesh.uvs[t[c]]);
    }
    out.triangles.push_back(tri);
    out.base_color = skin.mesh.base_color;
  }
  for (geometry::Material& m : model.materials) m = skin.material;
}

}  // namespace wingbeat::gltf
