#include "gltf/import_bird.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <optional>

#include "gltf/gltf_mesh.h"
#include "gltf/gltf_nodes.h"
#include "gltf/import_skin.h"

namespace wingbeat::gltf {

namespace {

using motion::Part;
using PartNodes = std::array<int, motion::kPartCount>;
using Pivots = std::array<glm::dvec3, motion::kPartCount>;

size_t at(Part part) {
  return static_cast<size_t>(motion::index(part));
}

// --- which node is which part --------------------------------------------------

std::optional<Part> part_of(const std::string& name) {
  for (Part part : motion::kParts) {
    const std::string_view p = motion::part_name(part);
    if (name == p) return part;
    if (name.size() > p.size() && name.compare(name.size() - p.size(), p.size(), p) == 0) {
      const char sep = name[name.size() - p.size() - 1];
      if (sep == '.' || sep == ':' || sep == '_') return part;
    }
  }
  return std::nullopt;
}

// "found: Body, Head, LWing, ..." for a part that is missing.
std::string found_names(const tinygltf::Model& m) {
  std::string found;
  int listed = 0;
  for (const tinygltf::Node& n : m.nodes) {
    if (n.name.empty()) continue;
    if (listed == 8) return found + ", ...";
    found += (listed++ ? ", " : "") + n.name;
  }
  return found.empty() ? "no named nodes" : found;
}

PartNodes find_parts(const tinygltf::Model& m) {
  PartNodes node;
  node.fill(-1);
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    const auto part = part_of(m.nodes[i].name);
    if (!part) continue;
    int& slot = node[at(*part)];
    if (slot >= 0)
      throw ImportError("two nodes are the rig's " + std::string(motion::part_name(*part)) + ": '" +
                        m.nodes[static_cast<size_t>(slot)].name + "' and '" + m.nodes[i].name +
                        "' (one bird per file)");
    slot = static_cast<int>(i);
  }
  for (Part part : motion::kParts)
    if (node[at(part)] < 0)
      throw ImportError("no node or joint named " + std::string(motion::part_name(part)) +
                        " (found: " + found_names(m) + ")");
  return node;
}

// The nearest part at or above a node, -1 outside the rig.
int owning_part(const Hierarchy& h, const PartNodes& part_node, int node) {
  for (int n = node; n >= 0; n = h.parent[static_cast<size_t>(n)])
    for (int p = 0; p < motion::kPartCount; ++p)
      if (part_node[static_cast<size_t>(p)] == n) return p;
  return -1;
}

// Parts parented as the rig is (spec §2).
void check_parenting(const tinygltf::Model& m, const Hierarchy& h, const PartNodes& part_node) {
  for (Part part : motion::kParts) {
    if (part == Part::Body) continue;
    const Part parent = motion::part_parent(part);
    const int node = part_node[at(part)];
    if (owning_part(h, part_node, h.parent[static_cast<size_t>(node)]) != motion::index(parent))
      throw ImportError("node '" + m.nodes[static_cast<size_t>(node)].name +
                        "' must be a child of '" +
                        m.nodes[static_cast<size_t>(part_node[at(parent)])].name +
                        "' (spec §2: Body → Head, Tail, Arm1 → Arm2)");
  }
}

// Each part node's world origin at rest. The motion core puts each wrist on
// its Arm1's x axis (spec §2): the hand hangs from there, however far the
// file's wrist is off that axis.
Pivots pivots(const Hierarchy& h, const PartNodes& part_node) {
  Pivots pivot_world{};
  for (Part part : motion::kParts)
    pivot_world[at(part)] = glm::dvec3(h.world[static_cast<size_t>(part_node[at(part)])][3]);
  for (Part arm2 : {Part::LeftArm2, Part::RightArm2}) {
    const size_t a2 = at(arm2), a1 = at(motion::part_parent(arm2));
    pivot_world[a2] = {pivot_world[a2].x, pivot_world[a1].y, pivot_world[a1].z};
  }
  return pivot_world;
}

// --- meshes ----------------------------------------------------------------------

// A part has one material: its first texture; another one is named.
void keep_texture(const PrimitiveLook& look, const std::string& what, geometry::Mesh& mesh,
                  std::vector<std::string>& warnings) {
  if (!look.base_color || look.base_color == mesh.base_color) return;
  if (mesh.base_color)
    warnings.push_back(what + ": a second baseColorTexture on one part; the first is used");
  else
    mesh.base_color = look.base_color;
}

// Every mesh on a node at or under a part, into that part's frame.
void read_part_meshes(const tinygltf::Model& m, const Hierarchy& h, const PartNodes& part_node,
                      const Pivots& pivot_world, TextureCache& textures, ImportedBird& bird) {
  std::array<float, motion::kPartCount> roughness;
  roughness.fill(0.5f);
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    const tinygltf::Mesh* mesh = node_mesh(m, i);
    if (!mesh) continue;
    const tinygltf::Node& n = m.nodes[i];
    const int part = owning_part(h, part_node, static_cast<int>(i));
    if (part < 0) {
      bird.warnings.push_back("mesh on node '" + n.name + "' is outside the rig; ignored");
      continue;
    }
    const size_t p = static_cast<size_t>(part);
    const PrimitivePlacement place{h.world[i], pivot_world[p], kMaxBirdCoordinate,
                                   "a bird may span"};
    for (size_t k = 0; k < mesh->primitives.size(); ++k) {
      const std::string what = "mesh '" + mesh->name + "' primitive " + std::to_string(k);
      const PrimitiveLook look = add_primitive(m, mesh->primitives[k], what, place, textures,
                                               bird.model.parts[p], bird.warnings);
      roughness[p] = look.roughness;
      keep_texture(look, what, bird.model.parts[p], bird.warnings);
    }
  }
  for (int p = 0; p < motion::kPartCount; ++p) {
    fill_missing_normals(bird.model.parts[static_cast<size_t>(p)]);
    bird.model.materials[static_cast<size_t>(p)].roughness = roughness[static_cast<size_t>(p)];
  }
}

// The rig from the pivots and the meshes: Body's own origin is the bird's
// (the motion core puts it on the route), wing lengths from the wrists and
// the hands' reach, body size and span from the rest pose's box.
void fit_rig(const Pivots& pivot_world, ImportedBird& bird) {
  glm::dvec3 lo(1e300), hi(-1e300);
  size_t triangles = 0;
  for (int p = 0; p < motion::kPartCount; ++p) {
    const geometry::Mesh& mesh = bird.model.parts[static_cast<size_t>(p)];
    triangles += mesh.triangles.size();
    for (const glm::vec3& v : mesh.positions) {
      const glm::dvec3 w = glm::dvec3(v) + pivot_world[static_cast<size_t>(p)];
      lo = glm::min(lo, w), hi = glm::max(hi, w);
    }
  }
  if (triangles == 0) throw ImportError("the rig's nodes hold no triangles");
  motion::Rig& rig = bird.rig;
  for (Part part : motion::kParts)
    rig.pivot[at(part)] = part == Part::Body
                              ? glm::dvec3(0)
                              : pivot_world[at(part)] - pivot_world[at(motion::part_parent(part))];
  rig.arm1_length = std::abs(rig.pivot[at(Part::LeftArm2)].x);
  double reach = 0;
  for (Part arm2 : {Part::LeftArm2, Part::RightArm2})
    for (const glm::vec3& v : bird.model.parts[at(arm2)].positions)
      reach = std::max(reach, std::abs(double(v.x)));
  rig.arm2_length = std::max(reach, 1e-3);
  rig.body_length = std::max(hi.z - lo.z, 1e-3);
  double half_width = 0;
  for (const glm::vec3& v : bird.model.parts[at(Part::Body)].positions)
    half_width = std::max(half_width, std::abs(double(v.x)));
  rig.body_radius = std::max(half_width, 1e-3);
  bird.span_m = hi.x - lo.x;
}

ImportedBird build(const tinygltf::Model& m, const ImageDecoder& decoder) {
  ImportedBird bird;
  warn_unknown_extensions(m, bird.warnings);
  const Hierarchy h = walk(m);
  const PartNodes part_node = find_parts(m);
  check_parenting(m, h, part_node);
  const Pivots pivot_world = pivots(h, part_node);
  TextureCache textures(m, decoder);
  if (has_skin(m)) {
    const SkinSource src{m, h, [&](int node) { return owning_part(h, part_node, node); },
                         pivot_world, kMaxBirdCoordinate};
    bird.model.skin = read_skin(src, textures, bird.warnings);
    split_skin(*bird.model.skin, bird.model);
  } else {
    read_part_meshes(m, h, part_node, pivot_world, textures, bird);
  }
  fit_rig(pivot_world, bird);
  return bird;
}

}  // namespace

ImportedBird import_bird_from_memory(const unsigned char* data, std::size_t size,
                                     const std::string& base_dir, const ImageDecoder& decoder) {
  return build(parse_model(data, size, base_dir), decoder);
}

ImportedBird import_bird(const std::string& path, const ImageDecoder& decoder) {
  return build(load_model(path), decoder);
}

void rescale(ImportedBird& bird, double span_m) {
  if (!(bird.span_m > 0) || !(span_m > 0)) return;
  const double s = span_m / bird.span_m;
  for (geometry::Mesh& mesh : bird.model.parts)
    for (glm::vec3& v : mesh.positions) v = glm::vec3(glm::dvec3(v) * s);
  for (glm::dvec3& p : bird.rig.pivot) p *= s;
  bird.rig.arm1_length *= s;
  bird.rig.arm2_length *= s;
  bird.rig.body_length *= s;
  bird.rig.body_radius *= s;
  bird.span_m = span_m;
  if (bird.model.skin) {
    auto skin = std::make_shared<geometry::Skin>(*bird.model.skin);
    for (glm::vec3& v : skin->mesh.positions) v = glm::vec3(glm::dvec3(v) * s);
    for (glm::dvec3& p : skin->pivot) p *= s;
    bird.model.skin = std::move(skin);
  }
}

}  // namespace wingbeat::gltf
