#include "gltf/gltf_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "gltf/gltf_accessor.h"
#include "gltf/gltf_file.h"

namespace wingbeat::gltf {

namespace {

// A primitive's attributes as read, checked against each other.
struct PrimitiveData {
  std::vector<glm::vec3> position, normal, color;
  std::vector<glm::vec2> uv;
  std::vector<std::uint32_t> index;
};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

PrimitiveData read_data(const tinygltf::Model& m, const tinygltf::Primitive& prim,
                        const std::string& what) {
  if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES)
    throw ImportError(what + ": primitive mode " + std::to_string(prim.mode) +
                      "; only triangles (mode 4) are read");
  const auto pos = prim.attributes.find("POSITION");
  if (pos == prim.attributes.end()) throw ImportError(what + ": no POSITION attribute");
  PrimitiveData d;
  d.position = read_vec3(m, pos->second, what + " POSITION");
  if (const auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end())
    d.normal = read_vec3(m, it->second, what + " NORMAL");
  if (const auto it = prim.attributes.find("COLOR_0"); it != prim.attributes.end())
    d.color = read_color(m, it->second, what + " COLOR_0");
  if (const auto it = prim.attributes.find("TEXCOORD_0"); it != prim.attributes.end())
    d.uv = read_uv(m, it->second, what + " TEXCOORD_0");
  const size_t n = d.position.size();
  if ((!d.normal.empty() && d.normal.size() != n) || (!d.color.empty() && d.color.size() != n) ||
      (!d.uv.empty() && d.uv.size() != n))
    throw ImportError(what + ": attributes of different lengths");
  if (prim.indices >= 0) {
    d.index = read_indices(m, prim.indices, what + " indices");
  } else {
    for (std::uint32_t i = 0; i < n; ++i) d.index.push_back(i);
  }
  if (d.index.size() % 3 != 0)
    throw ImportError(what + ": " + std::to_string(d.index.size()) +
                      " indices, not whole triangles");
  for (std::uint32_t i : d.index)
    if (i >= n)
      throw ImportError(what + ": index " + std::to_string(i) + " past the " + std::to_string(n) +
                        " vertices");
  return d;
}

// The baseColorTexture, when it can be read: TEXCOORD_0 there, a decoder given.
std::shared_ptr<const geometry::Texture> base_texture(const tinygltf::TextureInfo& info,
                                                      const PrimitiveData& d,
                                                      const std::string& what,
                                                      TextureCache& textures,
                                                      std::vector<std::string>& warnings) {
  if (info.index < 0) return nullptr;
  if (!textures.decodes()) {
    warnings.push_back(what +
                       ": baseColorTexture is not read (base colour and vertex colours are)");
    return nullptr;
  }
  if (info.texCoord != 0 || d.uv.empty()) {
    warnings.push_back(what + ": baseColorTexture needs TEXCOORD_0, which the primitive " +
                       (info.texCoord != 0 ? "does not name" : "lacks") + "; not read");
    return nullptr;
  }
  return textures.get(info.index);
}

// baseColorFactor (clamped to [0, 1]), roughness and the base texture;
// unread features named.
PrimitiveLook read_material(const tinygltf::Model& m, int material, const PrimitiveData& d,
                            const std::string& what, TextureCache& textures, glm::vec3& base,
                            std::vector<std::string>& warnings) {
  PrimitiveLook look;
  base = glm::vec3(0.8f);
  if (material < 0 || static_cast<size_t>(material) >= m.materials.size()) return look;
  const tinygltf::Material& mat = m.materials[static_cast<size_t>(material)];
  const auto& pbr = mat.pbrMetallicRoughness;
  look.roughness = static_cast<float>(std::clamp(pbr.roughnessFactor, 0.0, 1.0));
  base = glm::vec3(1);
  for (int i = 0; i < 3 && i < static_cast<int>(pbr.baseColorFactor.size()); ++i)
    base[i] = static_cast<float>(std::clamp(pbr.baseColorFactor[static_cast<size_t>(i)], 0.0, 1.0));
  look.base_color = base_texture(pbr.baseColorTexture, d, what, textures, warnings);
  for (const auto& [name, value] : mat.extensions)
    if (!known_extensions().count(name))
      warnings.push_back(what + ": material extension " + name + " is not read");
  return look;
}

geometry::Wrap wrap_mode(int gl) {
  switch (gl) {
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
      return geometry::Wrap::ClampToEdge;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
      return geometry::Wrap::MirroredRepeat;
    default:
      return geometry::Wrap::Repeat;
  }
}

void append(const PrimitiveData& d, const glm::vec3& base, const std::string& what,
            const PrimitivePlacement& place, geometry::Mesh& out) {
  const glm::dmat3 linear(place.rest_world);
  const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(linear));
  const bool flips = glm::determinant(linear) < 0;  // a mirroring transform turns faces inside out
  const auto first = static_cast<std::uint32_t>(out.positions.size());
  for (size_t i = 0; i < d.position.size(); ++i) {
    const glm::dvec3 w = glm::dvec3(place.rest_world * glm::dvec4(glm::dvec3(d.position[i]), 1.0));
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(w[c]) || std::abs(w[c]) > place.max_coordinate)
        throw ImportError(what + ": vertex " + std::to_string(i) + " lies at " + number(w[c]) +
                          " m, beyond the " +
                          std::to_string(static_cast<long long>(place.max_coordinate)) + " m " +
                          place.limit_text);
    out.positions.emplace_back(w - place.origin);
    const glm::dvec3 nn =
        d.normal.empty() ? glm::dvec3(0) : normal_matrix * glm::dvec3(d.normal[i]);
    out.normals.emplace_back(glm::length(nn) > 1e-12 ? glm::normalize(nn) : glm::dvec3(0));
    out.colors.push_back(base * (d.color.empty() ? glm::vec3(1) : d.color[i]));
  }
  // uvs stay parallel to positions once any primitive of the mesh has them.
  if (!d.uv.empty() || !out.uvs.empty()) {
    out.uvs.resize(first, glm::vec2(0));
    if (d.uv.empty())
      out.uvs.resize(out.positions.size(), glm::vec2(0));
    else
      out.uvs.insert(out.uvs.end(), d.uv.begin(), d.uv.end());
  }
  for (size_t t = 0; t + 2 < d.index.size(); t += 3) {
    glm::uvec3 tri(first + d.index[t], first + d.index[t + 1], first + d.index[t + 2]);
    if (tri.x == tri.y || tri.y == tri.z || tri.x == tri.z) continue;
    if (flips) std::swap(tri.y, tri.z);
    out.triangles.push_back(tri);
  }
}

}  // namespace

const std::set<std::string>& known_extensions() {
  static const std::set<std::string> known = {"KHR_lights_punctual",
                                              "KHR_materials_emissive_strength"};
  return known;
}

void warn_unknown_extensions(const tinygltf::Model& m, std::vector<std::string>& warnings) {
  for (const std::string& ext : m.extensionsUsed)
    if (!known_extensions().count(ext)) warnings.push_back("extension " + ext + " is not read");
}

const tinygltf::Mesh* node_mesh(const tinygltf::Model& m, size_t node) {
  const tinygltf::Node& n = m.nodes[node];
  if (n.mesh < 0) return nullptr;
  if (static_cast<size_t>(n.mesh) >= m.meshes.size())
    throw ImportError("node '" + n.name + "' names mesh " + std::to_string(n.mesh) +
                      ", which does not exist");
  return &m.meshes[static_cast<size_t>(n.mesh)];
}

std::shared_ptr<const geometry::Texture> TextureCache::get(int index) {
  if (const auto it = done_.find(index); it != done_.end()) return it->second;
  const std::string what = "texture " + std::to_string(index);
  if (index < 0 || static_cast<size_t>(index) >= m_.textures.size())
    throw ImportError(what + " does not exist");
  const tinygltf::Texture& t = m_.textures[static_cast<size_t>(index)];
  if (t.source < 0 || static_cast<size_t>(t.source) >= m_.images.size())
    throw ImportError(what + ": its image " + std::to_string(t.source) + " does not exist");
  const tinygltf::Image& image = m_.images[static_cast<size_t>(t.source)];
  if (image.image.empty())
    throw ImportError(what + ": image " + std::to_string(t.source) + " ('" + image.name +
                      "') holds no data (missing file?)");
  geometry::Texture tex;
  try {
    tex = decoder_(image.image);
  } catch (const ImportError& e) {
    throw ImportError(what + ": " + e.what());
  }
  tex.encoded = image.image;
  tex.mime_type = image.mimeType.empty() ? "image/png" : image.mimeType;
  if (t.sampler >= 0 && static_cast<size_t>(t.sampler) < m_.samplers.size()) {
    tex.wrap_s = wrap_mode(m_.samplers[static_cast<size_t>(t.sampler)].wrapS);
    tex.wrap_t = wrap_mode(m_.samplers[static_cast<size_t>(t.sampler)].wrapT);
  }
  return done_[index] = std::make_shared<const geometry::Texture>(std::move(tex));
}

PrimitiveLook add_primitive(const tinygltf::Model& m, const tinygltf::Primitive& prim,
                            const std::string& what, const PrimitivePlacement& place,
                            TextureCache& textures, geometry::Mesh& out,
                            std::vector<std::string>& warnings) {
  const PrimitiveData d = read_data(m, prim, what);
  glm::vec3 base;
  const PrimitiveLook look = read_material(m, prim.material, d, what, textures, base, warnings);
  append(d, base, what, place, out);
  return look;
}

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

}  // namespace wingbeat::gltf
