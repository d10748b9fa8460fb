#include "gltf/import_bird.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <map>
#include <optional>
#include <set>

#include "gltf/gltf_accessor.h"

namespace wingbeat::gltf {

namespace {

using motion::Part;

// What the reader knows how to use; any other extension is named in a warning.
const std::set<std::string> kKnownExtensions = {"KHR_lights_punctual",
                                                "KHR_materials_emissive_strength"};

// --- tinygltf's file access, narrowed -------------------------------------
// No '~' or $VAR expansion (tinygltf's own uses wordexp), no file outside the
// model's folder, none over the size limit; images are not decoded.
struct FileAccess {
  std::string base_dir;  // "" = no external files at all
};

std::string keep_path(const std::string& path, void*) {
  return path;
}

bool inside(const FileAccess& access, const std::string& path) {
  if (access.base_dir.empty()) return false;
  std::error_code ec;
  const auto base = std::filesystem::weakly_canonical(access.base_dir, ec);
  const auto file = std::filesystem::weakly_canonical(path, ec);
  if (ec) return false;
  const auto rel = file.lexically_relative(base);
  return !rel.empty() && *rel.begin() != "..";
}

bool file_exists(const std::string& path, void* user) {
  const auto& access = *static_cast<const FileAccess*>(user);
  std::error_code ec;
  return inside(access, path) && std::filesystem::is_regular_file(path, ec);
}

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
  const auto& access = *static_cast<const FileAccess*>(user);
  if (!inside(access, path)) {
    if (err) *err += "refused to read " + path + " (outside the model's folder)";
    return false;
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxBirdFileBytes) {
    if (err) *err += ec ? "cannot read " + path : path + " is over the size limit";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(static_cast<std::size_t>(size));
  if (!in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size))) {
    if (err) *err += "cannot read " + path;
    return false;
  }
  return true;
}

bool write_nothing(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
  return false;
}

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

// tinygltf's messages can span lines; ours is one.
std::string first_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (const auto nl = text.find('\n'); nl != std::string::npos) text = text.substr(0, nl);
  return text.empty() ? "unreadable glTF" : text;
}

tinygltf::Model load(const unsigned char* data, std::size_t size, const std::string& base_dir) {
  if (size > kMaxBirdFileBytes)
    throw ImportError("the file is " + std::to_string(size) + " bytes, over the limit of " +
                      std::to_string(kMaxBirdFileBytes));
  FileAccess access{base_dir};
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&file_exists, &keep_path, &read_whole_file, &write_nothing, &access});
  loader.SetImageLoader(&skip_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  if (size >= 4 && std::memcmp(data, "glTF", 4) == 0) {
    if (size < 20) throw ImportError("truncated GLB: " + std::to_string(size) + " bytes");
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn, data, static_cast<unsigned>(size),
                                     base_dir);
  } else {
    std::size_t i = 0;
    while (i < size && std::isspace(data[i])) ++i;
    if (i == size || data[i] != '{')
      throw ImportError("not a glTF file (neither binary glTF nor JSON)");
    ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(data),
                                    static_cast<unsigned>(size), base_dir);
  }
  if (!ok) throw ImportError(first_line(err.empty() ? warn : err));
  return model;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// --- transforms --------------------------------------------------------------

glm::dmat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::dmat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = n.matrix[static_cast<size_t>(c * 4 + r)];
    return m;
  }
  glm::dmat4 m(1);
  if (n.translation.size() == 3)
    m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    m = m * glm::mat4_cast(glm::normalize(
                glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])));
  if (n.scale.size() == 3) m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

bool finite(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

// World rest transform and parent of every node reachable from the scene's
// roots (all parentless nodes when the file names no scene); a node reached
// twice, or a cycle, is an error.
struct Hierarchy {
  std::vector<glm::dmat4> world;
  std::vector<int> parent;
  std::vector<bool> reached;
};

Hierarchy walk(const tinygltf::Model& m) {
  const size_t n = m.nodes.size();
  Hierarchy h{std::vector<glm::dmat4>(n, glm::dmat4(1)), std::vector<int>(n, -1),
              std::vector<bool>(n, false)};
  std::vector<int> has_parent(n, 0);
  for (size_t i = 0; i < n; ++i)
    for (int c : m.nodes[i].children) {
      if (c < 0 || static_cast<size_t>(c) >= n)
        throw ImportError("node " + std::to_string(i) + " has a child " + std::to_string(c) +
                          " that does not exist");
      if (has_parent[static_cast<size_t>(c)]++)
        throw ImportError("node " + std::to_string(c) + " has more than one parent");
      h.parent[static_cast<size_t>(c)] = static_cast<int>(i);
    }
  std::vector<int> roots;
  for (size_t i = 0; i < n; ++i)
    if (!has_parent[i]) roots.push_back(static_cast<int>(i));
  std::vector<std::pair<int, glm::dmat4>> stack;
  for (int r : roots) stack.push_back({r, glm::dmat4(1)});
  size_t visited = 0;
  while (!stack.empty()) {
    const auto [i, parent_world] = stack.back();
    stack.pop_back();
    ++visited;
    const size_t u = static_cast<size_t>(i);
    h.reached[u] = true;
    h.world[u] = parent_world * local_matrix(m.nodes[u]);
    if (!finite(h.world[u]))
      throw ImportError("node '" + m.nodes[u].name + "' has a transform that is not finite");
    for (int c : m.nodes[u].children) stack.push_back({c, h.world[u]});
  }
  if (visited != n) throw ImportError("the node hierarchy has a cycle");
  return h;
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

std::array<int, motion::kPartCount> find_parts(const tinygltf::Model& m) {
  std::array<int, motion::kPartCount> node;
  node.fill(-1);
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    const auto part = part_of(m.nodes[i].name);
    if (!part) continue;
    int& slot = node[static_cast<size_t>(motion::index(*part))];
    if (slot >= 0)
      throw ImportError("two nodes are the rig's " + std::string(motion::part_name(*part)) + ": '" +
                        m.nodes[static_cast<size_t>(slot)].name + "' and '" + m.nodes[i].name +
                        "' (one bird per file)");
    slot = static_cast<int>(i);
  }
  for (Part part : motion::kParts) {
    if (node[static_cast<size_t>(motion::index(part))] >= 0) continue;
    std::string found;
    int listed = 0;
    for (const tinygltf::Node& n : m.nodes) {
      if (n.name.empty()) continue;
      if (listed == 8) {
        found += ", ...";
        break;
      }
      found += (listed++ ? ", " : "") + n.name;
    }
    throw ImportError("no node or joint named " + std::string(motion::part_name(part)) +
                      " (found: " + (found.empty() ? "no named nodes" : found) + ")");
  }
  return node;
}

// The nearest part at or above a node, -1 outside the rig.
int owning_part(const Hierarchy& h, const std::array<int, motion::kPartCount>& part_node,
                int node) {
  for (int n = node; n >= 0; n = h.parent[static_cast<size_t>(n)])
    for (int p = 0; p < motion::kPartCount; ++p)
      if (part_node[static_cast<size_t>(p)] == n) return p;
  return -1;
}

// --- meshes ----------------------------------------------------------------------

glm::vec3 base_color(const tinygltf::Model& m, int material, float& roughness) {
  roughness = 0.5f;
  if (material < 0 || static_cast<size_t>(material) >= m.materials.size()) return glm::vec3(0.8f);
  const auto& pbr = m.materials[static_cast<size_t>(material)].pbrMetallicRoughness;
  roughness = static_cast<float>(std::clamp(pbr.roughnessFactor, 0.0, 1.0));
  glm::vec3 c(1);
  for (int i = 0; i < 3 && i < static_cast<int>(pbr.baseColorFactor.size()); ++i)
    c[i] = static_cast<float>(std::clamp(pbr.baseColorFactor[static_cast<size_t>(i)], 0.0, 1.0));
  return c;
}

// Appends one triangle primitive, moved into its part's frame: x_part =
// rest_world · x − pivot_world (the zero pose has every part unrotated).
void add_primitive(const tinygltf::Model& m, const tinygltf::Primitive& prim,
                   const std::string& what, const glm::dmat4& rest_world, const glm::dvec3& pivot,
                   geometry::Mesh& out, float& roughness, std::vector<std::string>& warnings) {
  if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES)
    throw ImportError(what + ": primitive mode " + std::to_string(prim.mode) +
                      "; only triangles (mode 4) are read");
  const auto pos = prim.attributes.find("POSITION");
  if (pos == prim.attributes.end()) throw ImportError(what + ": no POSITION attribute");
  const std::vector<glm::vec3> p = read_vec3(m, pos->second, what + " POSITION");
  std::vector<glm::vec3> n;
  if (const auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end())
    n = read_vec3(m, it->second, what + " NORMAL");
  std::vector<glm::vec3> color;
  if (const auto it = prim.attributes.find("COLOR_0"); it != prim.attributes.end())
    color = read_color(m, it->second, what + " COLOR_0");
  if ((!n.empty() && n.size() != p.size()) || (!color.empty() && color.size() != p.size()))
    throw ImportError(what + ": attributes of different lengths");
  std::vector<std::uint32_t> index = prim.indices >= 0
                                         ? read_indices(m, prim.indices, what + " indices")
                                         : std::vector<std::uint32_t>();
  if (prim.indices < 0)
    for (std::uint32_t i = 0; i < p.size(); ++i) index.push_back(i);
  if (index.size() % 3 != 0)
    throw ImportError(what + ": " + std::to_string(index.size()) + " indices, not whole triangles");
  for (std::uint32_t i : index)
    if (i >= p.size())
      throw ImportError(what + ": index " + std::to_string(i) + " past the " +
                        std::to_string(p.size()) + " vertices");
  if (prim.material >= 0 && static_cast<size_t>(prim.material) < m.materials.size()) {
    const tinygltf::Material& mat = m.materials[static_cast<size_t>(prim.material)];
    if (mat.pbrMetallicRoughness.baseColorTexture.index >= 0)
      warnings.push_back(what +
                         ": baseColorTexture is not read (base colour and vertex colours are)");
    for (const auto& [name, value] : mat.extensions)
      if (!kKnownExtensions.count(name))
        warnings.push_back(what + ": material extension " + name + " is not read");
  }
  const glm::vec3 base = base_color(m, prim.material, roughness);

  const glm::dmat3 linear(rest_world);
  const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(linear));
  const bool flips = glm::determinant(linear) < 0;  // a mirroring transform turns faces inside out
  const auto first = static_cast<std::uint32_t>(out.positions.size());
  for (size_t i = 0; i < p.size(); ++i) {
    const glm::dvec3 w = glm::dvec3(rest_world * glm::dvec4(glm::dvec3(p[i]), 1.0));
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(w[c]) || std::abs(w[c]) > kMaxBirdCoordinate)
        throw ImportError(what + ": vertex " + std::to_string(i) + " lies at " + number(w[c]) +
                          " m, beyond the " + std::to_string(static_cast<int>(kMaxBirdCoordinate)) +
                          " m a bird may span");
    out.positions.emplace_back(w - pivot);
    glm::dvec3 nn = n.empty() ? glm::dvec3(0) : normal_matrix * glm::dvec3(n[i]);
    out.normals.emplace_back(glm::length(nn) > 1e-12 ? glm::normalize(nn) : glm::dvec3(0));
    out.colors.push_back(base * (color.empty() ? glm::vec3(1) : color[i]));
  }
  for (size_t t = 0; t + 2 < index.size(); t += 3) {
    glm::uvec3 tri(first + index[t], first + index[t + 1], first + index[t + 2]);
    if (tri.x == tri.y || tri.y == tri.z || tri.x == tri.z) continue;
    if (flips) std::swap(tri.y, tri.z);
    out.triangles.push_back(tri);
  }
}

// Area-weighted normals for vertices the file gave none (or only zeros).
void fill_missing_normals(geometry::Mesh& mesh) {
  std::vector<glm::vec3> acc(mesh.positions.size(), glm::vec3(0));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::vec3 f = glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                   mesh.positions[t.z] - mesh.positions[t.x]);
    acc[t.x] += f, acc[t.y] += f, acc[t.z] += f;
  }
  for (size_t i = 0; i < mesh.normals.size(); ++i)
    if (glm::length(mesh.normals[i]) < 0.5f)
      mesh.normals[i] = glm::length(acc[i]) > 0 ? glm::normalize(acc[i]) : glm::vec3(0, 1, 0);
}

ImportedBird build(const tinygltf::Model& m) {
  ImportedBird bird;
  for (const std::string& ext : m.extensionsUsed)
    if (!kKnownExtensions.count(ext)) bird.warnings.push_back("extension " + ext + " is not read");
  const Hierarchy h = walk(m);
  const std::array<int, motion::kPartCount> part_node = find_parts(m);
  std::array<glm::dvec3, motion::kPartCount> pivot_world{};
  for (Part part : motion::kParts) {
    const size_t i = static_cast<size_t>(motion::index(part));
    pivot_world[i] = glm::dvec3(h.world[static_cast<size_t>(part_node[i])][3]);
  }
  // Parts parented as the rig is (spec §2).
  for (Part part : motion::kParts) {
    if (part == Part::Body) continue;
    const int want = part_node[static_cast<size_t>(motion::index(motion::part_parent(part)))];
    if (owning_part(
            h, part_node,
            h.parent[static_cast<size_t>(part_node[static_cast<size_t>(motion::index(part))])]) !=
        motion::index(motion::part_parent(part)))
      throw ImportError(
          "node '" +
          m.nodes[static_cast<size_t>(part_node[static_cast<size_t>(motion::index(part))])].name +
          "' must be a child of '" + m.nodes[static_cast<size_t>(want)].name +
          "' (spec §2: Body → Head, Tail, Arm1 → Arm2)");
  }

  // The motion core puts each wrist on its Arm1's x axis (spec §2): the hand
  // hangs from there, however far the file's wrist is off that axis.
  for (Part arm2 : {Part::LeftArm2, Part::RightArm2}) {
    const size_t a2 = static_cast<size_t>(motion::index(arm2));
    const size_t a1 = static_cast<size_t>(motion::index(motion::part_parent(arm2)));
    pivot_world[a2] = {pivot_world[a2].x, pivot_world[a1].y, pivot_world[a1].z};
  }

  std::array<float, motion::kPartCount> roughness;
  roughness.fill(0.5f);
  bool any_skin = false;
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    const tinygltf::Node& n = m.nodes[i];
    if (n.mesh < 0) continue;
    if (static_cast<size_t>(n.mesh) >= m.meshes.size())
      throw ImportError("node '" + n.name + "' names mesh " + std::to_string(n.mesh) +
                        ", which does not exist");
    if (n.skin >= 0) any_skin = true;
    const int part = owning_part(h, part_node, static_cast<int>(i));
    if (part < 0) {
      bird.warnings.push_back("mesh on node '" + n.name + "' is outside the rig; ignored");
      continue;
    }
    const tinygltf::Mesh& mesh = m.meshes[static_cast<size_t>(n.mesh)];
    for (size_t k = 0; k < mesh.primitives.size(); ++k)
      add_primitive(m, mesh.primitives[k],
                    "mesh '" + mesh.name + "' primitive " + std::to_string(k), h.world[i],
                    pivot_world[static_cast<size_t>(part)],
                    bird.model.parts[static_cast<size_t>(part)],
                    roughness[static_cast<size_t>(part)], bird.warnings);
  }
  if (any_skin) throw ImportError("skinned meshes are not read yet; give each part its own node");
  glm::dvec3 lo(1e300), hi(-1e300);
  size_t triangles = 0;
  for (int p = 0; p < motion::kPartCount; ++p) {
    geometry::Mesh& mesh = bird.model.parts[static_cast<size_t>(p)];
    fill_missing_normals(mesh);
    bird.model.materials[static_cast<size_t>(p)].roughness = roughness[static_cast<size_t>(p)];
    triangles += mesh.triangles.size();
    for (const glm::vec3& v : mesh.positions) {
      const glm::dvec3 w = glm::dvec3(v) + pivot_world[static_cast<size_t>(p)];
      lo = glm::min(lo, w), hi = glm::max(hi, w);
    }
  }
  if (triangles == 0) throw ImportError("the rig's nodes hold no triangles");

  // Body's own origin is the bird's: the motion core puts it on the route.
  motion::Rig& rig = bird.rig;
  for (Part part : motion::kParts) {
    const size_t i = static_cast<size_t>(motion::index(part));
    rig.pivot[i] =
        part == Part::Body
            ? glm::dvec3(0)
            : pivot_world[i] -
                  pivot_world[static_cast<size_t>(motion::index(motion::part_parent(part)))];
  }
  rig.arm1_length = std::abs(rig.pivot[static_cast<size_t>(motion::index(Part::LeftArm2))].x);
  double reach = 0;
  for (Part arm2 : {Part::LeftArm2, Part::RightArm2})
    for (const glm::vec3& v : bird.model.parts[static_cast<size_t>(motion::index(arm2))].positions)
      reach = std::max(reach, std::abs(double(v.x)));
  rig.arm2_length = std::max(reach, 1e-3);
  rig.body_length = std::max(hi.z - lo.z, 1e-3);
  double half_width = 0;
  for (const glm::vec3& v : bird.model.parts[0].positions)
    half_width = std::max(half_width, std::abs(double(v.x)));
  rig.body_radius = std::max(half_width, 1e-3);
  bird.span_m = hi.x - lo.x;
  return bird;
}

}  // namespace

ImportedBird import_bird_from_memory(const unsigned char* data, std::size_t size,
                                     const std::string& base_dir) {
  return build(load(data, size, base_dir));
}

ImportedBird import_bird(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw ImportError("no such file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ImportError("cannot read the file");
  if (size > kMaxBirdFileBytes)
    throw ImportError("the file is " + std::to_string(size) + " bytes, over the limit of " +
                      std::to_string(kMaxBirdFileBytes));
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
    throw ImportError("cannot read the file");
  const std::string dir = std::filesystem::absolute(path, ec).parent_path().string();
  return import_bird_from_memory(bytes.data(), bytes.size(), dir.empty() ? "." : dir);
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
}

}  // namespace wingbeat::gltf
