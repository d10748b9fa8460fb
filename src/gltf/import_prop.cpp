#include "gltf/import_prop.h"

#include "gltf/gltf_mesh.h"
#include "gltf/gltf_nodes.h"

namespace wingbeat::gltf {

namespace {

ImportedProp build(const tinygltf::Model& m, const ImageDecoder& decoder) {
  ImportedProp prop;
  warn_unknown_extensions(m, prop.warnings);
  const Hierarchy h = walk(m);
  TextureCache textures(m, decoder);
  size_t triangles = 0;
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    const tinygltf::Mesh* mesh = node_mesh(m, i);
    if (!mesh) continue;
    const tinygltf::Node& n = m.nodes[i];
    if (n.skin >= 0) prop.warnings.push_back("node '" + n.name + "': skin ignored (rest pose)");
    const PrimitivePlacement place{h.world[i], glm::dvec3(0), kMaxPropCoordinate,
                                   "a prop may reach"};
    for (size_t k = 0; k < mesh->primitives.size(); ++k) {
      geometry::PropPiece piece;
      const PrimitiveLook look = add_primitive(
          m, mesh->primitives[k], "mesh '" + mesh->name + "' primitive " + std::to_string(k), place,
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
  return build(load_model(path), decoder);
}

}  // namespace wingbeat::gltf
