#include "gltf/import_prop.h"

#include "gltf/gltf_mesh.h"
#include "gltf/gltf_nodes.h"

namespace wingbeat::gltf {

namespace {

ImportedProp build(const tinygltf::Model& m, const ImageDecoder& decoder) {
  ImportedProp prop;
  for (const std::string& ext : m.extensionsUsed)
    if (!known_extensions().count(ext))
      prop.warnings.push_back("extension " + ext + " is not read");
  const Hierarchy h = walk(m);
  TextureCache textures(m, decoder);
  size_t triangles = 0;
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    const tinygltf::Node& n = m.nodes[i];
    if (n.mesh < 0) continue;
    if (static_cast<size_t>(n.mesh) >= m.meshes.size())
      throw ImportError("node '" + n.name + "' names mesh " + std::to_string(n.mesh) +
                        ", which does not exist");
    if (n.skin >= 0) prop.warnings.push_back("node '" + n.name + "': skin ignored (rest pose)");
    const PrimitivePlacement place{h.world[i], glm::dvec3(0), kMaxPropCoordinate,
                                   "a prop may reach"};
    const tinygltf::Mesh& mesh = m.meshes[static_cast<size_t>(n.mesh)];
    for (size_t k = 0; k < mesh.primitives.size(); ++k) {
      geometry::PropPiece piece;
      const PrimitiveLook look = add_primitive(
          m, mesh.primitives[k], "mesh '" + mesh.name + "' primitive " + std::to_string(k), place,
          textures, piece.mesh, prop.warnings);
      if (piece.mesh.triangles.empty()) continue;
      fill_missing_normals(piece.mesh);
      piece.material.roughness = look.roughness;
      piece.mesh.base_color = look.base_color;
      triangles += piece.mesh.triangles.size();
      prop.model.pieces.push_back(std::move(piece));
    }
  }
  if (triangles == 0) throw ImportError("the file holds no triangles");
  return prop;
}

}  // namespace

ImportedProp import_prop_from_memory(const unsigned char* data, std::size_t size,
                                     const std::string& base_dir, const ImageDecoder& decoder) {
  return build(parse_model(data, size, base_dir), decoder);
}

ImportedProp import_prop(const std::string& path, const ImageDecoder& decoder) {
  const std::vector<unsigned char> bytes = read_model_bytes(path);
  return import_prop_from_memory(bytes.data(), bytes.size(), model_folder(path), decoder);
}

}  // namespace wingbeat::gltf
