// A glTF mesh primitive read into a geometry::Mesh: triangles only, every
// accessor checked, moved by a rest transform, base colour × COLOR_0 as the
// vertex albedo. Shared by the bird import and props.
#pragma once

#include <tiny_gltf.h>

#include <functional>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "geometry/bird_mesh.h"
#include "geometry/texture.h"

namespace wingbeat::gltf {

// Extensions the reader knows how to use; any other is named in a warning.
const std::set<std::string>& known_extensions();
// A warning for each extension in extensionsUsed that is not known.
void warn_unknown_extensions(const tinygltf::Model& m, std::vector<std::string>& warnings);
// Node `node`'s mesh, checked to exist; null for a node without one.
const tinygltf::Mesh* node_mesh(const tinygltf::Model& m, size_t node);

// Where a primitive goes and what bounds its coordinates.
struct PrimitivePlacement {
  glm::dmat4 rest_world{1};  // the node's world transform at rest
  glm::dvec3 origin{0};      // subtracted after it (a part's pivot; 0 for a prop)
  double max_coordinate = 1000;
  std::string limit_text = "a bird may span";  // "beyond the 1000 m <limit_text>"
};

// Decodes an image file's bytes (PNG, JPEG, ...) into linear RGB texels:
// the app's, with OpenImageIO (this module has none). Throws ImportError.
using ImageDecoder = std::function<geometry::Texture(const std::vector<unsigned char>& bytes)>;

// The textures of one file, each decoded once however many primitives use it.
class TextureCache {
 public:
  TextureCache(const tinygltf::Model& m, ImageDecoder decoder)
      : m_(m), decoder_(std::move(decoder)) {}
  bool decodes() const { return static_cast<bool>(decoder_); }
  // glTF texture `index`: its image decoded, its sampler's wrap modes.
  std::shared_ptr<const geometry::Texture> get(int index);

 private:
  const tinygltf::Model& m_;
  ImageDecoder decoder_;
  std::map<int, std::shared_ptr<const geometry::Texture>> done_;
};

// What the primitive's material says beyond the vertex colours.
struct PrimitiveLook {
  float roughness = 0.5f;
  std::shared_ptr<const geometry::Texture> base_color;  // null: none, or not read
};

// Appends `prim` to `out`; `what` names it in errors ("mesh 'Body' primitive 0").
// Unread material features go to `warnings`. With a texture, `out.uvs` holds
// TEXCOORD_0 for every vertex (zeros for primitives that have none).
PrimitiveLook add_primitive(const tinygltf::Model& m, const tinygltf::Primitive& prim,
                            const std::string& what, const PrimitivePlacement& place,
                            TextureCache& textures, geometry::Mesh& out,
                            std::vector<std::string>& warnings);

// Area-weighted normals for vertices the file gave none (or only zeros).
void fill_missing_normals(geometry::Mesh& mesh);

}  // namespace wingbeat::gltf
